#pragma once

// Where the LTO's variables and rows sit in the KKT system Ipopt factorises, as a block chain
// (block_chain_kkt.hpp). Ipopt orders the augmented system [x, s, y_c, y_d]: the NLP's
// variables, one slack per inequality row, the multipliers of the equality rows, then those of
// the inequality rows, each in the NLP's own order (lto_nlp.hpp).
//
// Front k eliminates interval k: its node, its midpoint and its defect rows, and passes on the
// next node. The last interval's defect rows close the loop back to node 0; they meet it through
// a copy of node 0's variables (BlockChainLayout::Relay), whose relays, one per variable, every
// front passes on to the last, which eliminates them with its own interval and the copy. Every
// front thus holds as many of its own variables as its defect rows need pivots, and every defect
// row meets the variables it constrains in the front that eliminates it. (With node 0 passed
// along instead, the first front's 14 defect rows would meet only the midpoint's 9 variables and
// its block would be singular. Passing the 14 closing rows themselves along, as before
// 2026-12-21, made every front 55 wide instead of 50: 30% more flops.) Each inequality's slack
// and multiplier are condensed first, as one 2x2 pivot: the slack couples only to its
// multiplier, the multiplier only to its point.

#include <optional>

#include "solver/kkt/block_chain_kkt.hpp"
#include "solver/kkt/bordered_kkt.hpp"

namespace pitwall {

struct LtoKktShape {
  int points = 0;
  int intervals = 0;
  int points_per_interval = 1;
  int defect_rows_per_interval = 0;
  int inequalities_per_point = 0;
  int variables_per_point = 0;
  int lap_inequalities = 0;  // rows over the whole lap, after every interval's rows

  int variables() const { return points * variables_per_point; }
  int equalities() const { return intervals * defect_rows_per_interval; }
  int inequalities() const { return points * inequalities_per_point; }
  // The dimension of the augmented system of the NLP itself. (Ipopt's restoration phase
  // condenses its extra variables onto a system of this same shape.)
  int kktDimension() const {
    return variables() + 2 * (inequalities() + lap_inequalities) + equalities();
  }
};

// The chain's layout for a system of `dimension`; nullopt when that is not the LTO's own system
// or the shape has lap inequalities (ltoBorderedKktLayout).
std::optional<BlockChainLayout> ltoKktLayout(const LtoKktShape& shape, int dimension);

// The layout of any system of the shape: the lap inequalities' slacks and multipliers as the
// border, the chain of the shape without them inside. Nullopt when `dimension` is not the
// shape's.
std::optional<BorderedLayout> ltoBorderedKktLayout(const LtoKktShape& shape, int dimension);

}  // namespace pitwall
