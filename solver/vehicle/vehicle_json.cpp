#include "solver/vehicle/vehicle_json.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <vector>

#include "solver/json/json_depth.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/nearest_key.hpp"
#include "solver/vehicle/vehicle_error.hpp"
#include "solver/vehicle/vehicle_schema.hpp"
#include "solver/vehicle/vehicle_validation.hpp"

namespace pitwall {
namespace {

using nlohmann::json;

// "tire_front.C" -> {"tire_front", "C"}; top-level keys have an empty group.
std::pair<std::string, std::string> splitPath(const std::string& path) {
  const auto dot = path.find('.');
  if (dot == std::string::npos) return {"", path};
  return {path.substr(0, dot), path.substr(dot + 1)};
}

std::string joinPath(const std::string& group, const std::string& key) {
  return group.empty() ? key : group + "." + key;
}

std::set<std::string> groupNames() {
  std::set<std::string> groups;
  for (const VehicleField& f : vehicleFields()) {
    const auto [group, leaf] = splitPath(f.path);
    if (!group.empty()) groups.insert(group);
  }
  return groups;
}

// The keys allowed directly inside `group` ("" for the top level), for suggestions.
std::vector<KnownKey> keysIn(const std::string& group) {
  std::vector<KnownKey> keys;
  if (group.empty()) {
    keys.push_back({std::string(kVehicleNameKey), {}});
    for (const std::string& g : groupNames()) keys.push_back({g, {}});
  }
  for (const VehicleField& f : vehicleFields()) {
    const auto [g, leaf] = splitPath(f.path);
    if (g == group) keys.push_back({leaf, f.aliases});
  }
  return keys;
}

std::string typeName(const json& value) {
  // nlohmann reads NaN/Inf literals as errors and non-finite numbers arrive as null or strings,
  // so a wrong type is often a non-finite number in disguise: say so.
  if (value.is_null()) return "null (NaN and Infinity are not valid JSON numbers)";
  return value.type_name();
}

[[noreturn]] void unknownKey(const std::string& group, const std::string& key) {
  std::string detail = "unknown key";
  if (const auto hint = nearestKey(key, keysIn(group))) {
    detail += "; did you mean \"" + joinPath(group, *hint) + "\"?";
  }
  detail += " (see docs/vehicle.md for the accepted keys)";
  // The error names the key, not all of a megabyte of it.
  const std::string shown =
      key.size() > kMaxTypedKeyLength ? key.substr(0, kMaxTypedKeyLength) + "..." : key;
  throw VehicleError(joinPath(group, shown), detail);
}

void readNumber(const std::string& path, const json& value, VehicleParams& params) {
  const VehicleField* field = findVehicleField(path);
  if (field == nullptr) {
    const auto [group, leaf] = splitPath(path);
    unknownKey(group, leaf);
  }
  if (!value.is_number()) {
    const std::string unit = field->unit == "-" ? "" : " in " + field->unit;
    throw VehicleError(path, "must be a number" + unit + ", got " + typeName(value));
  }
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw VehicleError(path, "must be a finite number");
  field->member(params) = x;
}

void readGroup(const std::string& group, const json& value, VehicleParams& params) {
  if (!value.is_object()) {
    throw VehicleError(group, "must be an object, got " + typeName(value));
  }
  for (const auto& [key, item] : value.items()) readNumber(group + "." + key, item, params);
}

std::size_t lineOf(std::string_view text, std::size_t offset) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

std::size_t columnOf(std::string_view text, std::size_t offset) {
  const std::size_t end = std::min(offset, text.size());
  const std::size_t lineStart = text.substr(0, end).rfind('\n');
  return lineStart == std::string_view::npos ? end + 1 : end - lineStart;
}

// nlohmann's message reads "[json.exception.parse_error.101] parse error at line L, column C:
// <what>"; keep <what> and report the position ourselves so the format does not depend on it.
std::string parseErrorDetail(const std::string& message) {
  const auto column = message.find("column");
  const auto colon = column == std::string::npos ? message.find(": ") : message.find(": ", column);
  return colon == std::string::npos ? message : message.substr(colon + 2);
}

}  // namespace

VehicleParams vehicleFromJson(const json& document) {
  if (!document.is_object()) {
    throw VehicleError("", "a vehicle must be a JSON object, got " + typeName(document));
  }
  const std::set<std::string> groups = groupNames();
  VehicleParams params = defaultVehicle();
  for (const auto& [key, value] : document.items()) {
    if (key == kVehicleNameKey) {
      if (!value.is_string()) {
        throw VehicleError(key, "must be a string, got " + typeName(value));
      }
      params.name = value.get<std::string>();
    } else if (groups.count(key) != 0) {
      readGroup(key, value, params);
    } else if (findVehicleField(key) != nullptr) {
      readNumber(key, value, params);
    } else {
      unknownKey("", key);
    }
  }
  validate(params);
  return params;
}

VehicleParams parseVehicleJson(std::string_view text) {
  json document;
  try {
    document = parseJsonWithinDepth(text);
  } catch (const JsonTooDeep& e) {
    throw VehicleError("", e.what());
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based index of the last character read, i.e. the offending one.
    const std::size_t offset = e.byte == 0 ? 0 : e.byte - 1;
    std::ostringstream detail;
    detail << "invalid JSON at line " << lineOf(text, offset) << ", column "
           << columnOf(text, offset) << ": " << parseErrorDetail(e.what());
    throw VehicleError("", detail.str());
  }
  return vehicleFromJson(document);
}

VehicleParams loadVehicleFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw VehicleError("", "cannot open vehicle file " + path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw VehicleError("", "cannot read vehicle file " + path);
  try {
    return parseVehicleJson(text);
  } catch (const VehicleError& e) {
    throw e.withContext(path);
  }
}

json vehicleToJson(const VehicleParams& params) {
  VehicleParams copy = params;  // the field table hands out mutable references
  json document = json::object();
  document[std::string(kVehicleNameKey)] = params.name;
  for (const VehicleField& field : vehicleFields()) {
    const auto [group, leaf] = splitPath(field.path);
    if (group.empty()) {
      document[leaf] = field.member(copy);
    } else {
      document[group][leaf] = field.member(copy);
    }
  }
  return document;
}

}  // namespace pitwall
