#include "api/sector_choice.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "solver/analysis/friction_envelope.hpp"

namespace pitwall::api {

namespace {

ApiError invalidParameter(const std::string& parameter, const std::string& detail) {
  return ApiError(400, "invalid_parameter", "Invalid query parameter", detail,
                  nlohmann::json{{"parameter", parameter}});
}

}  // namespace

SectorRequest sectorRequestOf(const ApiRequest& request) {
  SectorRequest r;
  const auto starts = request.queryValue("sector_starts");
  const auto sectors = request.queryValue("sectors");
  if (starts && sectors) {
    throw invalidParameter("sector_starts", "give sectors or sector_starts, not both");
  }
  if (starts) {
    r.mode = SectorRequest::Mode::User;
    std::stringstream in(*starts);
    std::string item;
    while (std::getline(in, item, ',')) {
      char* end = nullptr;
      const double s = std::strtod(item.c_str(), &end);
      if (item.empty() || end != item.c_str() + item.size()) {
        throw invalidParameter("sector_starts",
                               "sector_starts must be s values in metres separated by commas, "
                               "got '" +
                                   item.substr(0, 40) + "'");
      }
      if (r.starts_m.size() == 100) {
        throw invalidParameter("sector_starts", "sector_starts: at most 100 values");
      }
      r.starts_m.push_back(s);
    }
    return r;
  }
  if (!sectors || *sectors == "corners") return r;
  r.mode = SectorRequest::Mode::Equal;
  r.count = static_cast<int>(queryInteger(request, "sectors", 3, 100).value_or(10));
  return r;
}

CurvatureProfile curvatureOfGeometry(const nlohmann::json& geometry) {
  CurvatureProfile c;
  if (geometry.is_object() && geometry.contains("s") && geometry.contains("curvature")) {
    c.s = geometry.at("s").get<std::vector<double>>();
    c.kappa = geometry.at("curvature").get<std::vector<double>>();
  }
  return c;
}

SectorChoice chooseSectors(const SectorRequest& request, double length_m,
                           const CurvatureProfile& curvature, const DrivenLap& reference,
                           const VehicleParams& vehicle) {
  SectorChoice choice;
  switch (request.mode) {
    case SectorRequest::Mode::Equal:
      choice.source = "equal";
      choice.sectors = equalSectors(length_m, request.count);
      return choice;
    case SectorRequest::Mode::User:
      choice.source = "user";
      try {
        choice.sectors = userSectors(length_m, request.starts_m);
      } catch (const std::invalid_argument& e) {
        throw invalidParameter("sector_starts", std::string("sector_starts: ") + e.what());
      }
      return choice;
    case SectorRequest::Mode::Corners:
      break;
  }
  choice.source = "corners";
  const PeriodicLap lap(reference.profile(length_m), length_m, "the plan");
  double top = 0.0;
  for (const LapSample& p : reference.samples) top = std::max(top, p.vx);
  const double grip = frictionEnvelope(vehicle, std::max(top, 1.0)).max_ay_mps2;
  const CornerDetection corners = cornerSectors(curvature, length_m, lap, grip);
  choice.sectors = corners.sectors;
  choice.curvature_threshold_per_m = corners.curvature_threshold_per_m;
  return choice;
}

nlohmann::json sectorChoiceJson(const SectorChoice& choice) {
  nlohmann::json j = {{"source", choice.source}};
  if (choice.curvature_threshold_per_m) {
    j["curvature_threshold_per_m"] = *choice.curvature_threshold_per_m;
  }
  return j;
}

}  // namespace pitwall::api
