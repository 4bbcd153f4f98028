#pragma once

#include <string>

namespace pitwall::server {

// Shuts down (both directions) this process's TCP socket whose local port is `local_port` and
// whose peer is remote_addr:remote_port, as cpp-httplib reports them in a Request. The
// library keeps serving a keep-alive connection after any response and 0.11.4 gives a handler
// no way to end it, so after a request refused before its body was read the unread body would
// be parsed as the next request (issue 14 #10). Called from the logger, after the response
// has been written; the library still owns and closes the descriptor. Scans /proc/self/fd:
// for the rare early refusal only. Returns whether a socket was found.
bool shutdownConnection(const std::string& remote_addr, int remote_port, int local_port);

}  // namespace pitwall::server
