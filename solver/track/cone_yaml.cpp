#include <yaml-cpp/yaml.h>

#include "solver/track/cone_map.hpp"
#include "solver/track/track_error.hpp"

namespace pitwall {
namespace {

int lineOf(const YAML::Node& node) {
  return node.Mark().line + 1;
}

std::vector<Cone> readCones(const YAML::Node& root, const char* key) {
  std::vector<Cone> cones;
  const YAML::Node list = root[key];
  if (!list) return cones;
  if (!list.IsSequence()) {
    throw TrackError("parse_error",
                     std::string("line ") + std::to_string(lineOf(list)) + ": '" + key +
                         "' must be a list of [x, y] pairs",
                     lineOf(list));
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node cone = list[i];
    try {
      if (!cone.IsSequence() || cone.size() < 2) throw YAML::Exception(cone.Mark(), "");
      cones.push_back({Eigen::Vector2d(cone[0].as<double>(), cone[1].as<double>()), lineOf(cone),
                       static_cast<int>(i)});
    } catch (const YAML::Exception&) {
      throw TrackError("parse_error",
                       std::string("line ") + std::to_string(lineOf(cone)) + ": " + key + "[" +
                           std::to_string(i) + "] must be a pair of numbers [x, y]",
                       lineOf(cone), static_cast<int>(i));
    }
  }
  return cones;
}

}  // namespace

ConeMap parseFssimYaml(const std::string& content) {
  YAML::Node root;
  try {
    root = YAML::Load(content);
  } catch (const YAML::Exception& e) {
    throw TrackError("parse_error",
                     "line " + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg,
                     e.mark.line + 1);
  }
  if (!root.IsMap()) throw TrackError("parse_error", "the YAML document is not a mapping");
  ConeMap map;
  // fssim names the boundaries by side, not by colour (its FSG.sdf draws the left ones yellow).
  map.left_name = "cones_left";
  map.right_name = "cones_right";
  map.left = readCones(root, "cones_left");
  map.right = readCones(root, "cones_right");
  map.big_orange = readCones(root, "cones_orange_big");
  const YAML::Node pose = root["starting_pose_front_wing"];
  if (pose && pose.IsSequence() && pose.size() >= 2) {
    try {
      map.start_position = Eigen::Vector2d(pose[0].as<double>(), pose[1].as<double>());
    } catch (const YAML::Exception&) {
      throw TrackError(
          "parse_error",
          "line " + std::to_string(lineOf(pose)) + ": starting_pose_front_wing must be [x, y, yaw]",
          lineOf(pose));
    }
  }
  return map;
}

}  // namespace pitwall
