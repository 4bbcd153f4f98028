#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace pitwall {

// A cone as read from a file; `line` is its 1-based file line (0 when unknown) and `index` its
// position among the cones of the same boundary in the file, so errors can point at it.
struct Cone {
  Eigen::Vector2d position;
  int line;
  int index;
};

// Cones sorted by role. Left/right follow the FS rules (blue = left, yellow = right) for CSV
// maps and the key names for fssim YAML (cones_left lies at +y of the start pose).
struct ConeMap {
  std::vector<Cone> left;
  std::vector<Cone> right;
  std::vector<Cone> big_orange;  // start / finish line
  std::optional<Eigen::Vector2d> start_position;
  std::string left_name = "blue (left)";
  std::string right_name = "yellow (right)";
};

ConeMap parseFssimYaml(const std::string& content);
ConeMap parseConeCsv(std::string_view content);

}  // namespace pitwall
