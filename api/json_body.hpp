#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pitwall::api {

// The most elements (values and keys) a request body may have: the largest real body, a
// regression run of 1000 cases, has about 22 000. Its DOM then holds at most a few MB besides the
// body's own bytes, whatever the body is (16 MB of `{}` were 8 million objects, 664 MB).
inline constexpr std::size_t kMaxRequestJsonElements = 50000;

// Parses a request body as one JSON object; ApiError 400 "malformed_json" naming line and
// column, or "invalid_field" when it is valid JSON but not an object. Depth and element count
// are checked on the raw bytes before anything is built: 400 "json_too_deep", 413
// "json_too_large".
nlohmann::json parseJsonObject(const std::string& body);

// "a, b, c": the values a field may take, as an error message lists them.
std::string commaSeparated(const std::vector<std::string>& values);

// Typed, range-checked access to the members of a request object. Every accessor records the
// key; rejectUnknown() then names the first member nobody asked for, so a typo such as
// "node" for "nodes" is an error instead of a silently ignored option.
class FieldReader {
 public:
  FieldReader(const nlohmann::json& object, std::string path_prefix);

  std::optional<std::int64_t> integer(const std::string& key, std::int64_t min, std::int64_t max);
  std::optional<double> number(const std::string& key, double min, double max);
  std::optional<bool> boolean(const std::string& key);
  std::optional<std::string> string(const std::string& key, std::size_t max_length = 200);
  std::optional<std::string> oneOf(const std::string& key, const std::vector<std::string>& values);
  // The member if it is an object (or absent): for nested readers.
  std::optional<nlohmann::json> object(const std::string& key);
  std::optional<nlohmann::json> array(const std::string& key);
  void rejectUnknown() const;
  std::string path(const std::string& key) const;

 private:
  const nlohmann::json* find(const std::string& key);
  const nlohmann::json& object_;
  std::string prefix_;
  std::set<std::string> known_;
};

}  // namespace pitwall::api
