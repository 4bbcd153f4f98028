#include "clients/car/line_reader.hpp"

#include <string>

#include <gtest/gtest.h>

namespace pitwall::car {
namespace {

FilePtr memoryFile(const std::string& text) {
  FilePtr f(std::tmpfile());
  std::fwrite(text.data(), 1, text.size(), f.get());
  std::rewind(f.get());
  return f;
}

TEST(CarLineReader, SplitsLinesStripsCrAndKeepsALastLineWithoutNewline) {
  const FilePtr f = memoryFile("a\nbb\r\n\nlast");
  LineReader r(f.get(), 16);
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
  LineReader r(f.get(), 5);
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
  LineReader r(f.get(), 5);
  std::string_view line;
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line, "12345");
}

TEST(CarLineReader, NulBytesStayInTheLine) {
  const FilePtr f = memoryFile(std::string("{}\0junk\n", 8));
  LineReader r(f.get(), 64);
  std::string_view line;
  ASSERT_EQ(r.next(line), LineReader::Result::Line);
  EXPECT_EQ(line.size(), 7u);  // so the parser sees (and refuses) the junk
}

TEST(CarLineReader, EmptyFileEndsAtOnce) {
  const FilePtr f = memoryFile("");
  LineReader r(f.get(), 64);
  std::string_view line;
  EXPECT_EQ(r.next(line), LineReader::Result::End);
}

}  // namespace
}  // namespace pitwall::car
