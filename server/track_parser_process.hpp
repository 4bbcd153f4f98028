#pragma once

namespace pitwall::server {

// The body of `pitwall-server --parse-track`: reads one parse request on stdin, parses and
// smooths the track, writes the answer on stdout (server/track_parse_protocol.hpp). Runs under
// the rlimits the server set; an allocation that fails there exits kParserOutOfMemoryExit.
int runTrackParserProcess();

}  // namespace pitwall::server
