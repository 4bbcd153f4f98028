#include "solver/identify/identification_json.hpp"

namespace pitwall {

nlohmann::json identificationJson(const VehicleIdentification& id) {
  nlohmann::json parameters = nlohmann::json::array();
  for (const IdentifiedParameter& p : id.parameters) {
    parameters.push_back({{"key", p.key},
                          {"nominal", p.nominal},
                          {"value", p.value},
                          {"std_error", p.std_error},
                          {"ci95", {p.ci95_low, p.ci95_high}}});
  }
  nlohmann::json channels = nlohmann::json::array();
  for (const ChannelFit& c : id.channels) {
    channels.push_back({{"name", c.name},
                        {"rms_nominal", c.rms_nominal},
                        {"rms_identified", c.rms_identified},
                        {"lag1_autocorrelation", c.lag1_autocorrelation}});
  }
  return {{"parameters", parameters},
          {"residuals", channels},
          {"samples", id.samples},
          {"effective_samples", id.effective_samples},
          {"iterations", id.iterations}};
}

}  // namespace pitwall
