#pragma once

// A sparse symmetric indefinite solver for KKT systems that are a chain of blocks: every block
// couples only to the next one and to one border block (a periodic problem's first node). The
// LTO's KKT matrix is that chain (lto_kkt_layout.hpp). Where a general multifrontal solver
// (MUMPS) spends most of its time on analysis bookkeeping and small-front overhead, this one
// knows its fronts in advance: each is a dense matrix of the block, the next block's first
// rows and the border, factorised by Bunch-Kaufman (dense_front.hpp). Pairs of a leaf index that
// couples only to its hub (Ipopt's slacks) and a hub that couples only to one block (the
// multipliers of the slacks' constraints) are condensed first, each by one 2x2 pivot, so the
// fronts stay at the size of the model. A 2x2 pivot, because a slack's diagonal Sigma_s can be
// 1e-12 or less (a constraint far from active late in the solve): as a 1x1 pivot it would lose
// digits in proportion, while the pair's determinant -(1 + Sigma_s delta_c) stays near -1.
//
// Workspace is sized by the constructor; factor() and solve() allocate nothing.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "solver/kkt/dense_front.hpp"

namespace pitwall {

struct BlockChainLayout {
  struct Front {
    std::vector<int> own;       // indices this front eliminates
    std::vector<int> trailing;  // indices it passes on: all in the next front's index list
  };
  struct Pair {
    int leaf = 0;  // couples to the hub only
    int hub = 0;   // couples to the leaf and to indices of one front only
  };
  // Couplings between `rows` and the `source` indices routed through a copy of the sources:
  // index dimension + i is the copy of source[i], index dimension + m + i (m = source.size())
  // a relay that ties them (the rows (relay_i, copy_i) = 1, (relay_i, source_i) = -1), and every
  // entry (row, source[i]) is moved to (row, copy_i). Eliminating the pair (copy_i, relay_i)
  // gives back the system as given, so the solution is the same; its inertia gains m positive and
  // m negative eigenvalues, which inertia() takes off again. It lets fronts carry the m relays
  // instead of every one of the rows (lto_kkt_layout.hpp). Empty: no relay.
  struct Relay {
    std::vector<int> source;
    std::vector<int> rows;
  };
  int dimension = 0;
  std::vector<Front> fronts;  // in elimination order; the last has no trailing indices
  std::vector<Pair> pairs;    // eliminated before the fronts
  Relay relay;
  // The fronts' index space: the system's own indices, then the relay's copies and relays.
  int extendedDimension() const { return dimension + 2 * static_cast<int>(relay.source.size()); }
};

class BlockChainKkt {
 public:
  // The pattern: `nonzeros` entries (rows[e], cols[e]), either triangle, duplicates summed,
  // 1-based when `one_based`. Throws std::invalid_argument naming the first entry or index that
  // does not fit the layout.
  BlockChainKkt(BlockChainLayout layout, int nonzeros, const int* rows, const int* cols,
                bool one_based);

  // Where each entry of a pattern goes in this solver's fronts, pairs and couplings.
  class EntryMap;

  // Another pattern of the same system mapped onto this analysis, so a second matrix (the
  // adjoint's K at the solution Ipopt's own pattern was analysed for) is factorised without a
  // new analysis, in the storage this solver already holds. Nullopt when an entry does not fit
  // it: outside the dimension, a coupling of a condensed pair this pattern did not have, or two
  // blocks that are not neighbours.
  std::optional<EntryMap> mapPattern(int nonzeros, const int* rows, const int* cols,
                                     bool one_based) const;

  // Factorises the matrix with values[e] for entry e. False when it is singular (a pivot of
  // no acceptable size), in which case inertia() and solve() are meaningless.
  bool factor(const double* values);
  // The same for the entries of a pattern mapPattern() mapped.
  bool factor(const EntryMap& map, const double* values);
  const Inertia& inertia() const { return inertia_; }
  // Overwrites rhs (dimension entries) with the solution.
  void solve(double* rhs);

  int dimension() const { return layout_.dimension; }
  // Floating-point operations of one factorisation (the dense fronts), for reports.
  double factorFlops() const { return flops_; }

 private:
  struct FrontData {
    std::vector<int> index;  // own, then trailing
    int own = 0;
    std::size_t offset = 0;         // into storage_
    std::size_t pivot_offset = 0;   // into swap_ / kind_
    std::vector<std::size_t> pass;  // per trailing lower-triangle pair: offset in the next front
  };
  struct PairData {
    int leaf = 0;
    int hub = 0;
    int partner_begin = 0;  // into partners_: the hub's front indices
    int partner_end = 0;
    int front = -1;        // the front they belong to
    int update_begin = 0;  // into update_offset_: per partner pair (a >= b) a storage offset
  };
  struct Partner {
    int index = 0;
    int slot = 0;  // into coupling_
  };
  // Per pair, the 2x2 block [leaf_leaf, hub_leaf; hub_leaf, hub_hub] in pair_block_[3 * pair].
  enum class Target { Front, PairBlock, Coupling };
  struct EntryTarget {
    Target kind = Target::Front;
    std::size_t where = 0;
  };
  // A constant entry of the relay, added to a front at every factorisation.
  struct FixedEntry {
    std::size_t where = 0;
    double value = 0.0;
  };

  // Where entry (r, c), 0-based and already moved onto the relay's copies, goes; nullopt when
  // it does not fit the analysis.
  std::optional<EntryTarget> targetOf(int r, int c) const;
  // (r, c) of the system as given, 0-based, moved onto a relay copy where the relay says so.
  std::pair<int, int> relayed(int r, int c) const;
  int positionIn(int front, int index) const;
  bool factorEntries(const std::vector<EntryTarget>& entries, const double* values);

  FrontView view(const FrontData& f);
  // solve() on the extended index space (x has layout_.extendedDimension() entries).
  void solveExtended(double* x);

  BlockChainLayout layout_;
  std::vector<FrontData> fronts_;
  std::vector<PairData> pairs_;
  std::vector<Partner> partners_;
  std::vector<std::size_t> update_offset_;
  std::vector<EntryTarget> entries_;
  std::vector<FixedEntry> fixed_;
  // The analysis' index maps, kept for mapPattern().
  std::vector<int> front_of_;
  std::vector<int> own_position_;
  std::vector<int> pair_of_;
  std::vector<int> copy_of_;
  std::vector<char> relay_row_;
  std::unordered_map<std::uint64_t, int> slot_of_;  // (hub, partner) -> coupling slot

  std::vector<double> storage_;
  std::vector<int> swap_;
  std::vector<int> kind_;
  std::vector<double> pair_block_;  // 3 per pair
  std::vector<double> coupling_;
  std::vector<double> scratch_;
  std::vector<double> gathered_;
  std::vector<double> extended_rhs_;  // with a relay: the right-hand side and its zero extension
  Inertia inertia_;
  double flops_ = 0.0;
};

class BlockChainKkt::EntryMap {
 public:
  int nonzeros() const { return static_cast<int>(targets_.size()); }

 private:
  friend class BlockChainKkt;
  std::vector<EntryTarget> targets_;
};

}  // namespace pitwall
