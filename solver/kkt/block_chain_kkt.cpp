#include "solver/kkt/block_chain_kkt.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace pitwall {
namespace {

// A pair whose 2x2 determinant is this small against its terms is a zero pivot.
constexpr double kSingularRatio = 1e-14;

std::size_t lowerOffset(int size, int a, int b) {
  const int row = std::max(a, b);
  const int col = std::min(a, b);
  return static_cast<std::size_t>(col) * static_cast<std::size_t>(size) +
         static_cast<std::size_t>(row);
}

std::string entryName(int e, int row, int col) {
  return "entry " + std::to_string(e) + " (" + std::to_string(row) + ", " + std::to_string(col) +
         ")";
}

std::uint64_t couplingKey(int dimension, int hub, int partner) {
  return static_cast<std::uint64_t>(hub) * static_cast<std::uint64_t>(dimension) +
         static_cast<std::uint64_t>(partner);
}

}  // namespace

BlockChainKkt::BlockChainKkt(BlockChainLayout layout, int nonzeros, const int* rows,
                             const int* cols, bool one_based)
    : layout_(std::move(layout)) {
  const int n0 = layout_.dimension;
  const int n = layout_.extendedDimension();
  const int relays = static_cast<int>(layout_.relay.source.size());
  if (n0 <= 0) throw std::invalid_argument("KKT layout of dimension " + std::to_string(n0));
  if (layout_.fronts.empty() || !layout_.fronts.back().trailing.empty()) {
    throw std::invalid_argument("the last front of a KKT layout must pass nothing on");
  }
  front_of_.assign(static_cast<std::size_t>(n), -1);
  own_position_.assign(static_cast<std::size_t>(n), -1);
  pair_of_.assign(static_cast<std::size_t>(n), -1);  // the pair an index belongs to, leaf or hub
  std::vector<int>& front_of = front_of_;
  std::vector<int>& own_position = own_position_;
  std::vector<int>& pair_of = pair_of_;
  auto claim = [&](int i, const char* what) {
    if (i < 0 || i >= n) {
      throw std::invalid_argument(std::string(what) + " index " + std::to_string(i) +
                                  " outside the KKT dimension " + std::to_string(n));
    }
    if (front_of[i] >= 0 || pair_of[i] >= 0) {
      throw std::invalid_argument("KKT index " + std::to_string(i) + " is eliminated twice");
    }
  };
  const int front_count = static_cast<int>(layout_.fronts.size());
  for (int f = 0; f < front_count; ++f) {
    const auto& own = layout_.fronts[f].own;
    for (int q = 0; q < static_cast<int>(own.size()); ++q) {
      claim(own[q], "front");
      front_of[own[q]] = f;
      own_position[own[q]] = q;
    }
  }
  const int pair_count = static_cast<int>(layout_.pairs.size());
  for (int o = 0; o < pair_count; ++o) {
    claim(layout_.pairs[o].leaf, "pair");
    pair_of[layout_.pairs[o].leaf] = o;
    claim(layout_.pairs[o].hub, "pair");
    pair_of[layout_.pairs[o].hub] = o;
  }
  for (int i = 0; i < n; ++i) {
    if (front_of[i] < 0 && pair_of[i] < 0) {
      throw std::invalid_argument("KKT index " + std::to_string(i) + " is never eliminated");
    }
  }

  // Fronts: index lists, storage, and where each trailing pair goes in the next front.
  auto positionIn = [this](int f, int i) { return this->positionIn(f, i); };
  std::size_t storage = 0;
  std::size_t pivots = 0;
  int largest = 0;
  fronts_.resize(front_count);
  for (int f = 0; f < front_count; ++f) {
    const auto& src = layout_.fronts[f];
    FrontData& d = fronts_[f];
    d.own = static_cast<int>(src.own.size());
    d.index = src.own;
    d.index.insert(d.index.end(), src.trailing.begin(), src.trailing.end());
    for (int i : src.trailing) {
      if (i < 0 || i >= n || front_of[i] <= f) {
        throw std::invalid_argument("front " + std::to_string(f) + " passes on index " +
                                    std::to_string(i) + ", which no later front eliminates");
      }
    }
    d.offset = storage;
    d.pivot_offset = pivots;
    const int size = static_cast<int>(d.index.size());
    storage += static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
    pivots += static_cast<std::size_t>(d.own);
    largest = std::max(largest, size);
    for (int k = 0; k < d.own; ++k) {
      const double m = size - k;
      flops_ += m * m;
    }
  }
  for (int f = 0; f + 1 < front_count; ++f) {
    FrontData& d = fronts_[f];
    const int trailing = static_cast<int>(d.index.size()) - d.own;
    const int next_size = static_cast<int>(fronts_[f + 1].index.size());
    for (int t1 = 0; t1 < trailing; ++t1) {
      const int p1 = positionIn(f + 1, d.index[d.own + t1]);
      for (int t2 = 0; t2 <= t1; ++t2) {
        const int p2 = positionIn(f + 1, d.index[d.own + t2]);
        if (p1 < 0 || p2 < 0) {
          throw std::invalid_argument("front " + std::to_string(f) +
                                      " passes on an index the next front does not hold");
        }
        d.pass.push_back(lowerOffset(next_size, p1, p2));
      }
    }
  }

  // The relay: which indices are its sources (and which copy each has) and its rows.
  copy_of_.assign(static_cast<std::size_t>(n0), -1);
  relay_row_.assign(static_cast<std::size_t>(n0), 0);
  std::vector<int>& copy_of = copy_of_;
  std::vector<char>& relay_row = relay_row_;
  for (int i = 0; i < relays; ++i) {
    const int source = layout_.relay.source[i];
    if (source < 0 || source >= n0 || copy_of[source] >= 0) {
      throw std::invalid_argument("relay source " + std::to_string(source) +
                                  " is outside the KKT dimension or repeated");
    }
    copy_of[source] = n0 + i;
  }
  for (int r : layout_.relay.rows) {
    if (r < 0 || r >= n0 || copy_of[r] >= 0) {
      throw std::invalid_argument("relay row " + std::to_string(r) +
                                  " is outside the KKT dimension or a source");
    }
    relay_row[r] = 1;
  }

  // Entries: normalise, check each pair's couplings, and gather every hub's front partners.
  std::vector<std::pair<int, int>> entry(nonzeros);
  const int base = one_based ? 1 : 0;
  std::vector<std::vector<int>> partner_list(static_cast<std::size_t>(pair_count));
  std::unordered_map<std::uint64_t, int>& slot_of = slot_of_;
  for (int e = 0; e < nonzeros; ++e) {
    const int r = rows[e] - base;
    const int c = cols[e] - base;
    if (r < 0 || r >= n0 || c < 0 || c >= n0) {
      throw std::invalid_argument("KKT " + entryName(e, rows[e], cols[e]) +
                                  " outside the dimension " + std::to_string(n0));
    }
    if ((relay_row[r] && copy_of[c] >= 0) || (relay_row[c] && copy_of[r] >= 0)) {
      entry[e] = relayed(r, c);
      continue;
    }
    entry[e] = {r, c};
    if (r == c || (pair_of[r] < 0 && pair_of[c] < 0)) continue;
    if (pair_of[r] >= 0 && pair_of[r] == pair_of[c]) continue;  // within the pair's 2x2 block
    const int v = pair_of[r] >= 0 ? r : c;                      // the pair's index
    const int w = v == r ? c : r;
    const BlockChainLayout::Pair& pair = layout_.pairs[pair_of[v]];
    if (v == pair.leaf || pair_of[w] >= 0) {
      throw std::invalid_argument("KKT " + entryName(e, rows[e], cols[e]) + " couples " +
                                  (v == pair.leaf ? "a leaf" : "a hub") +
                                  " of a condensed pair to another pair or index");
    }
    auto& list = partner_list[pair_of[v]];
    if (std::find(list.begin(), list.end(), w) == list.end()) list.push_back(w);
  }
  pairs_.resize(static_cast<std::size_t>(pair_count));
  int slots = 0;
  for (int o = 0; o < pair_count; ++o) {
    PairData& d = pairs_[o];
    d.leaf = layout_.pairs[o].leaf;
    d.hub = layout_.pairs[o].hub;
    d.partner_begin = static_cast<int>(partners_.size());
    const auto& list = partner_list[o];
    if (!list.empty()) {
      int f = front_count;
      for (int w : list) f = std::min(f, front_of[w]);
      for (int w : list) {
        if (positionIn(f, w) < 0) {
          throw std::invalid_argument("condensed KKT index " + std::to_string(d.hub) +
                                      " couples to indices of more than one front");
        }
      }
      d.front = f;
    }
    for (int w : list) {
      slot_of[couplingKey(n, d.hub, w)] = slots;
      partners_.push_back({w, slots++});
    }
    d.partner_end = static_cast<int>(partners_.size());
    d.update_begin = static_cast<int>(update_offset_.size());
    if (d.front >= 0) {
      const FrontData& fd = fronts_[d.front];
      const int size = static_cast<int>(fd.index.size());
      for (int a = d.partner_begin; a < d.partner_end; ++a) {
        for (int b = d.partner_begin; b <= a; ++b) {
          update_offset_.push_back(fd.offset +
                                   lowerOffset(size, positionIn(d.front, partners_[a].index),
                                               positionIn(d.front, partners_[b].index)));
        }
      }
    }
  }

  entries_.resize(nonzeros);
  for (int e = 0; e < nonzeros; ++e) {
    const std::optional<EntryTarget> t = targetOf(entry[e].first, entry[e].second);
    if (!t) {
      throw std::invalid_argument("KKT " + entryName(e, rows[e], cols[e]) +
                                  " couples two blocks that are not neighbours");
    }
    entries_[e] = *t;
  }

  for (int i = 0; i < relays; ++i) {
    const int copy = n0 + i;
    const int relay = n0 + relays + i;
    const auto to_copy = targetOf(relay, copy);
    const auto to_source = targetOf(relay, layout_.relay.source[i]);
    if (!to_copy || !to_source || to_copy->kind != Target::Front ||
        to_source->kind != Target::Front) {
      throw std::invalid_argument("relay " + std::to_string(i) +
                                  " does not meet its copy and its source in a front");
    }
    fixed_.push_back({to_copy->where, 1.0});
    fixed_.push_back({to_source->where, -1.0});
  }

  storage_.assign(storage, 0.0);
  swap_.assign(pivots, 0);
  kind_.assign(pivots, 0);
  pair_block_.assign(3 * pairs_.size(), 0.0);
  coupling_.assign(static_cast<std::size_t>(slots), 0.0);
  scratch_.assign(3 * static_cast<std::size_t>(largest), 0.0);
  gathered_.assign(static_cast<std::size_t>(largest), 0.0);
  if (relays > 0) extended_rhs_.assign(static_cast<std::size_t>(n), 0.0);
}

int BlockChainKkt::positionIn(int f, int i) const {
  if (front_of_[i] == f) return own_position_[i];
  const auto& trailing = layout_.fronts[f].trailing;
  const auto it = std::find(trailing.begin(), trailing.end(), i);
  if (it == trailing.end()) return -1;
  return static_cast<int>(layout_.fronts[f].own.size() + (it - trailing.begin()));
}

std::pair<int, int> BlockChainKkt::relayed(int r, int c) const {
  if (relay_row_[r] && copy_of_[c] >= 0) return {r, copy_of_[c]};
  if (relay_row_[c] && copy_of_[r] >= 0) return {copy_of_[r], c};
  return {r, c};
}

std::optional<BlockChainKkt::EntryTarget> BlockChainKkt::targetOf(int r, int c) const {
  if (pair_of_[r] >= 0 && pair_of_[r] == pair_of_[c]) {
    const PairData& d = pairs_[pair_of_[r]];
    const std::size_t slot = r != c ? 1 : (r == d.leaf ? 0 : 2);
    return EntryTarget{Target::PairBlock, 3 * static_cast<std::size_t>(pair_of_[r]) + slot};
  }
  if (pair_of_[r] >= 0 || pair_of_[c] >= 0) {
    const int v = pair_of_[r] >= 0 ? r : c;
    const int w = v == r ? c : r;
    if (v != pairs_[pair_of_[v]].hub || pair_of_[w] >= 0) return std::nullopt;
    const auto it = slot_of_.find(couplingKey(layout_.extendedDimension(), v, w));
    if (it == slot_of_.end()) return std::nullopt;
    return EntryTarget{Target::Coupling, static_cast<std::size_t>(it->second)};
  }
  // In the first front that holds both; none when no front does.
  const int f = std::min(front_of_[r], front_of_[c]);
  const int pr = positionIn(f, r);
  const int pc = positionIn(f, c);
  if (pr < 0 || pc < 0) return std::nullopt;
  const int size = static_cast<int>(fronts_[f].index.size());
  return EntryTarget{Target::Front, fronts_[f].offset + lowerOffset(size, pr, pc)};
}

std::optional<BlockChainKkt::EntryMap> BlockChainKkt::mapPattern(int nonzeros, const int* rows,
                                                                 const int* cols,
                                                                 bool one_based) const {
  const int n0 = layout_.dimension;
  const int base = one_based ? 1 : 0;
  EntryMap map;
  map.targets_.resize(static_cast<std::size_t>(std::max(0, nonzeros)));
  for (int e = 0; e < nonzeros; ++e) {
    const int r = rows[e] - base;
    const int c = cols[e] - base;
    if (r < 0 || r >= n0 || c < 0 || c >= n0) return std::nullopt;
    const auto [rr, cc] = relayed(r, c);
    const std::optional<EntryTarget> t = targetOf(rr, cc);
    if (!t) return std::nullopt;
    map.targets_[static_cast<std::size_t>(e)] = *t;
  }
  return map;
}

FrontView BlockChainKkt::view(const FrontData& f) {
  FrontView v;
  v.a = storage_.data() + f.offset;
  v.size = static_cast<int>(f.index.size());
  v.pivots = f.own;
  v.swap = swap_.data() + f.pivot_offset;
  v.kind = kind_.data() + f.pivot_offset;
  v.scratch = scratch_.data();
  return v;
}

bool BlockChainKkt::factor(const double* values) {
  return factorEntries(entries_, values);
}

bool BlockChainKkt::factor(const EntryMap& map, const double* values) {
  return factorEntries(map.targets_, values);
}

bool BlockChainKkt::factorEntries(const std::vector<EntryTarget>& entries, const double* values) {
  // Only the lower triangles are ever read.
  for (const FrontData& f : fronts_) {
    const int size = static_cast<int>(f.index.size());
    for (int j = 0; j < size; ++j) {
      double* col = storage_.data() + f.offset + static_cast<std::size_t>(j) * size;
      std::fill(col + j, col + size, 0.0);
    }
  }
  std::fill(pair_block_.begin(), pair_block_.end(), 0.0);
  std::fill(coupling_.begin(), coupling_.end(), 0.0);
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const EntryTarget& t = entries[e];
    switch (t.kind) {
      case Target::Front:
        storage_[t.where] += values[e];
        break;
      case Target::PairBlock:
        pair_block_[t.where] += values[e];
        break;
      case Target::Coupling:
        coupling_[t.where] += values[e];
        break;
    }
  }
  for (const FixedEntry& f : fixed_) storage_[f.where] += f.value;
  inertia_ = {};
  for (std::size_t o = 0; o < pairs_.size(); ++o) {
    const PairData& d = pairs_[o];
    const double a = pair_block_[3 * o];
    const double b = pair_block_[3 * o + 1];
    const double c = pair_block_[3 * o + 2];
    const double det = a * c - b * b;
    if (!std::isfinite(det) || !(std::fabs(det) > kSingularRatio * (std::fabs(a * c) + b * b))) {
      return false;
    }
    if (det < 0.0) {
      inertia_.positive += 1;
      inertia_.negative += 1;
    } else {
      (a > 0.0 ? inertia_.positive : inertia_.negative) += 2;
    }
    // The hub row of the pair's inverse: the Schur update of its front partners.
    const double g = a / det;
    std::size_t u = d.update_begin;
    for (int p = d.partner_begin; p < d.partner_end; ++p) {
      const double vp = coupling_[partners_[p].slot] * g;
      for (int q = d.partner_begin; q <= p; ++q) {
        storage_[update_offset_[u++]] -= vp * coupling_[partners_[q].slot];
      }
    }
  }
  for (std::size_t f = 0; f < fronts_.size(); ++f) {
    const FrontData& d = fronts_[f];
    const FrontView v = view(d);
    if (!factorFront(v, inertia_)) return false;
    if (d.pass.empty()) continue;
    double* next = storage_.data() + fronts_[f + 1].offset;
    const int trailing = v.size - d.own;
    std::size_t q = 0;
    for (int t1 = 0; t1 < trailing; ++t1) {
      for (int t2 = 0; t2 <= t1; ++t2) next[d.pass[q++]] += v.at(d.own + t1, d.own + t2);
    }
  }
  const int relays = static_cast<int>(layout_.relay.source.size());
  inertia_.positive -= relays;
  inertia_.negative -= relays;
  return true;
}

void BlockChainKkt::solve(double* rhs) {
  if (extended_rhs_.empty()) {
    solveExtended(rhs);
    return;
  }
  const auto n0 = static_cast<std::ptrdiff_t>(layout_.dimension);
  std::copy(rhs, rhs + n0, extended_rhs_.begin());
  std::fill(extended_rhs_.begin() + n0, extended_rhs_.end(), 0.0);
  solveExtended(extended_rhs_.data());
  std::copy(extended_rhs_.begin(), extended_rhs_.begin() + n0, rhs);
}

void BlockChainKkt::solveExtended(double* rhs) {
  for (std::size_t o = 0; o < pairs_.size(); ++o) {
    const PairData& d = pairs_[o];
    const double a = pair_block_[3 * o];
    const double b = pair_block_[3 * o + 1];
    const double c = pair_block_[3 * o + 2];
    const double hub = (a * rhs[d.hub] - b * rhs[d.leaf]) / (a * c - b * b);
    if (hub == 0.0) continue;
    for (int p = d.partner_begin; p < d.partner_end; ++p) {
      rhs[partners_[p].index] -= coupling_[partners_[p].slot] * hub;
    }
  }
  for (const FrontData& f : fronts_) {
    const int size = static_cast<int>(f.index.size());
    for (int i = 0; i < size; ++i) gathered_[i] = rhs[f.index[i]];
    forwardFront(view(f), gathered_.data());
    for (int i = 0; i < size; ++i) rhs[f.index[i]] = gathered_[i];
  }
  for (auto it = fronts_.rbegin(); it != fronts_.rend(); ++it) {
    const FrontData& f = *it;
    const int size = static_cast<int>(f.index.size());
    for (int i = 0; i < size; ++i) gathered_[i] = rhs[f.index[i]];
    backwardFront(view(f), gathered_.data());
    for (int i = 0; i < f.own; ++i) rhs[f.index[i]] = gathered_[i];
  }
  for (std::size_t o = 0; o < pairs_.size(); ++o) {
    const PairData& d = pairs_[o];
    const double a = pair_block_[3 * o];
    const double b = pair_block_[3 * o + 1];
    const double c = pair_block_[3 * o + 2];
    double hub = rhs[d.hub];
    for (int p = d.partner_begin; p < d.partner_end; ++p) {
      hub -= coupling_[partners_[p].slot] * rhs[partners_[p].index];
    }
    const double det = a * c - b * b;
    const double leaf = rhs[d.leaf];
    rhs[d.leaf] = (c * leaf - b * hub) / det;
    rhs[d.hub] = (a * hub - b * leaf) / det;
  }
}

}  // namespace pitwall
