#pragma once

#include <string>
#include <vector>

namespace pitwall::cli {

// Each returns the process exit code (command_line.hpp) and prints its result on stdout.
int runTrackCommand(const std::vector<std::string>& args);
int runVehicleCommand(const std::vector<std::string>& args);
int runLtoCommand(const std::vector<std::string>& args);
int runSimCommand(const std::vector<std::string>& args);
int runRegressCommand(const std::vector<std::string>& args);
int runIdentifyCommand(const std::vector<std::string>& args);

}  // namespace pitwall::cli
