// The block-chain KKT solver (solver/kkt/) against MUMPS inside the same Ipopt: the same race
// line from the same iterations, with either scheme. MUMPS shares no code with the chain, so it
// is the independent reference for every factorisation.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "solver/lto/lto_solver.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {
namespace {

Track autoXCones() {
  return Track::fromSource(loadTrackFile(
      std::string(PITWALL_DATA_DIR) +
      "/tracks/epfl_track_database/autoX_Vaudoise_Sponso/autoX_Vaudoise_Sponso_cones.csv"));
}

void expectSameLine(const LtoOptions& base) {
  const Track track = autoXCones();
  const VehicleParams car = defaultVehicle();
  LtoOptions chain = base;
  chain.linear_solver = LtoLinearSolver::BlockChain;
  LtoOptions mumps = base;
  mumps.linear_solver = LtoLinearSolver::Mumps;
  const LtoResult a = solveLto(track, car, chain);
  const LtoResult b = solveLto(track, car, mumps);
  ASSERT_EQ(a.status, LtoStatus::Solved) << a.message;
  ASSERT_EQ(b.status, LtoStatus::Solved) << b.message;
  EXPECT_EQ(a.linear_solver_fallbacks, 0);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_NEAR(a.lap_time_s, b.lap_time_s, 1e-6 * b.lap_time_s);
  ASSERT_EQ(a.points.size(), b.points.size());
  double offset = 0.0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    offset = std::max(offset, std::fabs(a.points[i].n - b.points[i].n));
  }
  EXPECT_LT(offset, 1e-4) << "largest lateral offset between the two lines [m]";
  // Both factorise the same matrices, so Ipopt takes the same path; a solver that only came
  // close would show here as extra iterations.
  EXPECT_NEAR(a.iterations, b.iterations, 2);
}

TEST(LtoLinearSolver, BlockChainGivesMumpsLineWithHermiteSimpson) {
  LtoOptions o;
  o.nodes = defaultLtoNodes(autoXCones(), LtoScheme::HermiteSimpson);
  expectSameLine(o);
}

TEST(LtoLinearSolver, BlockChainGivesMumpsLineWithEuler) {
  LtoOptions o;
  o.scheme = LtoScheme::Euler;
  o.nodes = 150;
  expectSameLine(o);
}

TEST(LtoLinearSolver, NamesItsChoices) {
  EXPECT_EQ(parseLtoLinearSolver("mumps"), LtoLinearSolver::Mumps);
  EXPECT_EQ(parseLtoLinearSolver("block-chain"), LtoLinearSolver::BlockChain);
  try {
    parseLtoLinearSolver("ma57");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("block-chain"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("mumps"), std::string::npos);
  }
}

}  // namespace
}  // namespace pitwall
