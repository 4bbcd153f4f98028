#pragma once

#include <stdexcept>
#include <string>

namespace pitwall {

// A vehicle file or parameter set that Pitwall refuses. key() is the JSON path at fault
// ("mass_kg", "tire_front.C"), empty when the fault is the document itself (bad JSON, unreadable
// file), so the API can point a user at the offending field without parsing the message.
class VehicleError : public std::runtime_error {
 public:
  // what() becomes "<key>: <detail>", or just <detail> when key is empty.
  VehicleError(std::string key, const std::string& detail);

  const std::string& key() const noexcept { return key_; }

  // The same error with "<context>: " in front of the message, e.g. the file name.
  VehicleError withContext(const std::string& context) const;

 private:
  struct Verbatim {};
  VehicleError(Verbatim, std::string key, const std::string& message);

  std::string key_;
};

}  // namespace pitwall
