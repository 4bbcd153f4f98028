#include "api/unreadable_request.hpp"

namespace pitwall::api {

ApiError unreadableRequest(int status, const std::string& content_type) {
  if (status == 400 && content_type.rfind("multipart/form-data", 0) == 0) {
    // cpp-httplib 0.11.4 requires the CRLF after the closing delimiter that RFC 2046 makes
    // optional; Node 18's fetch (undici 5) leaves it out.
    return ApiError(400, "unreadable_multipart", "Unreadable multipart body",
                    "the multipart/form-data body could not be read: each part needs a "
                    "Content-Disposition header, and the body must end with the closing "
                    "boundary line '--BOUNDARY--' followed by CRLF; or send the file itself as "
                    "the body (POST /v1/tracks?filename=NAME, docs/api.md)");
  }
  return ApiError(status, "http_error", "HTTP error " + std::to_string(status),
                  "request could not be processed");
}

}  // namespace pitwall::api
