#include "server/child_environment.hpp"

#include <cstdlib>
#include <cstring>

extern char** environ;

namespace pitwall::server {

namespace {

// Variables of this environment whose names are in `names` or start with one of `prefixes`.
std::vector<std::string> kept(const std::vector<const char*>& names,
                              const std::vector<const char*>& prefixes) {
  std::vector<std::string> out;
  for (char** e = environ; *e; ++e) {
    const char* eq = std::strchr(*e, '=');
    if (!eq) continue;
    const std::string name(*e, static_cast<std::size_t>(eq - *e));
    bool keep = false;
    for (const char* n : names) keep = keep || name == n;
    for (const char* p : prefixes) keep = keep || name.rfind(p, 0) == 0;
    if (keep) out.emplace_back(*e);
  }
  return out;
}

const std::vector<const char*>& systemNames() {
  static const std::vector<const char*> names = {
      "PATH",   "HOME",         "LANG",          "LANGUAGE",     "TZ",
      "TMPDIR", "ASAN_OPTIONS", "UBSAN_OPTIONS", "LSAN_OPTIONS", "MALLOC_ARENA_MAX"};
  return names;
}

}  // namespace

std::vector<std::string> parserEnvironment() {
  return kept(systemNames(), {"LC_"});
}

std::vector<std::string> workerEnvironment() {
  std::vector<const char*> names = systemNames();
  for (const char* n : {"PITWALL_QP_KERNEL", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS"}) {
    names.push_back(n);
  }
  return kept(names, {"LC_", "PG"});
}

std::string takeSecretFromEnvironment(const char* name) {
  const std::size_t length = std::strlen(name);
  std::string value;
  for (char** e = environ; *e; ++e) {
    if (std::strncmp(*e, name, length) != 0 || (*e)[length] != '=') continue;
    char* v = *e + length + 1;
    if (value.empty()) value = v;
    std::memset(v, 0, std::strlen(v));  // the block /proc/PID/environ reads, if it is that one
  }
  unsetenv(name);
  return value;
}

}  // namespace pitwall::server
