// The shared parts of the commands against a server (remote_command_support.hpp).
#include "clients/cli/remote_command_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>

namespace pitwall::cli {

std::int64_t jobId(const std::string& text) {
  char* end = nullptr;
  const long long id = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || id <= 0) {
    throw UsageError("JOB must be a positive job id, got '" + text + "'");
  }
  return id;
}

std::int64_t jobIdArgument(const CommandLine& cl, const char* command) {
  if (cl.positional().size() != 1) throw UsageError(std::string(command) + " needs one JOB id");
  return jobId(cl.positional()[0]);
}

ServerClient connect(const CommandLine& cl) {
  return ServerClient(serverUrl(cl.option("server")), serverToken(cl.option("token")));
}

int remote(const std::function<int()>& body) {
  try {
    return body();
  } catch (const RemoteError& e) {
    std::cerr << "pitwall: " << e.what() << "\n";
    nlohmann::json line = {{"status", e.exitCode() == kExitTimeout ? "timeout" : "error"},
                           {"error", e.what()}};
    if (e.problem().is_object()) line["problem"] = e.problem();
    std::cout << line.dump() << std::endl;
    return e.exitCode();
  }
}

void writeAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << bytes;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw RemoteError(kExitIoError, "cannot write " + path);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw RemoteError(kExitIoError, "cannot write " + path);
  }
}

std::string queryFromFlags(const CommandLine& cl,
                           const std::vector<std::pair<std::string, std::string>>& flags) {
  std::string query;
  for (const auto& [flag, parameter] : flags) {
    if (auto v = cl.option(flag)) query += "&" + parameter + "=" + *v;
  }
  return query;
}

}  // namespace pitwall::cli
