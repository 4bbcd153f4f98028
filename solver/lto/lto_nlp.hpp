#pragma once

// The LTO as an Ipopt TNLP: variables z = [x_p, u_p] for every collocation point p of the grid,
// and per interval k the rows [the scheme's defect blocks (7 rows each, lto_scheme.hpp; the
// interval after the last wraps to node 0: periodicity), then 4 track and the model's 2 or 4
// friction rows (and the power row, with a power limit) for each of the interval's points]. Every
// Hessian block is point-local and every Jacobian row touches one interval, so the KKT matrix is
// banded plus the one periodic coupling. With an energy budget one more row follows them all: the
// lap's accumulator energy sum_p w_p P_acc,p / s-dot_p [kWh] <= budget, a row over every point.

#include <optional>
#include <vector>

#include <IpTNLP.hpp>

#include "solver/lto/lto_grid.hpp"
#include "solver/lto/lto_options.hpp"
#include "solver/lto/multiplier_resampling.hpp"
#include "solver/lto/stage_sparsity.hpp"
#include "solver/model/hessian_tape.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

class LtoNlp : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;

  LtoNlp(const VehicleParams& vehicle, const LtoGrid& grid, double vx_max,
         std::vector<double> initial_guess, LtoProgressCallback progress,
         std::optional<double> energy_budget_kwh = std::nullopt);

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override;
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override;
  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override;
  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override;
  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override;
  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index nele_jac, Index* iRow,
                  Index* jCol, Number* values) override;
  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
              const Number* lambda, bool new_lambda, Index nele_hess, Index* iRow, Index* jCol,
              Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number* g, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr,
                             Number inf_du, Number mu, Number d_norm, Number regularization_size,
                             Number alpha_du, Number alpha_pr, Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;

  // Multipliers for Ipopt's warm start (warm_start_init_point): handed to Ipopt when it asks.
  void setStartingMultipliers(LtoMultipliers m) { starting_multipliers_ = std::move(m); }

  const std::vector<double>& solution() const { return solution_; }
  const LtoMultipliers& multipliers() const { return multipliers_; }
  Ipopt::SolverReturn solverReturn() const { return return_status_; }
  bool finalized() const { return finalized_; }
  int lastIteration() const { return last_iteration_; }

  // Structural entries, as detected from the model (stage_sparsity.hpp).
  int hessianEntriesPerPoint() const { return static_cast<int>(sparsity_.hessian.size()); }

 private:
  int points() const { return grid_.pointCount(); }
  int intervals() const { return grid_.intervalCount(); }
  int intervalRows() const { return intervals() * rows_per_interval_; }
  bool hasEnergyRow() const { return energy_budget_kwh_.has_value(); }
  // Rates f(z_p) (and their gradients with `Jet`) of every point into rates_ / rate_grad_, the
  // inequalities into ineq_ / ineq_grad_.
  void evaluatePoints(const Number* z);
  void evaluatePointGradients(const Number* z);

  VehicleParams vehicle_;
  StageSparsity sparsity_;
  int ineq_count_ = 0;  // inequality rows per point (stageInequalityCount)
  LtoGrid grid_;
  SchemeTable table_;
  int rows_per_interval_ = 0;
  int jacobian_entries_per_interval_ = 0;
  // Workspace, sized once: per point State::kSize rates and ineq_count_ values, with a
  // kStageVars gradient each; per point and state the Hessian weight of that rate.
  std::vector<double> rates_;
  std::vector<double> ineq_;
  std::vector<double> rate_grad_;
  std::vector<double> ineq_grad_;
  std::vector<double> rate_weight_;
  std::vector<double> energy_grad_;  // per point kStageVars: d(energy_rate)/dz_p
  // Records each point's model evaluation for the Hessian of its share of the Lagrangian.
  HessianTape<kStageVars> hessian_tape_;
  double vx_max_;
  std::optional<double> energy_budget_kwh_;
  double energy_kwh_ = 0.0;  // the energy row's value at the last evaluatePoints
  std::vector<double> initial_guess_;
  LtoMultipliers starting_multipliers_;
  LtoProgressCallback progress_;

  std::vector<double> solution_;
  LtoMultipliers multipliers_;
  Ipopt::SolverReturn return_status_ = Ipopt::INTERNAL_ERROR;
  bool finalized_ = false;
  int last_iteration_ = 0;
};

}  // namespace pitwall
