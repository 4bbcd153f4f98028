#pragma once

#include <string>
#include <vector>

namespace pitwall::cli {

// The usage text of one subcommand ("lto", "track", …), as `pitwall CMD --help` prints it;
// empty when there is no such command.
std::string commandUsage(const std::string& command);

// Every subcommand's synopsis and the notes common to all, as `pitwall --help` prints it.
std::string fullUsage();

// True when args holds --help or -h: the caller prints the usage instead of running.
bool asksForHelp(const std::vector<std::string>& args);

}  // namespace pitwall::cli
