// pitwall identify: the car's grip and mass from a logged lap, and its race line.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "clients/cli/command_line.hpp"
#include "clients/cli/commands.hpp"
#include "clients/cli/input_error.hpp"
#include "clients/cli/result_summary.hpp"
#include "solver/analysis/driven_log.hpp"
#include "solver/identify/identification_json.hpp"
#include "solver/identify/motion_samples.hpp"
#include "solver/identify/vehicle_identification.hpp"
#include "solver/lto/lto_solver.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/corridor.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_json.hpp"

namespace pitwall::cli {
namespace {

std::string readText(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DrivenLogError(std::string("cannot read the ") + what + " " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Writes through a temporary name so that a failed write never leaves half a file.
bool writeAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  bool written = false;
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.flush();
    written = static_cast<bool>(out);
  }
  if (written && std::rename(tmp.c_str(), path.c_str()) == 0) return true;
  std::remove(tmp.c_str());
  return false;
}

}  // namespace

int runIdentifyCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"log", "vehicle", "model", "track", "out", "out-vehicle"}, {});
  if (!cl.positional().empty())
    throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
  const std::string log_path = cl.required("log");
  IdentificationOptions options;
  const auto model = parseModelKind(cl.option("model").value_or("car"));
  if (!model) throw UsageError("--model must be car or paper");
  options.model = *model;
  if (cl.option("out") && !cl.option("track")) throw UsageError("--out needs --track");

  return withInputErrors([&] {
    const VehicleParams vehicle =
        cl.option("vehicle") ? loadVehicleFile(*cl.option("vehicle")) : defaultVehicle();
    std::optional<Track> track;
    if (cl.option("track")) track = Track::fromSource(loadTrackFile(*cl.option("track")));
    const DrivenLog log = parseDrivenLog(
        readText(log_path, "log"), track ? std::optional<double>(track->length()) : std::nullopt);
    const VehicleIdentification id = identifyVehicle(vehicle, motionSamples(log.rows), options);
    const nlohmann::json identification = identificationJson(id);
    std::cerr << "pitwall: " << identificationTable(identification);
    nlohmann::json summary = {{"status", "identified"},
                              {"log", log_path},
                              {"vehicle", vehicle.name},
                              {"model", toString(options.model)},
                              {"identification", identification}};
    VehicleParams identified = id.vehicle;
    identified.name = vehicle.name + " (identified from " + log_path + ")";
    if (auto out_vehicle = cl.option("out-vehicle")) {
      if (!writeAtomically(*out_vehicle, vehicleToJson(identified).dump(2) + "\n")) {
        std::cerr << "pitwall: cannot write " << *out_vehicle << "\n";
        summary["status"] = "io_error";
        std::cout << summary.dump() << std::endl;
        return static_cast<int>(kExitIoError);
      }
      summary["out_vehicle"] = *out_vehicle;
    }
    if (track && cl.option("out")) {
      checkTrackFitsCar(*track, corridorWidth(corridorOf(identified)));
      LtoOptions lto_options;
      lto_options.model = options.model;
      lto_options.nodes = defaultLtoNodes(*track, lto_options.scheme);
      const LtoResult result = solveLto(*track, identified, lto_options);
      nlohmann::json lto = ltoSummaryJson(result);
      std::cerr << "pitwall: the identified car's line: " << ltoResultLine(lto) << "\n";
      summary["lto"] = lto;
      if (!result.solved()) {
        std::cout << summary.dump() << std::endl;
        return static_cast<int>(kExitNotSolved);
      }
      std::ostringstream line;
      writeRaceLine(line, result, RaceLineFormat::Tum);
      if (!writeAtomically(*cl.option("out"), line.str())) {
        std::cerr << "pitwall: cannot write " << *cl.option("out") << "\n";
        summary["status"] = "io_error";
        std::cout << summary.dump() << std::endl;
        return static_cast<int>(kExitIoError);
      }
      summary["out"] = *cl.option("out");
    }
    std::cout << summary.dump() << std::endl;
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pitwall::cli
