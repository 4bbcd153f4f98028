#pragma once

#include <string>
#include <vector>

namespace pitwall::server {

// The environments the server gives its children: only the variables a child needs, never the
// whole of the server's. Tokens (PITWALL_TOKENS) and the database URL (PITWALL_DB) are read at
// start and removed (scrubSecretsFromEnvironment), and neither list names them; a worker gets
// its database on stdin.
//
// Track parsers handle untrusted uploads: the system's own variables (PATH, locale, time zone,
// temporary directory) and the sanitizers' options, nothing else, no database credentials.
std::vector<std::string> parserEnvironment();
// Workers also get what the solver reads (PITWALL_QP_KERNEL, thread counts of the numeric
// libraries) and libpq's own variables (PG*: a password file, TLS settings), which are the
// operator's way to give the database credentials that are not in the URL.
std::vector<std::string> workerEnvironment();

// Reads and removes a secret from the environment: the value, or "" when unset. The variable's
// bytes in the process's initial environment block are overwritten too, since
// /proc/PID/environ shows that block whatever unsetenv did. Call before any thread starts.
std::string takeSecretFromEnvironment(const char* name);

}  // namespace pitwall::server
