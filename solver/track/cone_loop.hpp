#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace pitwall {

// Visiting order of the cones of one boundary as a closed loop: a nearest-neighbour tour
// improved by 2-opt moves until no move shortens it. The shortest closed tour through the cones
// of one boundary is the boundary itself for any sensible layout, and it removes all crossings,
// so the file order of the cones does not matter.
std::vector<std::size_t> orderConeLoop(const std::vector<Eigen::Vector2d>& cones);

}  // namespace pitwall
