#pragma once

#include <string>

#include "api/problem.hpp"

namespace pitwall::api {

// The problem for a request that cpp-httplib refused before any route saw it (its error handler
// gets only a status). A 400 on a multipart/form-data upload is almost always a body the
// library's parser cannot read, so that answer says what the parser wants instead of a bare
// "HTTP error 400".
ApiError unreadableRequest(int status, const std::string& content_type);

}  // namespace pitwall::api
