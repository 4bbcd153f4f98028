#pragma once

#include <vector>

#include "solver/lto/lto_stage.hpp"

namespace pitwall {

class Track;

// The reference path sampled at the LTO nodes s_k = k Delta s, k = 0..N, (N + 1) Delta s = L.
struct LtoGrid {
  double ds = 0.0;
  double length = 0.0;
  std::vector<double> s;
  std::vector<StageData> stages;

  int stageCount() const { return static_cast<int>(stages.size()); }
};

// nodes is the paper's N; the grid has N + 1 stages.
LtoGrid makeLtoGrid(const Track& track, int nodes);

}  // namespace pitwall
