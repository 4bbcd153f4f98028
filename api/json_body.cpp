#include "api/json_body.hpp"

#include <cmath>
#include <sstream>

#include "api/problem.hpp"
#include "solver/json/json_depth.hpp"

namespace pitwall::api {

namespace {

std::string typeName(const nlohmann::json& v) {
  return v.type_name();
}

}  // namespace

nlohmann::json parseJsonObject(const std::string& body) {
  nlohmann::json doc;
  try {
    doc = parseJsonWithinLimits(body, kMaxJsonDepth, kMaxRequestJsonElements);
  } catch (const JsonTooLarge& e) {
    throw ApiError(413, "json_too_large", "JSON body too large",
                   "request body has more than " + std::to_string(kMaxRequestJsonElements) +
                       " JSON elements (values and keys); the first one past the limit is at "
                       "line " +
                       std::to_string(e.where().line) + ", column " +
                       std::to_string(e.where().column),
                   nlohmann::json{{"line", e.where().line},
                                  {"column", e.where().column},
                                  {"max_elements", kMaxRequestJsonElements}});
  } catch (const JsonTooDeep& e) {
    throw ApiError(
        400, "json_too_deep", "JSON nested too deep",
        std::string("request body is ") + e.what() + " (arrays and objects may nest " +
            std::to_string(kMaxJsonDepth) + " levels)",
        nlohmann::json{
            {"line", e.where().line}, {"column", e.where().column}, {"max_depth", kMaxJsonDepth}});
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based, pointing just past the offending character.
    const std::size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    int line = 1, column = 1;
    for (std::size_t i = 0; i < byte && i < body.size(); ++i) {
      if (body[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::ostringstream detail;
    detail << "request body is not valid JSON at line " << line << ", column " << column;
    throw ApiError(400, "malformed_json", "Malformed JSON", detail.str(),
                   nlohmann::json{{"line", line}, {"column", column}});
  }
  if (!doc.is_object()) {
    throw ApiError(400, "invalid_field", "Invalid field",
                   "request body must be a JSON object, not " + typeName(doc),
                   nlohmann::json{{"field", ""}});
  }
  return doc;
}

FieldReader::FieldReader(const nlohmann::json& object, std::string path_prefix)
    : object_(object), prefix_(std::move(path_prefix)) {}

std::string FieldReader::path(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

const nlohmann::json* FieldReader::find(const std::string& key) {
  known_.insert(key);
  const auto it = object_.find(key);
  if (it == object_.end() || it->is_null()) return nullptr;
  return &*it;
}

std::optional<std::int64_t> FieldReader::integer(const std::string& key, std::int64_t min,
                                                 std::int64_t max) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  std::int64_t value = 0;
  if (v->is_number_integer()) {
    value = v->get<std::int64_t>();
  } else if (v->is_number_float() && std::isfinite(v->get<double>()) &&
             std::floor(v->get<double>()) == v->get<double>() &&
             std::fabs(v->get<double>()) < 9e15) {
    value = static_cast<std::int64_t>(v->get<double>());
  } else {
    throw invalidField(path(key), "must be an integer, got " + v->dump());
  }
  if (value < min || value > max) {
    throw invalidField(path(key), "must be between " + std::to_string(min) + " and " +
                                      std::to_string(max) + ", got " + std::to_string(value));
  }
  return value;
}

std::optional<double> FieldReader::number(const std::string& key, double min, double max) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_number()) throw invalidField(path(key), "must be a number, got " + v->dump());
  const double value = v->get<double>();
  if (!std::isfinite(value)) throw invalidField(path(key), "must be finite");
  if (value < min || value > max) {
    std::ostringstream detail;
    detail << "must be between " << min << " and " << max << ", got " << value;
    throw invalidField(path(key), detail.str());
  }
  return value;
}

std::optional<bool> FieldReader::boolean(const std::string& key) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_boolean()) throw invalidField(path(key), "must be true or false, got " + v->dump());
  return v->get<bool>();
}

std::optional<std::string> FieldReader::string(const std::string& key, std::size_t max_length) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_string()) throw invalidField(path(key), "must be a string, got " + v->dump());
  std::string value = v->get<std::string>();
  if (value.size() > max_length) {
    throw invalidField(path(key), "longer than " + std::to_string(max_length) + " characters");
  }
  return value;
}

std::string commaSeparated(const std::vector<std::string>& values) {
  std::string list;
  for (const std::string& value : values) list += (list.empty() ? "" : ", ") + value;
  return list;
}

std::optional<std::string> FieldReader::oneOf(const std::string& key,
                                              const std::vector<std::string>& values) {
  std::optional<std::string> value = string(key);
  if (!value) return value;
  for (const std::string& allowed : values) {
    if (*value == allowed) return value;
  }
  throw invalidField(path(key),
                     "must be one of " + commaSeparated(values) + ", got \"" + *value + "\"");
}

std::optional<nlohmann::json> FieldReader::object(const std::string& key) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_object()) throw invalidField(path(key), "must be an object, got " + typeName(*v));
  return *v;
}

std::optional<nlohmann::json> FieldReader::array(const std::string& key) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_array()) throw invalidField(path(key), "must be an array, got " + typeName(*v));
  return *v;
}

void FieldReader::rejectUnknown() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (!known_.count(it.key())) {
      std::string list;
      for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
      throw invalidField(path(it.key()), "unknown field (known: " + list + ")");
    }
  }
}

}  // namespace pitwall::api
