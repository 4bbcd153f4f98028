#include "solver/lto/stage_sparsity.hpp"

#include <random>

#include "solver/model/jet.hpp"

namespace pitwall {

StageSparsity detectStageSparsity(const VehicleParams& vehicle, bool energy_row) {
  using H = HessianJet<kStageVars>;
  std::array<std::array<bool, kStageVars>, State::kSize> rate{};
  std::array<std::array<bool, kStageVars>, kMaxStageInequalities> ineq{};
  const int inequalities = stageInequalityCount(vehicle);
  std::array<std::array<bool, kStageVars>, kStageVars> hess{};
  std::array<bool, kStageVars> energy{};
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int sample = 0; sample < 3; ++sample) {
    const std::array<double, kStageVars> scale = {0.5, 0.3, 3.0, 0.5, 0.5, 0.2, 0.5, 1.0, 3.0};
    std::array<H, kStageVars> z;
    for (int i = 0; i < kStageVars; ++i) {
      z[i] = H::variable((i == 2 ? 10.0 : 0.0) + scale[i] * unit(rng), i);
    }
    const StageData data{0.1 * unit(rng), 2.0, 2.0};
    const StageOutputs<H> out = evaluateStage(vehicle, z, data);
    auto mark = [&](const H& value, std::array<bool, kStageVars>* row) {
      for (int j = 0; j < kStageVars; ++j) {
        if (row != nullptr && value.g[j] != 0.0) (*row)[j] = true;
        for (int i = 0; i < kStageVars; ++i) {
          if (value.h(i, j) != 0.0) hess[i][j] = true;
        }
      }
    };
    for (int i = 0; i < State::kSize; ++i) mark(out.rate[i], &rate[i]);
    mark(out.time_rate, nullptr);
    mark(out.regularization, nullptr);
    if (energy_row) mark(out.energy_rate, &energy);
    for (int i = 0; i < inequalities; ++i) mark(out.inequalities[i], &ineq[i]);
  }

  StageSparsity s;
  for (int row = 0; row < State::kSize; ++row) {
    rate[row][row] = true;
    for (int col = 0; col < kStageVars; ++col) {
      if (rate[row][col]) s.rate_columns[row].push_back(col);
    }
  }
  for (int row = 0; row < inequalities; ++row) {
    for (int col = 0; col < kStageVars; ++col) {
      if (ineq[row][col]) s.inequality.emplace_back(row, col);
    }
  }
  for (int col = 0; col < kStageVars; ++col) {
    if (energy[col]) s.energy_columns.push_back(col);
  }
  for (int i = 0; i < kStageVars; ++i) {
    for (int j = 0; j <= i; ++j) {
      if (hess[i][j] || hess[j][i]) s.hessian.emplace_back(i, j);
    }
  }
  return s;
}

}  // namespace pitwall
