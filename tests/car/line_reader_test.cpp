#include "clients/car/line_reader.hpp"

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>

namespace pitwall::car {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

FilePtr memoryFile(const std::string& text) {
  FilePtr f(std::tmpfile());
  std::fwrite(text.data(), 1, text.size(), f.get());
  std::rewind(f.get());  // flushes: the reader reads the descriptor
  return f;
}

// A pipe, both ends owned.
struct Pipe {
  Pipe() {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    read_end = UniqueFd(fds[0]);
    write_end = UniqueFd(fds[1]);
  }
  void write(const std::string& text) const {
    ASSERT_EQ(::write(write_end.get(), text.data(), text.size()), ssize_t(text.size()));
  }
  UniqueFd read_end, write_end;
};

TEST(CarLineReader, SplitsLinesStripsCrAndKeepsALastLineWithoutNewline) {
  const FilePtr f = memoryFile("a\nbb\r\n\nlast");
  LineReader r(fileno(f.get()), 16);
  std::string_view line;
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line, "a");
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line, "bb");
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line, "");
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line, "last");
  EXPECT_EQ(r.next(line), LineReader::Result::End);
  EXPECT_EQ(r.next(line), LineReader::Result::End);
}

TEST(CarLineReader, OverlongLineIsReportedOnceAndSkipped) {
  const FilePtr f = memoryFile("12345\n123456\n1234567890123\r\nok\n");
  LineReader r(fileno(f.get()), 5);
  std::string_view line;
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line, "12345");  // exactly the limit
  EXPECT_EQ(r.next(line), LineReader::Result::TooLong);
  EXPECT_EQ(r.next(line), LineReader::Result::TooLong);
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line, "ok");
  EXPECT_EQ(r.next(line), LineReader::Result::End);
}

TEST(CarLineReader, LimitCountsWithoutTheCarriageReturn) {
  const FilePtr f = memoryFile("12345\r\n");
  LineReader r(fileno(f.get()), 5);
  std::string_view line;
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line, "12345");
}

TEST(CarLineReader, NulBytesStayInTheLine) {
  const FilePtr f = memoryFile(std::string("{}\0junk\n", 8));
  LineReader r(fileno(f.get()), 64);
  std::string_view line;
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line.size(), 7u);  // so the parser sees (and refuses) the junk
}

TEST(CarLineReader, EmptyFileEndsAtOnce) {
  const FilePtr f = memoryFile("");
  LineReader r(fileno(f.get()), 64);
  std::string_view line;
  EXPECT_EQ(r.next(line), LineReader::Result::End);
}

// A signal during the wait for input returns Interrupted and keeps what was read of the line; the
// next call finishes that line.
TEST(CarLineReader, InterruptedWaitKeepsThePartialLine) {
  Pipe p;
  int waits = 0;
  bool interrupt = false;
  LineReader r(p.read_end.get(), 64, [&](int) {
    ++waits;
    return !std::exchange(interrupt, false);
  });
  std::string_view line;
  p.write("first\nsec");
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line, "first");
  // "sec" is buffered, then the reader waits for the rest: the wait is interrupted.
  const int before = waits;
  interrupt = true;
  EXPECT_EQ(r.next(line), LineReader::Result::Interrupted);
  EXPECT_EQ(waits, before + 1);  // "sec" was taken without a wait, then one wait interrupted
  p.write("ond\n");
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line, "second");
  p.write_end = UniqueFd();
  EXPECT_EQ(r.next(line), LineReader::Result::End);
}

}  // namespace
}  // namespace pitwall::car
