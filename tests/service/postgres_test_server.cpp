#include "tests/service/postgres_test_server.hpp"

#include <fcntl.h>
#include <pwd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pitwall::testing {

namespace {

constexpr const char* kPort = "5432";  // names the socket file only; there is no TCP listener

std::string readAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

bool PostgresTestServer::optedOut() {
  const char* skip = std::getenv("PITWALL_SKIP_POSTGRES_TESTS");
  return skip && std::string(skip) == "1";
}

std::filesystem::path PostgresTestServer::binDir() {
  const char* dir = std::getenv("PITWALL_PG_BIN");
  return dir ? dir : "/usr/lib/postgresql/15/bin";
}

PostgresTestServer::PostgresTestServer() {
  if (!std::filesystem::exists(binDir() / "initdb")) {
    throw std::runtime_error(
        "PostgreSQL 15 is not installed (no " + (binDir() / "initdb").string() +
        "): install postgresql-15 (docker/install-deps.sh), or set "
        "PITWALL_SKIP_POSTGRES_TESTS=1 to skip the PostgreSQL half on purpose");
  }
  std::string pattern = (std::filesystem::temp_directory_path() / "pitwall-pg-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
  dir_ = pattern;
  if (geteuid() == 0) {
    const passwd* nobody = getpwnam("nobody");
    if (!nobody || chown(dir_.c_str(), nobody->pw_uid, nobody->pw_gid) != 0) {
      std::filesystem::remove_all(dir_);
      throw std::runtime_error("cannot hand " + dir_.string() + " to user nobody");
    }
  }
  try {
    runTool("initdb",
            {"-D", (dir_ / "data").string(), "-U", "pitwall", "-A", "trust", "-E", "UTF8",
             "--locale=C", "--no-sync"},
            "initdb.log");
    start();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    throw;
  }
}

PostgresTestServer::~PostgresTestServer() {
  try {
    stop();
  } catch (const std::exception&) {
    // The folder goes anyway; a server that outlived its stop loses its data folder and exits.
  }
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::string PostgresTestServer::url(const std::string& db) const {
  return "postgresql://pitwall@/" + db + "?host=" + dir_.string() + "&port=" + kPort;
}

void PostgresTestServer::start() {
  // fsync off: a test server's data is thrown away; durability is PostgreSQL's, not ours.
  runTool(
      "pg_ctl",
      {"-D", (dir_ / "data").string(), "-l", (dir_ / "server.log").string(), "-w", "-t", "60", "-o",
       "-k " + dir_.string() + " -p " + kPort + " -c listen_addresses='' -c fsync=off", "start"},
      "pg_ctl.log");
  running_ = true;
}

void PostgresTestServer::stop() {
  if (!running_) return;
  running_ = false;
  runTool("pg_ctl", {"-D", (dir_ / "data").string(), "-m", "fast", "-w", "-t", "60", "stop"},
          "pg_ctl.log");
}

void PostgresTestServer::runTool(const std::string& tool, const std::vector<std::string>& args,
                                 const std::string& log_name) const {
  const std::string program = (binDir() / tool).string();
  std::vector<std::string> argv;
  if (geteuid() == 0) argv = {"runuser", "-u", "nobody", "--"};
  argv.push_back(program);
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const std::string log = (dir_ / log_name).string();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    // The child: only async-signal-safe calls until exec.
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    if (chdir(dir_.c_str()) != 0) _exit(126);
    execvp(cargv[0], cargv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(tool + " failed (status " + std::to_string(status) +
                             "): " + readAll(log) + readAll(dir_ / "server.log"));
  }
}

}  // namespace pitwall::testing
