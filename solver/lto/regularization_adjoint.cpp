#include "solver/lto/regularization_adjoint.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include <IpTNLP.hpp>

#include "solver/kkt/block_chain_kkt.hpp"
#include "solver/kkt/bordered_kkt.hpp"
#include "solver/kkt/lto_kkt_layout.hpp"
#include "solver/lto/lto_nlp.hpp"
#include "solver/model/jet.hpp"

namespace pitwall {
namespace {

// Ipopt relaxes every bound by this much of max(1, |bound|) (its bound_relax_factor default),
// so the final iterate's distance to a bound is measured from the relaxed one.
constexpr double kBoundRelax = 1e-8;
// The smallest distance to a bound a Sigma is taken over: a point on or past a relaxed bound
// (Ipopt stops within its tolerance) counts as strongly active.
constexpr double kMinDistance = 1e-14;
constexpr double kNoBound = 1e19;  // Ipopt's "no bound" (lto_nlp.cpp)
// (delta_x, delta_c) tried in turn until K factorises with the inertia of a local minimum. A
// degenerate solution (an active constraint whose gradient depends on the others', a
// multiplier at 0 on an active bound) makes K singular; Ipopt's own last iterations then solved
// with a delta_c of this order. The sensitivity is then that of the slightly regularised system;
// the finite-difference check (docs/lto.md) measures what that costs.
constexpr std::array<std::pair<double, double>, 5> kRegularizations = {
    {{0.0, 0.0}, {0.0, 1e-9}, {1e-8, 1e-9}, {1e-6, 1e-8}, {1e-4, 1e-8}}};
// A regularised solve is refined against the unregularised K (residual against K, correction
// from the regularised factors) while each step at least halves the residual, at most this
// often, and until the residual is this small against the right-hand side's.
constexpr int kMaxRefinements = 20;
constexpr double kRefinedResidual = 1e-12;

double relaxed(double bound, double direction) {
  return bound + direction * kBoundRelax * std::max(1.0, std::abs(bound));
}

double barrierDiagonal(double multiplier, double distance) {
  return std::max(0.0, multiplier) / std::max(distance, kMinDistance);
}

// The triplets of K in Ipopt's order, 0-based.
struct Triplets {
  std::vector<int> rows;
  std::vector<int> cols;
  std::vector<double> values;
  void add(int r, int c, double v) {
    rows.push_back(r);
    cols.push_back(c);
    values.push_back(v);
  }
  // y = K x for the symmetric K of this pattern with the given values, one triangle of it
  // (Ipopt's format; an entry may repeat, and repeats add).
  void multiply(const std::vector<double>& with_values, const std::vector<double>& x,
                std::vector<double>& y) const {
    std::fill(y.begin(), y.end(), 0.0);
    for (std::size_t e = 0; e < with_values.size(); ++e) {
      const auto r = static_cast<std::size_t>(rows[e]);
      const auto c = static_cast<std::size_t>(cols[e]);
      y[r] += with_values[e] * x[c];
      if (r != c) y[c] += with_values[e] * x[r];
    }
  }
};

double norm(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x * x;
  return std::sqrt(sum);
}

}  // namespace

std::optional<RegularizationAdjoint> regularizationAdjoint(
    const VehicleParams& vehicle, const LtoGrid& grid, double vx_max, const std::vector<double>& z,
    const LtoMultipliers& m, std::optional<double> energy_budget_kwh, BlockChainKkt* analysed) {
  using Index = Ipopt::Index;
  // The NLP the solve built: its Jacobian, Hessian and bounds are K's, from the same code. An
  // energy budget is one more inequality row, the NLP's last, over every point.
  Ipopt::SmartPtr<LtoNlp> nlp = new LtoNlp(vehicle, grid, vx_max, {}, {}, energy_budget_kwh);
  const int lap_rows = energy_budget_kwh ? 1 : 0;
  Index n = 0, mrows = 0, nnz_jac = 0, nnz_h = 0;
  Ipopt::TNLP::IndexStyleEnum style = Ipopt::TNLP::C_STYLE;
  nlp->get_nlp_info(n, mrows, nnz_jac, nnz_h, style);
  const auto un = static_cast<std::size_t>(n);
  const auto um = static_cast<std::size_t>(mrows);
  std::vector<double> x_l(un), x_u(un), g_l(um), g_u(um), g(um);
  nlp->get_bounds_info(n, x_l.data(), x_u.data(), mrows, g_l.data(), g_u.data());
  std::vector<Index> jr(static_cast<std::size_t>(nnz_jac)), jc(jr.size());
  std::vector<double> jv(jr.size());
  std::vector<Index> hr(static_cast<std::size_t>(nnz_h)), hc(hr.size());
  std::vector<double> hv(hr.size());
  // The rows' multipliers in the NLP's order: the intervals' rows, then the budget's.
  std::vector<double> lambda = m.lambda;
  if (lap_rows) lambda.push_back(m.energy);
  if (lambda.size() != um) return std::nullopt;
  // Each evaluation says false on a non-finite value: then there is no system to solve.
  const bool finite =
      nlp->eval_g(n, z.data(), true, mrows, g.data()) &&
      nlp->eval_jac_g(n, z.data(), true, mrows, nnz_jac, jr.data(), jc.data(), nullptr) &&
      nlp->eval_jac_g(n, z.data(), false, mrows, nnz_jac, nullptr, nullptr, jv.data()) &&
      nlp->eval_h(n, z.data(), true, 1.0, mrows, lambda.data(), true, nnz_h, hr.data(), hc.data(),
                  nullptr) &&
      nlp->eval_h(n, z.data(), false, 1.0, mrows, lambda.data(), false, nnz_h, nullptr, nullptr,
                  hv.data());
  if (!finite) return std::nullopt;

  // Rows: equalities (g_l == g_u) become y_c, the others (upper bounds only) y_d and a slack.
  std::vector<int> kkt_row(um);
  int equalities = 0;
  int inequalities = 0;
  for (std::size_t r = 0; r < um; ++r) {
    kkt_row[r] = g_l[r] == g_u[r] ? equalities++ : inequalities++;
  }
  const int slack0 = n;
  const int eq0 = n + inequalities;
  const int ineq0 = eq0 + equalities;
  const int dimension = ineq0 + inequalities;

  RegularizationAdjoint adj;
  adj.sigma_lower.resize(un);
  adj.sigma_upper.resize(un);
  adj.sigma_slack.resize(static_cast<std::size_t>(inequalities));
  Triplets k;
  for (std::size_t e = 0; e < hv.size(); ++e) k.add(hr[e], hc[e], hv[e]);
  for (std::size_t v = 0; v < un; ++v) {
    adj.sigma_lower[v] = barrierDiagonal(m.z_lower[v], z[v] - relaxed(x_l[v], -1.0));
    adj.sigma_upper[v] = barrierDiagonal(m.z_upper[v], relaxed(x_u[v], 1.0) - z[v]);
    k.add(static_cast<int>(v), static_cast<int>(v), adj.sigma_lower[v] + adj.sigma_upper[v]);
  }
  for (std::size_t e = 0; e < jv.size(); ++e) {
    const auto r = static_cast<std::size_t>(jr[e]);
    const int row = g_l[r] == g_u[r] ? eq0 + kkt_row[r] : ineq0 + kkt_row[r];
    k.add(row, jc[e], jv[e]);
  }
  for (std::size_t r = 0; r < um; ++r) {
    if (g_l[r] == g_u[r]) continue;
    const int d = kkt_row[r];
    const double upper = g_u[r] < kNoBound ? relaxed(g_u[r], 1.0) : kNoBound;
    const double sigma = barrierDiagonal(lambda[r], upper - g[r]);
    adj.sigma_slack[static_cast<std::size_t>(d)] = sigma;
    k.add(slack0 + d, slack0 + d, sigma);
    k.add(ineq0 + d, slack0 + d, -1.0);
  }

  const SchemeTable& table = schemeTable(grid.scheme);
  const LtoKktShape shape{grid.pointCount(),
                          grid.intervalCount(),
                          table.points_per_interval,
                          table.defect_blocks * State::kSize,
                          (inequalities - lap_rows) / grid.pointCount(),
                          kStageVars,
                          lap_rows};
  if (shape.kktDimension() != dimension) return std::nullopt;
  // Where a regularisation goes, as Ipopt adds it when K is singular or has the wrong inertia:
  // +delta_x on the variables, -delta_c on the multipliers' diagonal.
  const std::size_t x_diagonal = hv.size();  // the Sigma_x entries follow the Hessian's
  const std::size_t y_diagonal = k.values.size();
  for (int r = eq0; r < dimension; ++r) k.add(r, r, 0.0);
  const std::vector<double> base = k.values;
  const int nonzeros = static_cast<int>(k.values.size());
  // The solve's analysis when K fits it (no budget, and the solve's last system was the NLP's):
  // the symbolic work and the first touch of the fronts' storage are then the solve's. Else an
  // analysis of its own, with a budget's slack and multiplier (they couple to every point) as
  // the border around the chain, as in the solve's own factorisations (bordered_kkt.hpp).
  std::optional<BlockChainKkt::EntryMap> map;
  if (!lap_rows && analysed && analysed->dimension() == dimension) {
    map = analysed->mapPattern(nonzeros, k.rows.data(), k.cols.data(), false);
  }
  std::optional<BorderedKkt> own;
  if (!map) {
    std::optional<BorderedLayout> layout = ltoBorderedKktLayout(shape, dimension);
    if (!layout) return std::nullopt;
    own.emplace(std::move(*layout), nonzeros, k.rows.data(), k.cols.data(), false);
  }
  const auto factor = [&](const double* values) {
    return map ? analysed->factor(*map, values) : own->factor(values);
  };
  bool factored = false;
  for (const auto& [delta_x, delta_c] : kRegularizations) {
    for (std::size_t v = 0; v < un; ++v) k.values[x_diagonal + v] = base[x_diagonal + v] + delta_x;
    for (std::size_t e = y_diagonal; e < k.values.size(); ++e) k.values[e] = -delta_c;
    if (!factor(k.values.data())) continue;
    const Inertia& inertia = map ? analysed->inertia() : own->inertia();
    if (inertia.zero == 0 && inertia.positive == n + inequalities &&
        inertia.negative == equalities + inequalities) {
      adj.delta_x = delta_x;
      adj.delta_c = delta_c;
      factored = true;
      break;
    }
  }
  if (!factored) return std::nullopt;

  // grad_x R: the regulariser's share of each point's cost.
  std::vector<double> rhs(static_cast<std::size_t>(dimension), 0.0);
  for (int p = 0; p < grid.pointCount(); ++p) {
    std::array<Jet<kStageVars>, kStageVars> zp;
    for (int i = 0; i < kStageVars; ++i) {
      zp[i] = Jet<kStageVars>::variable(z[static_cast<std::size_t>(p) * kStageVars + i], i);
    }
    const auto out = evaluateStage(vehicle, zp, grid.stages[p]);
    const double w = grid.regularization_weight[p];
    for (int i = 0; i < kStageVars; ++i) {
      rhs[static_cast<std::size_t>(p) * kStageVars + i] = w * out.regularization.g[i];
    }
  }
  const auto solve = [&](double* b) { map ? analysed->solve(b) : own->solve(b); };
  const std::vector<double> b = rhs;
  solve(rhs.data());
  if (adj.delta_x > 0.0 || adj.delta_c > 0.0) {
    // The regularised solution answers a nearby question: its residual in K itself was 2.5e-5
    // of the right-hand side on 21_05_2023 (docs/lto.md). Refinement against K (base: no
    // delta_x on the variables, 0 on the multipliers' diagonal) removes that part where K is
    // nonsingular; where it is singular the residual stops falling (the right-hand side has a
    // part K cannot reach) and the best iterate is kept.
    std::vector<double> residual(b.size()), best = rhs;
    const auto residualOf = [&](const std::vector<double>& w) {
      k.multiply(base, w, residual);
      for (std::size_t i = 0; i < b.size(); ++i) residual[i] = b[i] - residual[i];
      return norm(residual);
    };
    const double scale = std::max(norm(b), 1e-300);
    double best_norm = residualOf(rhs);
    for (int step = 0; step < kMaxRefinements && best_norm > kRefinedResidual * scale; ++step) {
      solve(residual.data());
      for (std::size_t i = 0; i < rhs.size(); ++i) rhs[i] = best[i] + residual[i];
      const double next = residualOf(rhs);
      if (!(next < 0.5 * best_norm)) break;
      best = rhs;
      best_norm = next;
      ++adj.refinements;
    }
    rhs = best;
    adj.residual = best_norm / scale;
  }
  const auto begin = rhs.begin();
  adj.x.assign(begin, begin + n);
  adj.slack.assign(begin + slack0, begin + eq0);
  adj.equality.assign(begin + eq0, begin + ineq0);
  adj.inequality.assign(begin + ineq0, begin + dimension);
  adj.lap_rows = lap_rows;
  return adj;
}

}  // namespace pitwall
