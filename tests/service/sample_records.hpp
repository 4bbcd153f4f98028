#pragma once

#include <string>

#include "storage/records.hpp"

namespace pitwall::testing {

// A track row with every required field; the stores do not parse what they keep.
inline storage::TrackRecord sampleTrack(const std::string& name = "t", std::string source = "s") {
  storage::TrackRecord t;
  t.name = name;
  t.format = "tum_csv";
  t.filename = "x.csv";
  t.source = std::move(source);
  t.source_sha256 = "h";
  t.facts = "{}";
  return t;
}

}  // namespace pitwall::testing
