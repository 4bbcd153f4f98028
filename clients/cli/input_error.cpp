#include "clients/cli/input_error.hpp"

#include <iostream>

#include <nlohmann/json.hpp>

#include "clients/cli/command_line.hpp"
#include "solver/analysis/driven_log.hpp"
#include "solver/identify/vehicle_identification.hpp"
#include "solver/track/track_error.hpp"
#include "solver/vehicle/vehicle_error.hpp"

namespace pitwall::cli {

int withInputErrors(const std::function<int()>& body) {
  nlohmann::json report = {{"status", "bad_input"}};
  try {
    return body();
  } catch (const TrackError& e) {
    report["input"] = "track";
    report["code"] = e.code();
    report["error"] = e.what();
    if (e.line()) report["line"] = *e.line();
    if (e.index()) report["index"] = *e.index();
  } catch (const VehicleError& e) {
    report["input"] = "vehicle";
    report["key"] = e.key();
    report["error"] = e.what();
  } catch (const DrivenLogError& e) {
    report["input"] = "log";
    report["error"] = e.what();
    if (e.line()) report["line"] = *e.line();
  } catch (const IdentificationError& e) {
    report["input"] = "log";
    report["error"] = e.what();
  }
  std::cerr << "pitwall: " << report["error"].get<std::string>() << "\n";
  std::cout << report.dump() << std::endl;
  return kExitBadInput;
}

}  // namespace pitwall::cli
