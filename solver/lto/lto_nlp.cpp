#include "solver/lto/lto_nlp.hpp"

#include <array>
#include <cmath>
#include <utility>

#include "solver/model/jet.hpp"

namespace pitwall {
namespace {

constexpr double kHugeBound = 1e19;  // Ipopt's "no bound"

template <typename S>
std::array<S, kStageVars> stageVariables(const double* z, int k) {
  std::array<S, kStageVars> out;
  const double* zk = z + static_cast<std::ptrdiff_t>(k) * kStageVars;
  for (int i = 0; i < kStageVars; ++i) {
    if constexpr (std::is_same_v<S, double>) {
      out[i] = zk[i];
    } else {
      out[i] = S::variable(zk[i], i);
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

}  // namespace

LtoNlp::LtoNlp(const VehicleParams& vehicle, const LtoGrid& grid, double vx_max,
               std::vector<double> initial_guess, LtoProgressCallback progress)
    : vehicle_(vehicle),
      sparsity_(detectStageSparsity(vehicle)),
      grid_(grid),
      vx_max_(vx_max),
      initial_guess_(std::move(initial_guess)),
      progress_(std::move(progress)) {}

bool LtoNlp::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                          IndexStyleEnum& index_style) {
  n = stages() * kStageVars;
  m = stages() * kStageRows;
  nnz_jac_g = stages() * jacobianEntriesPerStage();
  nnz_h_lag = stages() * hessianEntriesPerStage();
  index_style = C_STYLE;
  return true;
}

bool LtoNlp::get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) {
  const VehicleParams& p = vehicle_;
  for (int k = 0; k < stages(); ++k) {
    const StageData& d = grid_.stages[k];
    Number* lo = x_l + k * kStageVars;
    Number* hi = x_u + k * kStageVars;
    // The track constraints bound n sharply; these boxes only keep Ipopt's iterates sane.
    lo[0] = -d.width_right;
    hi[0] = d.width_left;
    lo[1] = -1.2;
    hi[1] = 1.2;
    lo[2] = p.vx_min;
    hi[2] = vx_max_;
    lo[3] = -0.5 * vx_max_;
    hi[3] = 0.5 * vx_max_;
    lo[4] = -8.0;
    hi[4] = 8.0;
    lo[5] = -p.steering_max;
    hi[5] = p.steering_max;
    lo[6] = p.throttle_min;
    hi[6] = p.throttle_max;
    lo[7] = -p.steering_rate_max;
    hi[7] = p.steering_rate_max;
    lo[8] = -p.throttle_rate_max;
    hi[8] = p.throttle_rate_max;

    Number* gl = g_l + k * kStageRows;
    Number* gu = g_u + k * kStageRows;
    for (int i = 0; i < State::kSize; ++i) gl[i] = gu[i] = 0.0;
    const auto upper = stageInequalityUpperBounds(d);
    for (int i = 0; i < kStageInequalities; ++i) {
      gl[State::kSize + i] = -kHugeBound;
      gu[State::kSize + i] = upper[i];
    }
  }
  return true;
}

bool LtoNlp::get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index,
                                bool, Number*) {
  if (init_x) {
    for (Index i = 0; i < n; ++i) x[i] = initial_guess_[i];
  }
  return true;
}

bool LtoNlp::eval_f(Index, const Number* z, bool, Number& obj_value) {
  double total = 0.0;
  for (int k = 0; k < stages(); ++k) {
    total += evaluateStage(vehicle_, stageVariables<double>(z, k), grid_.stages[k], grid_.ds).cost;
  }
  obj_value = total;
  return std::isfinite(total);
}

bool LtoNlp::eval_grad_f(Index n, const Number* z, bool, Number* grad_f) {
  for (int k = 0; k < stages(); ++k) {
    const auto out =
        evaluateStage(vehicle_, stageVariables<Jet<kStageVars>>(z, k), grid_.stages[k], grid_.ds);
    for (int i = 0; i < kStageVars; ++i) grad_f[k * kStageVars + i] = out.cost.g[i];
  }
  return allFinite(grad_f, n);
}

bool LtoNlp::eval_g(Index, const Number* z, bool, Index m, Number* g) {
  const int count = stages();
  for (int k = 0; k < count; ++k) {
    const auto out =
        evaluateStage(vehicle_, stageVariables<double>(z, k), grid_.stages[k], grid_.ds);
    const double* xk = z + k * kStageVars;
    const double* xnext = z + ((k + 1) % count) * kStageVars;
    Number* gk = g + k * kStageRows;
    for (int i = 0; i < State::kSize; ++i) gk[i] = xnext[i] - xk[i] - out.step[i];
    for (int i = 0; i < kStageInequalities; ++i) gk[State::kSize + i] = out.inequalities[i];
  }
  return allFinite(g, m);
}

bool LtoNlp::eval_jac_g(Index, const Number* z, bool, Index, Index nele_jac, Index* iRow,
                        Index* jCol, Number* values) {
  const int count = stages();
  if (values == nullptr) {
    Index e = 0;
    for (int k = 0; k < count; ++k) {
      const Index row0 = k * kStageRows;
      const Index col0 = k * kStageVars;
      const Index next0 = ((k + 1) % count) * kStageVars;
      for (const auto& [row, col] : sparsity_.jacobian) {
        iRow[e] = row0 + row;
        jCol[e++] = col0 + col;
      }
      for (int i = 0; i < State::kSize; ++i) {
        iRow[e] = row0 + i;
        jCol[e++] = next0 + i;
      }
    }
    return e == nele_jac;
  }
  Index e = 0;
  for (int k = 0; k < count; ++k) {
    const auto out =
        evaluateStage(vehicle_, stageVariables<Jet<kStageVars>>(z, k), grid_.stages[k], grid_.ds);
    for (const auto& [row, col] : sparsity_.jacobian) {
      if (row < State::kSize) {
        values[e++] = -out.step[row].g[col] - (row == col ? 1.0 : 0.0);
      } else {
        values[e++] = out.inequalities[row - State::kSize].g[col];
      }
    }
    for (int i = 0; i < State::kSize; ++i) values[e++] = 1.0;
  }
  return allFinite(values, nele_jac);
}

bool LtoNlp::eval_h(Index, const Number* z, bool, Number obj_factor, Index, const Number* lambda,
                    bool, Index nele_hess, Index* iRow, Index* jCol, Number* values) {
  const int count = stages();
  if (values == nullptr) {
    Index e = 0;
    for (int k = 0; k < count; ++k) {
      const Index col0 = k * kStageVars;
      for (const auto& [i, j] : sparsity_.hessian) {
        iRow[e] = col0 + i;
        jCol[e++] = col0 + j;
      }
    }
    return e == nele_hess;
  }
  using H = HessianJet<kStageVars>;
  Index e = 0;
  for (int k = 0; k < count; ++k) {
    const auto out = evaluateStage(vehicle_, stageVariables<H>(z, k), grid_.stages[k], grid_.ds);
    const Number* lk = lambda + k * kStageRows;
    // Lagrangian of stage k: sigma cost + lambda^T g; the defect's linear part has no curvature.
    H::Hessian hess = obj_factor * out.cost.h;
    for (int i = 0; i < State::kSize; ++i) hess.noalias() -= lk[i] * out.step[i].h;
    for (int i = 0; i < kStageInequalities; ++i) {
      hess.noalias() += lk[State::kSize + i] * out.inequalities[i].h;
    }
    for (const auto& [i, j] : sparsity_.hessian) values[e++] = hess(i, j);
  }
  return allFinite(values, nele_hess);
}

void LtoNlp::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                               const Number*, Index, const Number*, const Number*, Number,
                               const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  return_status_ = status;
  finalized_ = true;
  solution_.assign(x, x + n);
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
