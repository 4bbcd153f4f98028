#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "clients/cli/command_line.hpp"
#include "clients/cli/server_client.hpp"

namespace pitwall::cli {

// What the commands against a server share: job ids from the command line, the client from
// --server/--token, the error handling, and atomic output files.

// A positive job id, or a UsageError naming the text.
std::int64_t jobId(const std::string& text);
// The command's one positional argument as a job id.
std::int64_t jobIdArgument(const CommandLine& cl, const char* command);

ServerClient connect(const CommandLine& cl);

// Runs a remote command; failures print their reason and a JSON line, like the local commands.
int remote(const std::function<int()>& body);

// Writes `bytes` to `path` through a temporary file, so a reader never sees half a file;
// RemoteError kExitIoError when it cannot.
void writeAtomically(const std::string& path, const std::string& bytes);

// "&param=value" for each (flag, query parameter) pair whose flag is given; the server judges
// the values and names the parameter it refuses.
std::string queryFromFlags(const CommandLine& cl,
                           const std::vector<std::pair<std::string, std::string>>& flags);

}  // namespace pitwall::cli
