#include <gtest/gtest.h>

#include "tests/integration/api_client.hpp"

#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#ifndef PITWALL_DATA_DIR
#error "PITWALL_DATA_DIR must be defined"
#endif

namespace pitwall::testing {

namespace {

// A server that refuses a body closes the connection while the client still writes it:
// that must be an error result, not SIGPIPE ending the test binary.
const bool kSigpipeIgnored = [] {
  std::signal(SIGPIPE, SIG_IGN);
  return true;
}();

}  // namespace

std::unique_ptr<httplib::Client> makeClient(int port) {
  auto c = std::make_unique<httplib::Client>("127.0.0.1", port);
  c->set_connection_timeout(10, 0);
  c->set_read_timeout(120, 0);
  c->set_write_timeout(30, 0);
  return c;
}

json bodyJson(const httplib::Result& r) {
  if (!r) {
    ADD_FAILURE() << "no response: " << httplib::to_string(r.error());
    return nullptr;
  }
  json j = json::parse(r->body, nullptr, false);
  if (j.is_discarded()) {
    ADD_FAILURE() << "not JSON (status " << r->status << "): " << r->body.substr(0, 500);
    return nullptr;
  }
  return j;
}

std::string describe(const httplib::Result& r) {
  if (!r) return "no response: " + httplib::to_string(r.error());
  return "status " + std::to_string(r->status) + ", body " + r->body.substr(0, 800);
}

::testing::AssertionResult isProblem(const httplib::Result& r, int status,
                                     const std::string& type) {
  if (!r) return ::testing::AssertionFailure() << describe(r);
  if (r->status != status) {
    return ::testing::AssertionFailure() << "expected status " << status << ", got " << describe(r);
  }
  const std::string content_type = r->get_header_value("Content-Type");
  if (content_type != "application/problem+json") {
    return ::testing::AssertionFailure() << "Content-Type is '" << content_type << "'";
  }
  const json j = json::parse(r->body, nullptr, false);
  if (!j.is_object()) return ::testing::AssertionFailure() << "body is not a JSON object";
  if (j.value("type", "") != "/problems/" + type) {
    return ::testing::AssertionFailure()
           << "expected type /problems/" << type << ", got " << r->body;
  }
  if (j.value("status", 0) != status || !j.contains("title") || !j.contains("detail")) {
    return ::testing::AssertionFailure() << "incomplete problem: " << r->body;
  }
  return ::testing::AssertionSuccess();
}

std::string fsgPath() {
  return std::string(PITWALL_DATA_DIR) + "/tracks/amz_fssim/FSG.yaml";
}

std::string readFsg() {
  std::ifstream in(fsgPath(), std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  EXPECT_FALSE(out.str().empty()) << "cannot read " << fsgPath();
  return out.str();
}

json uploadTrackMultipart(httplib::Client& c, const std::string& content,
                          const std::string& filename, const std::string& name) {
  const httplib::MultipartFormDataItems items = {
      {"file", content, filename, "application/octet-stream"},
      {"name", name, "", ""},
  };
  const auto r = c.Post("/v1/tracks", items);
  EXPECT_TRUE(r && r->status == 201) << describe(r);
  return r && r->status == 201 ? bodyJson(r) : json();
}

json uploadFsg(httplib::Client& c) {
  return uploadTrackMultipart(c, readFsg(), "FSG.yaml", "FSG");
}

httplib::Result postJob(httplib::Client& c, const json& body, const httplib::Headers& headers) {
  return c.Post("/v1/jobs", headers, body.dump(), "application/json");
}

json submitJob(httplib::Client& c, const json& body) {
  const auto r = postJob(c, body);
  EXPECT_TRUE(r && r->status == 202) << describe(r);
  return r && r->status == 202 ? bodyJson(r) : json();
}

json getJob(httplib::Client& c, std::int64_t id) {
  const auto r = c.Get("/v1/jobs/" + std::to_string(id));
  EXPECT_TRUE(r && r->status == 200) << describe(r);
  return r && r->status == 200 ? bodyJson(r) : json();
}

bool isTerminal(const std::string& state) {
  return state == "succeeded" || state == "failed" || state == "cancelled";
}

json waitForJob(httplib::Client& c, std::int64_t id, const std::function<bool(const json&)>& done,
                std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  json job;
  for (;;) {
    const auto r = c.Get("/v1/jobs/" + std::to_string(id));
    if (r && r->status == 200) {
      job = json::parse(r->body, nullptr, false);
      if (job.is_object() && done(job)) return job;
      if (job.is_object() && isTerminal(job.value("state", ""))) {
        ADD_FAILURE() << "job " << id
                      << " ended without reaching the expected state: " << job.dump();
        return job;
      }
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "job " << id << " did not reach the expected state in " << timeout.count()
                    << " s; last seen: " << job.dump();
      return job;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

json waitForTerminal(httplib::Client& c, std::int64_t id, std::chrono::seconds timeout) {
  return waitForJob(
      c, id, [](const json& j) { return isTerminal(j.value("state", "")); }, timeout);
}

json listItems(httplib::Client& c, const std::string& path) {
  const auto r = c.Get(path);
  EXPECT_TRUE(r && r->status == 200) << describe(r);
  if (!r || r->status != 200) return json::array();
  const json j = bodyJson(r);
  return j.is_object() && j.contains("items") ? j["items"] : json::array();
}

std::vector<SseEvent> SseParser::feed(const char* data, std::size_t size) {
  buffer_.append(data, size);
  std::vector<SseEvent> out;
  for (;;) {
    const std::size_t end = buffer_.find("\n\n");
    if (end == std::string::npos) break;
    const std::string block = buffer_.substr(0, end);
    buffer_.erase(0, end + 2);
    SseEvent e;
    bool any = false;
    std::istringstream lines(block);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.empty() || line[0] == ':') continue;
      const std::size_t colon = line.find(':');
      const std::string field = line.substr(0, colon);
      std::string value = colon == std::string::npos ? "" : line.substr(colon + 1);
      if (!value.empty() && value[0] == ' ') value.erase(0, 1);
      any = true;
      if (field == "id") {
        e.id = std::stoll(value);
      } else if (field == "event") {
        e.event = value;
      } else if (field == "data") {
        e.data += (e.data.empty() ? "" : "\n") + value;
      }
    }
    if (any) out.push_back(std::move(e));
  }
  return out;
}

SseStream readEvents(int port, std::int64_t job_id, std::optional<std::int64_t> last_event_id,
                     const std::function<bool(const SseEvent&)>& on_event, bool may_be_cut,
                     const httplib::Headers& extra_headers) {
  auto c = makeClient(port);
  httplib::Headers headers = extra_headers;
  headers.emplace("Accept", "text/event-stream");
  if (last_event_id) headers.emplace("Last-Event-ID", std::to_string(*last_event_id));
  SseStream stream;
  SseParser parser;
  bool stopped = false;
  const auto r = c->Get(
      "/v1/jobs/" + std::to_string(job_id) + "/events", headers,
      [&](const httplib::Response& response) {
        stream.status = response.status;
        stream.content_type = response.get_header_value("Content-Type");
        return true;
      },
      [&](const char* data, std::size_t size) {
        for (SseEvent& e : parser.feed(data, size)) {
          stream.events.push_back(e);
          if (on_event && !on_event(stream.events.back())) {
            stopped = true;
            return false;
          }
        }
        return true;
      });
  if (r) {
    stream.status = r->status;
    stream.content_type = r->get_header_value("Content-Type");
    stream.ended_by_server = !stopped;
  } else if (!stopped) {
    stream.cut = true;
    if (!may_be_cut)
      ADD_FAILURE() << "event stream of job " << job_id << ": " << httplib::to_string(r.error());
  }
  return stream;
}

void waitForFirstIteration(int port, std::int64_t job_id) {
  bool seen = false;
  readEvents(port, job_id, std::nullopt, [&](const SseEvent& e) {
    seen = e.event == "iteration";
    return !seen;
  });
  ASSERT_TRUE(seen) << "job " << job_id << " ended without an iteration event";
}

}  // namespace pitwall::testing
