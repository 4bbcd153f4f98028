#include "solver/kkt/bordered_kkt.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace pitwall {
namespace {

// An entry of S this small against the sum of the magnitudes it was computed from (|P| and the
// terms of C^T W) is roundoff: it is taken as zero, so a border that only cancels is singular.
constexpr double kCancelled = 1e-13;

std::size_t columnOffset(int rows, int column) {
  return static_cast<std::size_t>(column) * static_cast<std::size_t>(rows);
}

}  // namespace

BorderedKkt::BorderedKkt(BorderedLayout layout, int nonzeros, const int* rows, const int* cols,
                         bool one_based)
    : dimension_(layout.dimension), border_(std::move(layout.border)) {
  const int b = static_cast<int>(border_.size());
  const int n = dimension_ - b;
  if (layout.chain.dimension != n) {
    throw std::invalid_argument("a bordered KKT layout of dimension " + std::to_string(dimension_) +
                                " with a border of " + std::to_string(b) +
                                " needs a chain of dimension " + std::to_string(n) + ", not " +
                                std::to_string(layout.chain.dimension));
  }
  chain_of_.assign(static_cast<std::size_t>(dimension_), 0);
  for (int a = 0; a < b; ++a) {
    const int i = border_[a];
    if (i < 0 || i >= dimension_ || chain_of_[i] < 0) {
      throw std::invalid_argument("KKT border index " + std::to_string(i) +
                                  " is outside the dimension " + std::to_string(dimension_) +
                                  " or repeated");
    }
    chain_of_[i] = -1 - a;  // the slot, until the chain is numbered
  }
  std::vector<int> slot_of(static_cast<std::size_t>(dimension_), -1);
  whole_of_.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < dimension_; ++i) {
    if (chain_of_[i] < 0) {
      slot_of[i] = -1 - chain_of_[i];
      chain_of_[i] = -1;
    } else {
      chain_of_[i] = static_cast<int>(whole_of_.size());
      whole_of_.push_back(i);
    }
  }

  const int base = one_based ? 1 : 0;
  std::vector<int> chain_rows;
  std::vector<int> chain_cols;
  for (int e = 0; e < nonzeros; ++e) {
    const int r = rows[e] - base;
    const int c = cols[e] - base;
    if (r < 0 || r >= dimension_ || c < 0 || c >= dimension_) {
      throw std::invalid_argument("KKT entry " + std::to_string(e) + " (" +
                                  std::to_string(rows[e]) + ", " + std::to_string(cols[e]) +
                                  ") outside the dimension " + std::to_string(dimension_));
    }
    if (b == 0) continue;  // no border: the chain takes the whole pattern as it is (below)
    const int sr = slot_of[r];
    const int sc = slot_of[c];
    if (sr < 0 && sc < 0) {
      chain_entries_.push_back(e);
      chain_rows.push_back(chain_of_[r]);
      chain_cols.push_back(chain_of_[c]);
    } else if (sr >= 0 && sc >= 0) {
      own_.push_back({e, std::max(sr, sc), std::min(sr, sc)});
    } else {
      coupling_.push_back({e, sr >= 0 ? sr : sc, sr >= 0 ? chain_of_[c] : chain_of_[r]});
    }
  }
  if (b == 0) {
    chain_ =
        std::make_unique<BlockChainKkt>(std::move(layout.chain), nonzeros, rows, cols, one_based);
  } else {
    chain_ = std::make_unique<BlockChainKkt>(std::move(layout.chain),
                                             static_cast<int>(chain_entries_.size()),
                                             chain_rows.data(), chain_cols.data(), false);
  }

  chain_values_.assign(chain_entries_.size(), 0.0);
  columns_.assign(columnOffset(n, b), 0.0);
  solved_.assign(columns_.size(), 0.0);
  schur_.assign(static_cast<std::size_t>(b) * static_cast<std::size_t>(b), 0.0);
  magnitude_.assign(schur_.size(), 0.0);
  swap_.assign(static_cast<std::size_t>(b), 0);
  kind_.assign(static_cast<std::size_t>(b), 0);
  scratch_.assign(3 * static_cast<std::size_t>(b), 0.0);
  chain_rhs_.assign(b > 0 ? static_cast<std::size_t>(n) : 0, 0.0);
  border_rhs_.assign(static_cast<std::size_t>(b), 0.0);
}

FrontView BorderedKkt::schurView() {
  FrontView v;
  v.a = schur_.data();
  v.size = borderSize();
  v.pivots = v.size;
  v.swap = swap_.data();
  v.kind = kind_.data();
  v.scratch = scratch_.data();
  return v;
}

bool BorderedKkt::factor(const double* values) {
  const int b = borderSize();
  if (b == 0) {
    const bool ok = chain_->factor(values);
    inertia_ = chain_->inertia();
    return ok;
  }
  for (std::size_t k = 0; k < chain_entries_.size(); ++k) {
    chain_values_[k] = values[chain_entries_[k]];
  }
  if (!chain_->factor(chain_values_.data())) return false;
  const int n = dimension_ - b;

  std::fill(columns_.begin(), columns_.end(), 0.0);
  for (const BorderEntry& t : coupling_)
    columns_[columnOffset(n, t.slot) + t.index] += values[t.entry];
  std::fill(schur_.begin(), schur_.end(), 0.0);
  for (const BorderEntry& t : own_) schur_[columnOffset(b, t.index) + t.slot] += values[t.entry];
  for (int a = 0; a < b; ++a) {
    for (int c = a; c < b; ++c) {
      const std::size_t at = columnOffset(b, a) + c;
      magnitude_[at] = std::fabs(schur_[at]);
    }
  }
  for (int a = 0; a < b; ++a) {
    const double* column = columns_.data() + columnOffset(n, a);
    double* w = solved_.data() + columnOffset(n, a);
    std::copy(column, column + n, w);
    if (std::any_of(column, column + n, [](double v) { return v != 0.0; })) chain_->solve(w);
  }
  // S = P - C^T W, lower triangle: S(c, a) for c >= a.
  for (int a = 0; a < b; ++a) {
    const double* w = solved_.data() + columnOffset(n, a);
    for (int c = a; c < b; ++c) {
      const double* column = columns_.data() + columnOffset(n, c);
      double dot = 0.0;
      double size = 0.0;
      for (int i = 0; i < n; ++i) {
        const double term = column[i] * w[i];
        dot += term;
        size += std::fabs(term);
      }
      const std::size_t at = columnOffset(b, a) + c;
      schur_[at] -= dot;
      magnitude_[at] += size;
      if (!(std::fabs(schur_[at]) > kCancelled * magnitude_[at])) schur_[at] = 0.0;
    }
  }
  Inertia border;
  if (!factorFront(schurView(), border)) return false;
  inertia_ = chain_->inertia();
  inertia_.positive += border.positive;
  inertia_.negative += border.negative;
  return true;
}

void BorderedKkt::solve(double* rhs) {
  const int b = borderSize();
  if (b == 0) {
    chain_->solve(rhs);
    return;
  }
  const int n = dimension_ - b;
  for (int i = 0; i < n; ++i) chain_rhs_[i] = rhs[whole_of_[i]];
  for (int a = 0; a < b; ++a) border_rhs_[a] = rhs[border_[a]];
  chain_->solve(chain_rhs_.data());
  for (int a = 0; a < b; ++a) {
    const double* column = columns_.data() + columnOffset(n, a);
    double dot = 0.0;
    for (int i = 0; i < n; ++i) dot += column[i] * chain_rhs_[i];
    border_rhs_[a] -= dot;
  }
  const FrontView s = schurView();
  forwardFront(s, border_rhs_.data());
  backwardFront(s, border_rhs_.data());
  for (int a = 0; a < b; ++a) {
    const double xb = border_rhs_[a];
    if (xb == 0.0) continue;
    const double* w = solved_.data() + columnOffset(n, a);
    for (int i = 0; i < n; ++i) chain_rhs_[i] -= w[i] * xb;
  }
  for (int i = 0; i < n; ++i) rhs[whole_of_[i]] = chain_rhs_[i];
  for (int a = 0; a < b; ++a) rhs[border_[a]] = border_rhs_[a];
}

double BorderedKkt::factorFlops() const {
  return chain_->factorFlops();
}

std::unique_ptr<BlockChainKkt> BorderedKkt::releaseChain() {
  if (!border_.empty()) return nullptr;
  return std::move(chain_);
}

}  // namespace pitwall
