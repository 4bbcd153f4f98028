#pragma once

#include <string>

#include "api/api_types.hpp"

namespace pitwall::api {

// A file as clients upload one (tracks, logs): the multipart part "file" (with an optional part
// "name"), or the raw body with ?name= and ?filename=. The name defaults to the file's stem.
struct UploadedFile {
  std::string content;
  std::string filename;
  std::string name;
};

// Checks the name (1-200 characters, no control characters), the filename (at most 255) and
// that there is content; `what` names the upload in the message ("track file", "log").
// `default_extension` is the filename's when the request gives none and its Content-Type says
// nothing more specific.
UploadedFile readUploadedFile(const ApiRequest& request, const std::string& what,
                              const std::string& default_extension);

}  // namespace pitwall::api
