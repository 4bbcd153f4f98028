#pragma once

// A block-chain KKT system with a border: a few indices (a lap's energy budget: its slack and its
// multiplier) that couple to indices of every block, so no front of the chain can hold them.
// With the chain's matrix K, the border's columns C and its own block P,
//
//   M = [K  C]      M^-1 b: K y = b_K,  S x_B = b_B - C^T y,  x_K = y - W x_B,
//       [C' P]      with W = K^-1 C and the Schur complement S = P - C^T W,
//
// so one factorisation of M is K's (block_chain_kkt.hpp) plus one chain solve per border column
// and a dense factorisation of the small S; a solve is one chain solve. The inertia is K's plus
// S's (Haynsworth). S is factorised by the fronts' own Bunch-Kaufman (dense_front.hpp), so a
// border whose P is [Sigma_s, -1; -1, .] with a tiny Sigma_s takes a 2x2 pivot, as the chain's
// condensed pairs do.
//
// Workspace is sized by the constructor; factor() and solve() allocate nothing.

#include <memory>
#include <vector>

#include "solver/kkt/block_chain_kkt.hpp"
#include "solver/kkt/dense_front.hpp"

namespace pitwall {

struct BorderedLayout {
  int dimension = 0;        // of the whole system
  std::vector<int> border;  // indices of the whole system that the chain does not hold
  // Over the other indices, numbered in the whole system's order with the border left out
  // (chain index i is the i-th index that is not in `border`); chain.dimension = dimension minus
  // the border's size.
  BlockChainLayout chain;
};

class BorderedKkt {
 public:
  // The pattern as BlockChainKkt takes it, of the whole system. Throws std::invalid_argument
  // naming a border index that is outside the dimension or repeated, or an entry of the chain
  // that does not fit its layout.
  BorderedKkt(BorderedLayout layout, int nonzeros, const int* rows, const int* cols,
              bool one_based);

  // False when M is singular as far as this solver can tell: K singular (M may not be; Ipopt
  // then regularises, as for any singular report), or S singular, which includes an entry of S
  // that is roundoff of the terms it was computed from.
  bool factor(const double* values);
  const Inertia& inertia() const { return inertia_; }
  // Overwrites rhs (dimension entries) with the solution.
  void solve(double* rhs);

  int dimension() const { return dimension_; }
  int borderSize() const { return static_cast<int>(border_.size()); }
  // The chain's factorisation, for reports (the border's solves and S are small beside it).
  double factorFlops() const;

  // Without a border, the chain solver itself (its analysis serves a later system of the same
  // shape, BlockChainKkt::mapPattern); with one, null. This solver must not be used after.
  std::unique_ptr<BlockChainKkt> releaseChain();

 private:
  // An entry between a border index and the chain (column: the border slot) or within the border.
  struct BorderEntry {
    int entry = 0;
    int slot = 0;
    int index = 0;  // the chain index, or the other border slot
  };

  FrontView schurView();

  int dimension_ = 0;
  std::vector<int> border_;
  std::vector<int> chain_of_;  // whole-system index -> chain index (-1: border)
  std::vector<int> whole_of_;  // chain index -> whole-system index
  std::unique_ptr<BlockChainKkt> chain_;
  std::vector<int> chain_entries_;  // the whole pattern's entry of each chain entry
  std::vector<BorderEntry> coupling_;
  std::vector<BorderEntry> own_;

  std::vector<double> chain_values_;
  std::vector<double> columns_;  // C, column-major (chain dimension x border)
  std::vector<double> solved_;   // W = K^-1 C
  std::vector<double> schur_;    // S, column-major (border x border), lower triangle
  std::vector<double> magnitude_;
  std::vector<int> swap_;
  std::vector<int> kind_;
  std::vector<double> scratch_;
  std::vector<double> chain_rhs_;
  std::vector<double> border_rhs_;
  Inertia inertia_;
};

}  // namespace pitwall
