#include "clients/car/state_message.hpp"

#include <cmath>
#include <exception>
#include <set>

#include <nlohmann/json.hpp>

namespace pitwall::car {
namespace {

double* fieldSlot(CarState& s, std::size_t i) {
  switch (i) {
    case 0: return &s.time;
    case 1: return &s.x;
    case 2: return &s.y;
    case 3: return &s.psi;
    case 4: return &s.vx;
    case 5: return &s.vy;
    case 6: return &s.r;
    case 7: return &s.delta;
    default: return &s.T;
  }
}

const char* typeName(const nlohmann::json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "not a number";
}

StateMessage failure(StateMessage m, std::string field, std::string error) {
  m.ok = false;
  m.field = std::move(field);
  m.error = std::move(error);
  return m;
}

}  // namespace

StateMessage parseStateMessage(std::string_view line) {
  StateMessage m;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.size() > kMaxStateLineBytes) {
    return failure(std::move(m), "",
                   "line longer than " + std::to_string(kMaxStateLineBytes) + " bytes");
  }
  if (line.find_first_not_of(" \t") == std::string_view::npos) {
    return failure(std::move(m), "", "empty line");
  }
  try {
    // Duplicate top-level keys make the message ambiguous: find them while parsing.
    std::set<std::string> keys;
    std::string duplicate;
    const auto callback = [&](int depth, nlohmann::json::parse_event_t event,
                              nlohmann::json& parsed) {
      if (depth == 1 && event == nlohmann::json::parse_event_t::key && duplicate.empty()) {
        const std::string key = parsed.get<std::string>();
        if (!keys.insert(key).second) duplicate = key;
      }
      return true;
    };
    const nlohmann::json doc = nlohmann::json::parse(line.begin(), line.end(), callback);
    if (!doc.is_object()) return failure(std::move(m), "", "not a JSON object");
    if (!duplicate.empty()) {
      return failure(std::move(m), duplicate, "field '" + duplicate + "' appears twice");
    }
    // Read t first so that even a message that is bad elsewhere can be placed in time.
    for (std::size_t i = 0; i < kStateFields.size(); ++i) {
      const char* name = kStateFields[i];
      const auto it = doc.find(name);
      if (it == doc.end()) {
        return failure(std::move(m), name, std::string("field '") + name + "' is missing");
      }
      if (!it->is_number()) {
        return failure(std::move(m), name,
                       std::string("field '") + name + "' is " + typeName(*it) +
                           ", expected a number");
      }
      const double value = it->get<double>();
      if (!std::isfinite(value)) {
        return failure(std::move(m), name, std::string("field '") + name + "' is not finite");
      }
      *fieldSlot(m.state, i) = value;
      if (i == 0) m.has_time = true;
    }
  } catch (const nlohmann::json::exception& e) {
    // out_of_range.406 is a number that does not fit a double (1e999): call it what it is.
    std::string what = e.what();
    if (e.id == 406) what = "a number does not fit a double (" + what + ")";
    return failure(std::move(m), "", "invalid JSON: " + what);
  } catch (const std::exception& e) {
    return failure(std::move(m), "", std::string("unreadable message: ") + e.what());
  }
  m.ok = true;
  return m;
}

void validateState(StateMessage& message) {
  message.ok = true;
  message.has_time = std::isfinite(message.state.time);
  for (std::size_t i = 0; i < kStateFields.size(); ++i) {
    if (!std::isfinite(*fieldSlot(message.state, i))) {
      message.ok = false;
      message.field = kStateFields[i];
      message.error = std::string("field '") + kStateFields[i] + "' is not finite";
      return;
    }
  }
}

}  // namespace pitwall::car
