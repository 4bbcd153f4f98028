#pragma once

// The LTO as an Ipopt TNLP: variables z = [x_0, u_0, ..., x_N, u_N], and per stage k the rows
// [7 defects x_{k+1} - x_k - Delta s f_s(x_k, u_k) (x_{N+1} = x_0: periodicity), 4 track, 2
// friction]. Every Jacobian and Hessian block is stage-local, so the KKT matrix is banded plus the
// one periodic coupling.

#include <vector>

#include <IpTNLP.hpp>

#include "solver/lto/lto_grid.hpp"
#include "solver/lto/lto_options.hpp"
#include "solver/lto/stage_sparsity.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

constexpr int kStageRows = State::kSize + kStageInequalities;  // 13

class LtoNlp : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;

  LtoNlp(const VehicleParams& vehicle, const LtoGrid& grid, double vx_max,
         std::vector<double> initial_guess, LtoProgressCallback progress);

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

  const std::vector<double>& solution() const { return solution_; }
  Ipopt::SolverReturn solverReturn() const { return return_status_; }
  bool finalized() const { return finalized_; }
  int lastIteration() const { return last_iteration_; }

  // Structural entries per stage, as detected from the model (stage_sparsity.hpp); the
  // Jacobian also has the +I on x_{k+1} of each defect.
  int jacobianEntriesPerStage() const {
    return static_cast<int>(sparsity_.jacobian.size()) + State::kSize;
  }
  int hessianEntriesPerStage() const { return static_cast<int>(sparsity_.hessian.size()); }

 private:
  int stages() const { return grid_.stageCount(); }

  VehicleParams vehicle_;
  StageSparsity sparsity_;
  LtoGrid grid_;
  double vx_max_;
  std::vector<double> initial_guess_;
  LtoProgressCallback progress_;

  std::vector<double> solution_;
  Ipopt::SolverReturn return_status_ = Ipopt::INTERNAL_ERROR;
  bool finalized_ = false;
  int last_iteration_ = 0;
};

}  // namespace pitwall
