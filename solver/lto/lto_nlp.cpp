#include "solver/lto/lto_nlp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include "solver/lto/lto_defects.hpp"
#include "solver/model/hessian_tape.hpp"
#include "solver/model/jet.hpp"

namespace pitwall {
namespace {

constexpr double kHugeBound = 1e19;  // Ipopt's "no bound"

template <typename S>
std::array<S, kStageVars> stageVariables(const double* z, int p) {
  std::array<S, kStageVars> out;
  const double* zp = z + static_cast<std::ptrdiff_t>(p) * kStageVars;
  for (int i = 0; i < kStageVars; ++i) {
    if constexpr (std::is_same_v<S, double>) {
      out[i] = zp[i];
    } else {
      out[i] = S::variable(zp[i], i);
    }
  }
  return out;
}

bool allFinite(const double* v, int count) {
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

std::size_t at(int p, int row, int rows) {
  return static_cast<std::size_t>(p) * static_cast<std::size_t>(rows) +
         static_cast<std::size_t>(row);
}

}  // namespace

LtoNlp::LtoNlp(const VehicleParams& vehicle, const LtoGrid& grid, double vx_max,
               std::vector<double> initial_guess, LtoProgressCallback progress,
               std::optional<double> energy_budget_kwh)
    : vehicle_(vehicle),
      sparsity_(detectStageSparsity(vehicle, energy_budget_kwh.has_value())),
      ineq_count_(stageInequalityCount(vehicle)),
      grid_(grid),
      table_(schemeTable(grid.scheme)),
      vx_max_(vx_max),
      energy_budget_kwh_(energy_budget_kwh),
      initial_guess_(std::move(initial_guess)),
      progress_(std::move(progress)) {
  rows_per_interval_ = ltoRowsPerInterval(table_, ineq_count_);
  int entries = 0;
  for (int d = 0; d < table_.defect_blocks; ++d) {
    const DefectBlock& block = table_.block[d];
    for (int i = 0; i < State::kSize; ++i) {
      for (int t = 0; t < block.terms; ++t) {
        entries += block.term[t].rate_coeff == 0.0
                       ? 1
                       : static_cast<int>(sparsity_.rate_columns[i].size());
      }
    }
  }
  entries += table_.points_per_interval * static_cast<int>(sparsity_.inequality.size());
  jacobian_entries_per_interval_ = entries;

  const auto n = static_cast<std::size_t>(points());
  rates_.resize(n * State::kSize);
  ineq_.resize(n * ineq_count_);
  rate_grad_.resize(n * State::kSize * kStageVars);
  ineq_grad_.resize(n * ineq_count_ * kStageVars);
  rate_weight_.resize(n * State::kSize);
  if (hasEnergyRow()) energy_grad_.resize(n * kStageVars);
}

void LtoNlp::evaluatePoints(const Number* z) {
  energy_kwh_ = 0.0;
  for (int p = 0; p < points(); ++p) {
    const auto out = evaluateStage(vehicle_, stageVariables<double>(z, p), grid_.stages[p]);
    energy_kwh_ += grid_.time_weight[p] * out.energy_rate;
    for (int i = 0; i < State::kSize; ++i) rates_[at(p, i, State::kSize)] = out.rate[i];
    for (int i = 0; i < ineq_count_; ++i) {
      ineq_[at(p, i, ineq_count_)] = out.inequalities[i];
    }
  }
}

void LtoNlp::evaluatePointGradients(const Number* z) {
  for (int p = 0; p < points(); ++p) {
    const auto out =
        evaluateStage(vehicle_, stageVariables<Jet<kStageVars>>(z, p), grid_.stages[p]);
    for (int i = 0; i < State::kSize; ++i) {
      for (int c = 0; c < kStageVars; ++c) {
        rate_grad_[at(p, i, State::kSize) * kStageVars + c] = out.rate[i].g[c];
      }
    }
    for (int i = 0; i < ineq_count_; ++i) {
      for (int c = 0; c < kStageVars; ++c) {
        ineq_grad_[at(p, i, ineq_count_) * kStageVars + c] = out.inequalities[i].g[c];
      }
    }
    if (hasEnergyRow()) {
      for (int c = 0; c < kStageVars; ++c) {
        energy_grad_[static_cast<std::size_t>(p) * kStageVars + c] =
            grid_.time_weight[p] * out.energy_rate.g[c];
      }
    }
  }
}

bool LtoNlp::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                          IndexStyleEnum& index_style) {
  n = points() * kStageVars;
  m = intervalRows() + (hasEnergyRow() ? 1 : 0);
  nnz_jac_g = intervals() * jacobian_entries_per_interval_ +
              (hasEnergyRow() ? points() * static_cast<int>(sparsity_.energy_columns.size()) : 0);
  nnz_h_lag = points() * hessianEntriesPerPoint();
  index_style = C_STYLE;
  return true;
}

bool LtoNlp::get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) {
  for (int q = 0; q < points(); ++q) {
    const StageBounds box = stageVariableBounds(vehicle_, grid_.stages[q], vx_max_);
    std::copy(box.lower.begin(), box.lower.end(), x_l + q * kStageVars);
    std::copy(box.upper.begin(), box.upper.end(), x_u + q * kStageVars);
  }
  const int defect_rows = table_.defect_blocks * State::kSize;
  for (int k = 0; k < intervals(); ++k) {
    Number* gl = g_l + k * rows_per_interval_;
    Number* gu = g_u + k * rows_per_interval_;
    for (int i = 0; i < defect_rows; ++i) gl[i] = gu[i] = 0.0;
    for (int j = 0; j < table_.points_per_interval; ++j) {
      const auto upper =
          stageInequalityUpperBounds(grid_.stages[k * table_.points_per_interval + j]);
      for (int i = 0; i < ineq_count_; ++i) {
        gl[defect_rows + j * ineq_count_ + i] = -kHugeBound;
        gu[defect_rows + j * ineq_count_ + i] = upper[i];
      }
    }
  }
  if (hasEnergyRow()) {
    g_l[intervalRows()] = -kHugeBound;
    g_u[intervalRows()] = *energy_budget_kwh_;
  }
  return true;
}

bool LtoNlp::get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                                Number* z_U, Index m, bool init_lambda, Number* lambda) {
  if (init_x) std::copy_n(initial_guess_.begin(), n, x);
  const LtoMultipliers& w = starting_multipliers_;
  if (init_z) {
    if (w.z_lower.size() != static_cast<std::size_t>(n)) return false;
    std::copy_n(w.z_lower.begin(), n, z_L);
    std::copy_n(w.z_upper.begin(), n, z_U);
  }
  if (init_lambda) {
    if (w.lambda.size() != static_cast<std::size_t>(intervalRows())) return false;
    std::copy_n(w.lambda.begin(), intervalRows(), lambda);
    if (hasEnergyRow()) lambda[m - 1] = w.energy;
  }
  return true;
}

bool LtoNlp::eval_f(Index, const Number* z, bool, Number& obj_value) {
  double total = 0.0;
  for (int p = 0; p < points(); ++p) {
    total += pointCost(evaluateStage(vehicle_, stageVariables<double>(z, p), grid_.stages[p]),
                       grid_.time_weight[p], grid_.regularization_weight[p]);
  }
  obj_value = total;
  return std::isfinite(total);
}

bool LtoNlp::eval_grad_f(Index n, const Number* z, bool, Number* grad_f) {
  for (int p = 0; p < points(); ++p) {
    const auto cost =
        pointCost(evaluateStage(vehicle_, stageVariables<Jet<kStageVars>>(z, p), grid_.stages[p]),
                  grid_.time_weight[p], grid_.regularization_weight[p]);
    for (int i = 0; i < kStageVars; ++i) grad_f[p * kStageVars + i] = cost.g[i];
  }
  return allFinite(grad_f, n);
}

bool LtoNlp::eval_g(Index, const Number* z, bool, Index m, Number* g) {
  evaluatePoints(z);
  const int ppi = table_.points_per_interval;
  for (int k = 0; k < intervals(); ++k) {
    Number* gk = g + k * rows_per_interval_;
    int row = 0;
    for (int d = 0; d < table_.defect_blocks; ++d) {
      for (int i = 0; i < State::kSize; ++i) {
        gk[row++] = defectValue(grid_, table_.block[d], k, i, z, rates_.data());
      }
    }
    for (int j = 0; j < ppi; ++j) {
      for (int i = 0; i < ineq_count_; ++i) {
        gk[row++] = ineq_[at(k * ppi + j, i, ineq_count_)];
      }
    }
  }
  if (hasEnergyRow()) g[intervalRows()] = energy_kwh_;
  return allFinite(g, m);
}

bool LtoNlp::eval_jac_g(Index, const Number* z, bool, Index, Index nele_jac, Index* iRow,
                        Index* jCol, Number* values) {
  const int ppi = table_.points_per_interval;
  const bool structure = values == nullptr;
  if (!structure) evaluatePointGradients(z);
  Index e = 0;
  for (int k = 0; k < intervals(); ++k) {
    const Index row0 = k * rows_per_interval_;
    for (int d = 0; d < table_.defect_blocks; ++d) {
      const DefectBlock& block = table_.block[d];
      for (int i = 0; i < State::kSize; ++i) {
        const Index row = row0 + d * State::kSize + i;
        for (int t = 0; t < block.terms; ++t) {
          const DefectTerm& term = block.term[t];
          const int p = termPoint(grid_, k, term);
          const Index col0 = p * kStageVars;
          if (term.rate_coeff == 0.0) {
            if (structure) {
              iRow[e] = row;
              jCol[e] = col0 + i;
            } else {
              values[e] = term.state_coeff;
            }
            ++e;
            continue;
          }
          const double b = term.rate_coeff * grid_.interval_ds[k];
          const double* grad = rate_grad_.data() + at(p, i, State::kSize) * kStageVars;
          for (int c : sparsity_.rate_columns[i]) {
            if (structure) {
              iRow[e] = row;
              jCol[e] = col0 + c;
            } else {
              values[e] = b * grad[c] + (c == i ? term.state_coeff : 0.0);
            }
            ++e;
          }
        }
      }
    }
    const Index ineq_row0 = row0 + table_.defect_blocks * State::kSize;
    for (int j = 0; j < ppi; ++j) {
      const int p = k * ppi + j;
      for (const auto& [r, c] : sparsity_.inequality) {
        if (structure) {
          iRow[e] = ineq_row0 + j * ineq_count_ + r;
          jCol[e] = p * kStageVars + c;
        } else {
          values[e] = ineq_grad_[at(p, r, ineq_count_) * kStageVars + c];
        }
        ++e;
      }
    }
  }
  if (hasEnergyRow()) {
    for (int p = 0; p < points(); ++p) {
      for (int c : sparsity_.energy_columns) {
        if (structure) {
          iRow[e] = intervalRows();
          jCol[e] = p * kStageVars + c;
        } else {
          values[e] = energy_grad_[static_cast<std::size_t>(p) * kStageVars + c];
        }
        ++e;
      }
    }
  }
  return e == nele_jac && (structure || allFinite(values, nele_jac));
}

bool LtoNlp::eval_h(Index, const Number* z, bool, Number obj_factor, Index, const Number* lambda,
                    bool, Index nele_hess, Index* iRow, Index* jCol, Number* values) {
  const int ppi = table_.points_per_interval;
  if (values == nullptr) {
    Index e = 0;
    for (int p = 0; p < points(); ++p) {
      const Index col0 = p * kStageVars;
      for (const auto& [i, j] : sparsity_.hessian) {
        iRow[e] = col0 + i;
        jCol[e++] = col0 + j;
      }
    }
    return e == nele_hess;
  }
  gatherRateWeights(grid_, table_, rows_per_interval_, lambda, rate_weight_);
  Index e = 0;
  HessianTape<kStageVars>::Hessian hess;
  for (int p = 0; p < points(); ++p) {
    const auto out = evaluateStage(vehicle_, hessian_tape_.variables(stageVariables<double>(z, p)),
                                   grid_.stages[p]);
    const int k = p / ppi;
    const int j = p % ppi;
    const Number* lg =
        lambda + k * rows_per_interval_ + table_.defect_blocks * State::kSize + j * ineq_count_;
    // The defects' a_t x terms are linear: only the rates, the cost and the inequalities curve.
    hessian_tape_.seed(pointCost(out, grid_.time_weight[p], grid_.regularization_weight[p]),
                       obj_factor);
    for (int i = 0; i < State::kSize; ++i) {
      hessian_tape_.seed(out.rate[i], rate_weight_[at(p, i, State::kSize)]);
    }
    for (int i = 0; i < ineq_count_; ++i) hessian_tape_.seed(out.inequalities[i], lg[i]);
    if (hasEnergyRow()) {
      hessian_tape_.seed(out.energy_rate, grid_.time_weight[p] * lambda[intervalRows()]);
    }
    hessian_tape_.hessian(hess);
    for (const auto& [a, b] : sparsity_.hessian) values[e++] = hess(a, b);
  }
  return allFinite(values, nele_hess);
}

void LtoNlp::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                               const Number* z_L, const Number* z_U, Index m, const Number*,
                               const Number* lambda, Number, const Ipopt::IpoptData*,
                               Ipopt::IpoptCalculatedQuantities*) {
  return_status_ = status;
  finalized_ = true;
  solution_.assign(x, x + n);
  multipliers_.z_lower.assign(z_L, z_L + n);
  multipliers_.z_upper.assign(z_U, z_U + n);
  multipliers_.lambda.assign(lambda, lambda + intervalRows());
  multipliers_.energy = hasEnergyRow() ? lambda[m - 1] : 0.0;
}

bool LtoNlp::intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj_value,
                                   Number inf_pr, Number inf_du, Number mu, Number, Number, Number,
                                   Number, Index, const Ipopt::IpoptData*,
                                   Ipopt::IpoptCalculatedQuantities*) {
  last_iteration_ = iter;
  if (!progress_) return true;
  return progress_(LtoProgress{iter, obj_value, inf_pr, inf_du, mu});
}

}  // namespace pitwall
