#include "api/uploaded_file.hpp"

#include "api/problem.hpp"

namespace pitwall::api {

namespace {

std::string defaultFilename(const ApiRequest& request, const std::string& extension) {
  const std::string type = request.header("content-type").value_or("");
  if (type.find("json") != std::string::npos) return "upload.json";
  if (type.find("yaml") != std::string::npos) return "upload.yaml";
  return "upload" + extension;
}

std::string stem(const std::string& filename) {
  const std::size_t slash = filename.find_last_of("/\\");
  std::string base = slash == std::string::npos ? filename : filename.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

void checkName(const std::string& name, const std::string& field) {
  if (name.empty()) throw invalidField(field, "must not be empty");
  if (name.size() > 200) throw invalidField(field, "longer than 200 characters");
  for (const char c : name) {
    if (static_cast<unsigned char>(c) < 0x20) {
      throw invalidField(field, "must not contain control characters");
    }
  }
}

}  // namespace

UploadedFile readUploadedFile(const ApiRequest& request, const std::string& what,
                              const std::string& default_extension) {
  UploadedFile upload;
  if (!request.form.empty()) {
    const auto file = request.form.find("file");
    if (file == request.form.end()) {
      throw invalidField("file", "multipart upload needs a part named \"file\"");
    }
    upload.filename = file->second.first.empty() ? defaultFilename(request, default_extension)
                                                 : file->second.first;
    upload.content = file->second.second;
    const auto n = request.form.find("name");
    upload.name = n != request.form.end() && !n->second.second.empty() ? n->second.second
                                                                       : stem(upload.filename);
  } else {
    upload.content = request.body;
    upload.filename =
        request.queryValue("filename").value_or(defaultFilename(request, default_extension));
    upload.name = request.queryValue("name").value_or(stem(upload.filename));
  }
  checkName(upload.name, "name");
  if (upload.filename.size() > 255) throw invalidField("filename", "longer than 255 characters");
  if (upload.content.empty()) {
    throw badRequest("empty_upload", "the upload is empty: send the " + what +
                                         " as the body or as the multipart part \"file\"");
  }
  return upload;
}

}  // namespace pitwall::api
