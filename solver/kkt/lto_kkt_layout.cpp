#include "solver/kkt/lto_kkt_layout.hpp"

#include <vector>

namespace pitwall {

std::optional<BlockChainLayout> ltoKktLayout(const LtoKktShape& shape, int dimension) {
  if (dimension != shape.kktDimension() || shape.intervals < 2 || shape.lap_inequalities != 0) {
    return std::nullopt;
  }
  const int n = shape.variables();
  const int md = shape.inequalities();
  const int mc = shape.equalities();
  const int ppi = shape.points_per_interval;
  const int vpp = shape.variables_per_point;
  auto pointVariables = [&](int p, std::vector<int>& out) {
    for (int v = 0; v < vpp; ++v) out.push_back(p * vpp + v);
  };
  const int rows = shape.defect_rows_per_interval;
  const int last = shape.intervals - 1;
  auto defectRows = [&](int k, std::vector<int>& out) {
    for (int r = 0; r < rows; ++r) out.push_back(n + md + k * rows + r);
  };
  BlockChainLayout layout;
  layout.dimension = dimension;
  // The closing rows meet node 0 through its copy; the fronts carry the relays.
  pointVariables(0, layout.relay.source);
  defectRows(last, layout.relay.rows);
  std::vector<int> copies;
  std::vector<int> relays;
  for (int v = 0; v < vpp; ++v) {
    copies.push_back(dimension + v);
    relays.push_back(dimension + vpp + v);
  }
  layout.fronts.resize(static_cast<std::size_t>(shape.intervals));
  for (int k = 0; k <= last; ++k) {
    BlockChainLayout::Front& f = layout.fronts[k];
    for (int j = 0; j < ppi; ++j) pointVariables(k * ppi + j, f.own);
    defectRows(k, f.own);
    if (k < last) {
      pointVariables((k + 1) * ppi, f.trailing);
      f.trailing.insert(f.trailing.end(), relays.begin(), relays.end());
    } else {
      f.own.insert(f.own.end(), copies.begin(), copies.end());
      f.own.insert(f.own.end(), relays.begin(), relays.end());
    }
  }
  // Each slack couples only to its multiplier, which then couples to its point's variables.
  layout.pairs.reserve(static_cast<std::size_t>(md));
  for (int j = 0; j < md; ++j) layout.pairs.push_back({n + j, n + md + mc + j});
  return layout;
}

std::optional<BorderedLayout> ltoBorderedKktLayout(const LtoKktShape& shape, int dimension) {
  if (dimension != shape.kktDimension() || shape.lap_inequalities < 0) return std::nullopt;
  LtoKktShape chain_shape = shape;
  chain_shape.lap_inequalities = 0;
  std::optional<BlockChainLayout> chain = ltoKktLayout(chain_shape, chain_shape.kktDimension());
  if (!chain) return std::nullopt;
  BorderedLayout layout;
  layout.dimension = dimension;
  // Ipopt's order: [x, s, y_c, y_d], the lap rows last among the inequalities.
  const int n = shape.variables();
  const int md = shape.inequalities();
  const int lap = shape.lap_inequalities;
  const int mc = shape.equalities();
  for (int g = 0; g < lap; ++g) {
    layout.border.push_back(n + md + g);
    layout.border.push_back(n + (md + lap) + mc + md + g);
  }
  layout.chain = std::move(*chain);
  return layout;
}

}  // namespace pitwall
