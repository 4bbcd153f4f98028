#include "server/budgeted_track_parser.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "api/problem.hpp"
#include "server/child_environment.hpp"
#include "server/child_process.hpp"
#include "server/file_descriptor.hpp"
#include "server/process_memory.hpp"
#include "server/track_parse_protocol.hpp"

namespace pitwall::server {

namespace {

using Clock = std::chrono::steady_clock;

// The parser's answer: a summary of at most 2000 geometry points is a few hundred KB.
constexpr std::size_t kMaxAnswerBytes = 8u << 20;
// How often the parent looks at the child's resident memory and the clock.
constexpr int kPollMs = 10;

std::string seconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

void setNonBlocking(int fd) {
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
}

const char* const kAdvice =
    "; a centre line of a few thousand points (one every 0.5-1 m) or a cone map of a few "
    "hundred cones takes well under a second: resample or thin the file, or ask the server's "
    "operator to raise the limit";

api::ApiError timeExceeded(const TrackParseBudget& budget, const char* clock) {
  return api::ApiError(422, "parse_budget_exceeded", "Track too costly to parse",
                       std::string("parsing and smoothing this track took more than ") +
                           seconds(budget.time_limit_s) + " s of " + clock +
                           " time (the server's --parse-time-limit)" + kAdvice,
                       nlohmann::json{{"limit", "time"}, {"limit_s", budget.time_limit_s}});
}

api::ApiError memoryExceeded(const TrackParseBudget& budget) {
  return api::ApiError(422, "parse_budget_exceeded", "Track too costly to parse",
                       "parsing and smoothing this track needed more than " +
                           std::to_string(budget.memory_mib) +
                           " MiB of memory (the server's --parse-memory-mb)" + kAdvice,
                       nlohmann::json{{"limit", "memory"}, {"limit_mib", budget.memory_mib}});
}

api::ApiError parserFailed(const std::string& why) {
  std::cerr << "pitwall-server: track parser process: " << why << "\n";
  return api::ApiError(500, "internal_error", "Internal error",
                       "the track parser process failed; the server log has the details");
}

}  // namespace

// One of the `processes` parser slots, held for the life of one parse (RAII).
class BudgetedTrackParser::Slot {
 public:
  Slot(BudgetedTrackParser& owner, Clock::time_point deadline) : owner_(owner) {
    std::unique_lock<std::mutex> lock(owner_.mutex_);
    if (!owner_.slot_freed_.wait_until(
            lock, deadline, [this] { return owner_.running_ < owner_.budget_.processes; })) {
      throw api::ApiError(503, "parser_busy", "Track parsers busy",
                          "all " + std::to_string(owner_.budget_.processes) +
                              " track parser processes stayed busy for " +
                              seconds(owner_.budget_.time_limit_s) + " s; retry shortly")
          .withHeader("Retry-After", "5");
    }
    ++owner_.running_;
  }
  ~Slot() {
    {
      std::lock_guard<std::mutex> lock(owner_.mutex_);
      --owner_.running_;
    }
    owner_.slot_freed_.notify_one();
  }
  Slot(const Slot&) = delete;
  Slot& operator=(const Slot&) = delete;

 private:
  BudgetedTrackParser& owner_;
};

BudgetedTrackParser::BudgetedTrackParser(std::string executable, TrackParseBudget budget)
    : executable_(std::move(executable)), budget_(budget) {}

api::TrackSummary BudgetedTrackParser::operator()(const std::string& content,
                                                  const std::string& filename) {
  const auto wait = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(budget_.time_limit_s));
  const Slot slot(*this, Clock::now() + wait);
  return runParser(content, filename);
}

api::TrackSummary BudgetedTrackParser::runParser(const std::string& content,
                                                 const std::string& filename) {
  const std::string request = encodeParseRequest(filename, content);
  const std::size_t memory_bytes = budget_.memory_mib << 20;
  Pipe to_child = Pipe::open();
  Pipe from_child = Pipe::open();
  ChildSetup setup;
  setup.stdin_fd = to_child.read.get();
  setup.stdout_fd = from_child.write.get();
  if (addressSpaceLimitWorks()) setup.address_space_bytes = memory_bytes;
  // Uploads are untrusted: the parser gets no database credentials and no tokens.
  setup.environment = parserEnvironment();
  setup.cpu_seconds = static_cast<rlim_t>(std::ceil(budget_.time_limit_s));
  ChildProcess child(executable_, {kParseTrackFlag}, setup);
  to_child.read.reset();
  from_child.write.reset();
  setNonBlocking(to_child.write.get());
  setNonBlocking(from_child.read.get());

  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(budget_.time_limit_s));
  std::size_t written = 0;
  std::string answer;
  char buffer[65536];
  // Feed the request and collect the answer at once: either may fill its pipe first.
  while (from_child.read.valid()) {
    pollfd fds[2];
    nfds_t n = 0;
    fds[n++] = {from_child.read.get(), POLLIN, 0};
    if (to_child.write.valid()) fds[n++] = {to_child.write.get(), POLLOUT, 0};
    if (::poll(fds, n, kPollMs) < 0 && errno != EINTR) throw parserFailed("poll failed");
    if (n > 1 && fds[1].revents != 0) {
      const ssize_t w = ::write(to_child.write.get(), request.data() + written,
                                std::min<std::size_t>(request.size() - written, 1u << 16));
      if (w > 0) written += static_cast<std::size_t>(w);
      // Done, or the child stopped reading (EPIPE): its exit status tells why.
      if (written == request.size() || (w < 0 && errno != EAGAIN && errno != EINTR)) {
        to_child.write.reset();
      }
    }
    if (fds[0].revents != 0) {
      const ssize_t r = ::read(from_child.read.get(), buffer, sizeof buffer);
      if (r > 0) {
        answer.append(buffer, static_cast<std::size_t>(r));
        if (answer.size() > kMaxAnswerBytes) throw parserFailed("answer over 8 MiB");
      } else if (r == 0 || (errno != EAGAIN && errno != EINTR)) {
        from_child.read.reset();
      }
    }
    if (residentBytes(child.pid()) > memory_bytes) throw memoryExceeded(budget_);
    if (Clock::now() >= deadline) throw timeExceeded(budget_, "wall-clock");
  }
  // The answer is complete; the child exits right after writing it.
  std::optional<int> status;
  while (!(status = child.poll())) {
    if (Clock::now() >= deadline) throw timeExceeded(budget_, "wall-clock");
    ::usleep(1000);
  }
  if (WIFEXITED(*status) && WEXITSTATUS(*status) == kParserOutOfMemoryExit) {
    throw memoryExceeded(budget_);
  }
  if (WIFSIGNALED(*status) && (WTERMSIG(*status) == SIGXCPU || WTERMSIG(*status) == SIGKILL)) {
    throw timeExceeded(budget_, "CPU");  // RLIMIT_CPU: the server kills only past the deadline
  }
  if (!WIFEXITED(*status) || WEXITSTATUS(*status) != 0) {
    throw parserFailed(ChildProcess::describe(*status));
  }
  try {
    return summaryFromParseAnswer(nlohmann::json::parse(answer));
  } catch (const api::ApiError&) {
    throw;
  } catch (const std::exception& e) {
    throw parserFailed(std::string("unreadable answer: ") + e.what());
  }
}

}  // namespace pitwall::server
