#include "solver/kkt/block_chain_kkt.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace pitwall {
namespace {

// A condensed pivot this small against its couplings is a zero pivot.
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

}  // namespace

BlockChainKkt::BlockChainKkt(BlockChainLayout layout, int nonzeros, const int* rows,
                             const int* cols, bool one_based)
    : layout_(std::move(layout)) {
  const int n = layout_.dimension;
  if (n <= 0) throw std::invalid_argument("KKT layout of dimension " + std::to_string(n));
  if (layout_.fronts.empty() || !layout_.fronts.back().trailing.empty()) {
    throw std::invalid_argument("the last front of a KKT layout must pass nothing on");
  }
  std::vector<int> front_of(n, -1);
  std::vector<int> own_position(n, -1);
  std::vector<int> order_of(n, -1);
  auto claim = [&](int i, const char* what) {
    if (i < 0 || i >= n) {
      throw std::invalid_argument(std::string(what) + " index " + std::to_string(i) +
                                  " outside the KKT dimension " + std::to_string(n));
    }
    if (front_of[i] >= 0 || order_of[i] >= 0) {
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
  for (int o = 0; o < static_cast<int>(layout_.condensed.size()); ++o) {
    claim(layout_.condensed[o], "condensed");
    order_of[layout_.condensed[o]] = o;
  }
  for (int i = 0; i < n; ++i) {
    if (front_of[i] < 0 && order_of[i] < 0) {
      throw std::invalid_argument("KKT index " + std::to_string(i) + " is never eliminated");
    }
  }

  // Fronts: index lists, storage, and where each trailing pair goes in the next front.
  auto positionIn = [&](int f, int i) {
    if (front_of[i] == f) return own_position[i];
    const auto& trailing = layout_.fronts[f].trailing;
    const auto it = std::find(trailing.begin(), trailing.end(), i);
    if (it == trailing.end()) return -1;
    return static_cast<int>(layout_.fronts[f].own.size() + (it - trailing.begin()));
  };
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

  // Entries: normalise, and gather the partners of every condensed index.
  std::vector<std::pair<int, int>> entry(nonzeros);
  const int base = one_based ? 1 : 0;
  std::vector<std::vector<int>> partner_list(layout_.condensed.size());
  std::unordered_map<std::uint64_t, int> slot_of;
  auto key = [n](int v, int w) {
    return static_cast<std::uint64_t>(v) * static_cast<std::uint64_t>(n) +
           static_cast<std::uint64_t>(w);
  };
  for (int e = 0; e < nonzeros; ++e) {
    const int r = rows[e] - base;
    const int c = cols[e] - base;
    if (r < 0 || r >= n || c < 0 || c >= n) {
      throw std::invalid_argument("KKT " + entryName(e, rows[e], cols[e]) +
                                  " outside the dimension " + std::to_string(n));
    }
    entry[e] = {r, c};
    if (r == c || (order_of[r] < 0 && order_of[c] < 0)) continue;
    // The partner belongs to whichever of the two is condensed first.
    int v = r;
    int w = c;
    if (order_of[v] < 0 || (order_of[w] >= 0 && order_of[w] < order_of[v])) std::swap(v, w);
    auto& list = partner_list[order_of[v]];
    if (std::find(list.begin(), list.end(), w) == list.end()) list.push_back(w);
  }
  condensed_.resize(layout_.condensed.size());
  int slots = 0;
  for (int o = 0; o < static_cast<int>(condensed_.size()); ++o) {
    CondensedData& c = condensed_[o];
    c.index = layout_.condensed[o];
    c.partner_begin = static_cast<int>(partners_.size());
    const auto& list = partner_list[o];
    const bool to_condensed =
        std::any_of(list.begin(), list.end(), [&](int w) { return order_of[w] >= 0; });
    if (to_condensed) {
      if (list.size() != 1) {
        throw std::invalid_argument("condensed KKT index " + std::to_string(c.index) +
                                    " couples to a later condensed index and to others");
      }
      c.diagonal_target = order_of[list[0]];
    } else if (!list.empty()) {
      int f = front_count;
      for (int w : list) f = std::min(f, front_of[w]);
      for (int w : list) {
        if (positionIn(f, w) < 0) {
          throw std::invalid_argument("condensed KKT index " + std::to_string(c.index) +
                                      " couples to indices of more than one front");
        }
      }
      c.front = f;
    }
    for (int w : list) {
      slot_of[key(c.index, w)] = slots;
      partners_.push_back({w, slots++});
    }
    c.partner_end = static_cast<int>(partners_.size());
    c.update_begin = static_cast<int>(update_offset_.size());
    if (c.front >= 0) {
      const FrontData& d = fronts_[c.front];
      const int size = static_cast<int>(d.index.size());
      for (int a = c.partner_begin; a < c.partner_end; ++a) {
        for (int b = c.partner_begin; b <= a; ++b) {
          update_offset_.push_back(d.offset + lowerOffset(size,
                                                          positionIn(c.front, partners_[a].index),
                                                          positionIn(c.front, partners_[b].index)));
        }
      }
    }
  }

  entries_.resize(nonzeros);
  for (int e = 0; e < nonzeros; ++e) {
    const auto [r, c] = entry[e];
    EntryTarget& t = entries_[e];
    if (r == c && order_of[r] >= 0) {
      t = {Target::CondensedDiagonal, static_cast<std::size_t>(order_of[r])};
    } else if (order_of[r] >= 0 || order_of[c] >= 0) {
      int v = r;
      int w = c;
      if (order_of[v] < 0 || (order_of[w] >= 0 && order_of[w] < order_of[v])) std::swap(v, w);
      t = {Target::Coupling, static_cast<std::size_t>(slot_of.at(key(v, w)))};
    } else {
      const int f = std::min(front_of[r], front_of[c]);
      const int pr = positionIn(f, r);
      const int pc = positionIn(f, c);
      if (pr < 0 || pc < 0) {
        throw std::invalid_argument("KKT " + entryName(e, rows[e], cols[e]) +
                                    " couples two blocks that are not neighbours");
      }
      const int size = static_cast<int>(fronts_[f].index.size());
      t = {Target::Front, fronts_[f].offset + lowerOffset(size, pr, pc)};
    }
  }

  storage_.assign(storage, 0.0);
  swap_.assign(pivots, 0);
  kind_.assign(pivots, 0);
  diagonal_.assign(condensed_.size(), 0.0);
  coupling_.assign(static_cast<std::size_t>(slots), 0.0);
  scratch_.assign(2 * static_cast<std::size_t>(largest), 0.0);
  gathered_.assign(static_cast<std::size_t>(largest), 0.0);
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
  // Only the lower triangles are ever read.
  for (const FrontData& f : fronts_) {
    const int size = static_cast<int>(f.index.size());
    for (int j = 0; j < size; ++j) {
      double* col = storage_.data() + f.offset + static_cast<std::size_t>(j) * size;
      std::fill(col + j, col + size, 0.0);
    }
  }
  std::fill(diagonal_.begin(), diagonal_.end(), 0.0);
  std::fill(coupling_.begin(), coupling_.end(), 0.0);
  for (std::size_t e = 0; e < entries_.size(); ++e) {
    const EntryTarget& t = entries_[e];
    switch (t.kind) {
      case Target::Front:
        storage_[t.where] += values[e];
        break;
      case Target::CondensedDiagonal:
        diagonal_[t.where] += values[e];
        break;
      case Target::Coupling:
        coupling_[t.where] += values[e];
        break;
    }
  }
  inertia_ = {};
  for (const CondensedData& c : condensed_) {
    const double d = diagonal_[&c - condensed_.data()];
    double largest = 0.0;
    for (int a = c.partner_begin; a < c.partner_end; ++a) {
      largest = std::max(largest, std::fabs(coupling_[partners_[a].slot]));
    }
    if (!std::isfinite(d) || !(std::fabs(d) > kSingularRatio * largest) || d == 0.0) return false;
    (d > 0.0 ? inertia_.positive : inertia_.negative) += 1;
    if (c.diagonal_target >= 0) {
      const double v = coupling_[partners_[c.partner_begin].slot];
      diagonal_[c.diagonal_target] -= v * v / d;
      continue;
    }
    std::size_t u = c.update_begin;
    for (int a = c.partner_begin; a < c.partner_end; ++a) {
      const double va = coupling_[partners_[a].slot] / d;
      for (int b = c.partner_begin; b <= a; ++b) {
        storage_[update_offset_[u++]] -= va * coupling_[partners_[b].slot];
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
  return true;
}

void BlockChainKkt::solve(double* rhs) {
  for (const CondensedData& c : condensed_) {
    const double r = rhs[c.index];
    if (r == 0.0) continue;
    const double y = r / diagonal_[&c - condensed_.data()];
    for (int a = c.partner_begin; a < c.partner_end; ++a) {
      rhs[partners_[a].index] -= coupling_[partners_[a].slot] * y;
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
  for (auto it = condensed_.rbegin(); it != condensed_.rend(); ++it) {
    const CondensedData& c = *it;
    double s = rhs[c.index];
    for (int a = c.partner_begin; a < c.partner_end; ++a) {
      s -= coupling_[partners_[a].slot] * rhs[partners_[a].index];
    }
    rhs[c.index] = s / diagonal_[&*it - condensed_.data()];
  }
}

}  // namespace pitwall
