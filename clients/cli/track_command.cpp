#include <iostream>

#include <nlohmann/json.hpp>

#include "clients/cli/command_line.hpp"
#include "clients/cli/commands.hpp"
#include "clients/cli/input_error.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"

namespace pitwall::cli {

int runTrackCommand(const std::vector<std::string>& args) {
  if (args.empty() || args[0] != "info") throw UsageError("expected 'track info TRACK'");
  const CommandLine cl({args.begin() + 1, args.end()}, {});
  if (cl.positional().size() != 1) throw UsageError("'track info' takes exactly one TRACK file");
  const std::string path = cl.positional()[0];
  return withInputErrors([&] {
    const TrackSource source = loadTrackFile(path);
    const Track track = Track::fromSource(source);
    nlohmann::json info = {{"file", path},
                           {"format", toString(source.format)},
                           {"from_cones", source.from_cones},
                           {"points", source.points.size()},
                           {"length_m", track.length()},
                           {"min_width_m", track.minWidth()},
                           {"max_width_m", track.maxWidth()},
                           {"max_abs_curvature_per_m", track.maxAbsCurvature()}};
    std::cout << info.dump() << std::endl;
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pitwall::cli
