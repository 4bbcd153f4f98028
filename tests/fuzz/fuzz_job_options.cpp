// libFuzzer harness: the body of POST /v1/jobs as far as it is parsed without the database, and
// the worker's reading of the options that parsing stores. A body must end in normalized
// options or an ApiError (a 4xx naming the field); the normalized options must survive the
// round trip through their stored text and be readable by the worker without an exception,
// because the worker reads them back long after the request was answered.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "api/job_options.hpp"
#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"

namespace {

// ltoOptionsFromJson sizes the default grid from the track: a 100 m circle, built once.
const pitwall::Track& circleTrack() {
  static const pitwall::Track track = [] {
    pitwall::TrackSource source;
    source.format = pitwall::TrackFormat::TumCsv;
    for (int i = 0; i < 100; ++i) {
      const double a = 2 * 3.14159265358979 * i / 100;
      source.points.push_back({16 * std::cos(a), 16 * std::sin(a), 2.0, 2.0});
    }
    return pitwall::Track::fromSource(source);
  }();
  return track;
}

void checkStoredForm(const nlohmann::json& normalized) {
  const nlohmann::json stored = nlohmann::json::parse(normalized.dump());
  if (stored != normalized) std::abort();  // the worker would read other options
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json request = pitwall::api::parseJsonObject(body);
    pitwall::api::FieldReader in(request, "");
    const std::string type = in.oneOf("type", {"lto", "sim"}).value_or("");
    const nlohmann::json options = in.object("options").value_or(nlohmann::json::object());
    if (type != "sim") {
      const nlohmann::json lto = pitwall::api::normalizeLtoOptions(options);
      checkStoredForm(lto);
      (void)pitwall::api::ltoOptionsFromJson(lto, circleTrack());
    }
    if (type != "lto") {
      const nlohmann::json sim = pitwall::api::normalizeSimOptions(options);
      checkStoredForm(sim);
      (void)pitwall::api::simOptionsFromJson(sim);
    }
  } catch (const pitwall::api::ApiError& e) {
    if (e.status() < 400 || e.status() > 499) std::abort();  // a bad body is the client's fault
  }
  return 0;
}
