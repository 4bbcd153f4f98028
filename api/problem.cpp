#include "api/problem.hpp"

#include <utility>

namespace pitwall::api {

ApiError::ApiError(int status, std::string type, std::string title, const std::string& detail,
                   nlohmann::json extra)
    : std::runtime_error(detail),
      status_(status),
      type_(std::move(type)),
      title_(std::move(title)),
      extra_(std::move(extra)) {}

ApiError& ApiError::withHeader(std::string name, std::string value) {
  headers_.emplace_back(std::move(name), std::move(value));
  return *this;
}

ApiError badRequest(const std::string& type, const std::string& detail, nlohmann::json extra) {
  return ApiError(400, type, "Bad request", detail, std::move(extra));
}

ApiError invalidField(const std::string& field, const std::string& detail) {
  return ApiError(400, "invalid_field", "Invalid field", field + ": " + detail,
                  nlohmann::json{{"field", field}});
}

ApiError notFound(const std::string& what, const std::string& detail) {
  return ApiError(404, "not_found", what + " not found", detail);
}

ApiResponse problemResponse(const ApiError& error, const std::string& instance) {
  nlohmann::json body = error.extra().is_object() ? error.extra() : nlohmann::json::object();
  body["type"] = "/problems/" + error.type();
  body["title"] = error.title();
  body["status"] = error.status();
  body["detail"] = error.what();
  body["instance"] = instance;
  ApiResponse response;
  response.status = error.status();
  response.content_type = "application/problem+json";
  // Replace invalid UTF-8 from user input rather than throwing while reporting an error.
  response.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  response.headers = error.headers();
  return response;
}

ApiResponse problemResponse(int status, const std::string& type, const std::string& title,
                            const std::string& detail, const std::string& instance) {
  return problemResponse(ApiError(status, type, title, detail), instance);
}

}  // namespace pitwall::api
