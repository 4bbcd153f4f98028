#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "api/api_types.hpp"

namespace pitwall::api {

// An RFC 9457 problem: thrown anywhere inside a handler, turned into an
// application/problem+json response at the HTTP boundary. `type` is a short slug documented in
// docs/api.md ("invalid_field", "track_rejected", ...); `extra` carries members such as
// "field", "line", "index" that say where the fault is.
class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string type, std::string title, const std::string& detail,
           nlohmann::json extra = nlohmann::json::object());

  int status() const noexcept { return status_; }
  const std::string& type() const noexcept { return type_; }
  const std::string& title() const noexcept { return title_; }
  const nlohmann::json& extra() const noexcept { return extra_; }
  ApiError& withHeader(std::string name, std::string value);
  const std::vector<std::pair<std::string, std::string>>& headers() const { return headers_; }

 private:
  int status_;
  std::string type_;
  std::string title_;
  nlohmann::json extra_;
  std::vector<std::pair<std::string, std::string>> headers_;
};

// The common ones.
ApiError badRequest(const std::string& type, const std::string& detail,
                    nlohmann::json extra = nlohmann::json::object());
ApiError invalidField(const std::string& field, const std::string& detail);
ApiError notFound(const std::string& what, const std::string& detail);

ApiResponse problemResponse(const ApiError& error, const std::string& instance);
ApiResponse problemResponse(int status, const std::string& type, const std::string& title,
                            const std::string& detail, const std::string& instance);

}  // namespace pitwall::api
