// The two compiled copies of MPC-Curv's QP solver core (solver/mpc/mpc_qp.hpp): how one is
// picked, and that both solve the controller's own QPs alike.
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solver/mpc/mpc_curv.hpp"
#include "solver/mpc/mpc_qp.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/plant.hpp"
#include "solver/sim/simulator.hpp"
#include "tests/unit/mpc/fsg_fixture.hpp"

namespace pitwall {
namespace {

using test::fsg;
using test::FsgSetup;

// Sets PITWALL_QP_KERNEL for one test and restores what was there.
class ScopedKernelVariable {
 public:
  explicit ScopedKernelVariable(const char* value) {
    if (const char* old = std::getenv("PITWALL_QP_KERNEL")) old_ = old, had_ = true;
    setenv("PITWALL_QP_KERNEL", value, 1);
  }
  ~ScopedKernelVariable() {
    if (had_) {
      setenv("PITWALL_QP_KERNEL", old_.c_str(), 1);
    } else {
      unsetenv("PITWALL_QP_KERNEL");
    }
  }
  ScopedKernelVariable(const ScopedKernelVariable&) = delete;
  ScopedKernelVariable& operator=(const ScopedKernelVariable&) = delete;

 private:
  std::string old_;
  bool had_ = false;
};

TEST(MpcQpKernel, NamesRoundTripAndAnUnknownOneIsRejected) {
  for (const QpKernel k : {QpKernel::Auto, QpKernel::Generic, QpKernel::Avx2}) {
    EXPECT_EQ(parseQpKernel(qpKernelName(k)), k);
  }
  try {
    parseQpKernel("sse4");
    FAIL() << "sse4 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'sse4'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("auto, generic or avx2"), std::string::npos) << e.what();
  }
}

TEST(MpcQpKernel, AutoPicksAvx2ExactlyWhereItIsAvailable) {
  ScopedKernelVariable unset("");
  const QpKernel expected = qpKernelAvailable(QpKernel::Avx2) ? QpKernel::Avx2 : QpKernel::Generic;
  EXPECT_EQ(resolveQpKernel(QpKernel::Auto), expected);
  EXPECT_EQ(makeMpcQpEngine(10, {})->kernel(), expected);
  EXPECT_EQ(makeMpcQpEngine(10, {}, QpKernel::Generic)->kernel(), QpKernel::Generic);
  if (!qpKernelAvailable(QpKernel::Avx2)) {
    EXPECT_THROW(makeMpcQpEngine(10, {}, QpKernel::Avx2), std::invalid_argument);
  }
}

TEST(MpcQpKernel, TheEnvironmentCanForceGenericAndNamesItsOwnMistake) {
  {
    ScopedKernelVariable generic("generic");
    EXPECT_EQ(resolveQpKernel(QpKernel::Auto), QpKernel::Generic);
    // An explicit choice in the options wins over the environment.
    if (qpKernelAvailable(QpKernel::Avx2)) {
      EXPECT_EQ(resolveQpKernel(QpKernel::Avx2), QpKernel::Avx2);
    }
  }
  ScopedKernelVariable nonsense("fastest");
  try {
    resolveQpKernel(QpKernel::Auto);
    FAIL() << "PITWALL_QP_KERNEL=fastest accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("PITWALL_QP_KERNEL"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'fastest'"), std::string::npos) << e.what();
  }
}

// The controller's QPs along 60 steps of a flying FSG lap, each solved cold by both copies:
// the same status and iterations and the same solution to rounding. Run under ASan/UBSan too,
// this is also what shows that the AVX2 copy reads the generic code's QP data correctly.
TEST(MpcQpKernel, BothCopiesSolveTheControllersQpsAlike) {
  if (!qpKernelAvailable(QpKernel::Avx2)) GTEST_SKIP() << "no AVX2 kernel on this build or CPU";
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  MpcOptions options;
  options.qp_kernel = QpKernel::Generic;
  MpcCurv mpc(f.vehicle, ref, options);
  ASSERT_EQ(mpc.qpKernel(), QpKernel::Generic);
  OcpQpSettings cold = options.qp;
  cold.warm_start = false;
  auto generic = makeMpcQpEngine(options.horizon, cold, QpKernel::Generic);
  auto avx2 = makeMpcQpEngine(options.horizon, cold, QpKernel::Avx2);
  ASSERT_EQ(avx2->kernel(), QpKernel::Avx2);

  PlantState ps = plantFromCarState(f.track, flyingStart(f.line, f.vehicle));
  double t = 0.0;
  int solved = 0;
  for (int step = 0; step < 60; ++step) {
    const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, t));
    const MpcQp& qp = mpc.lastQp();
    const OcpQpInfo a = generic->solve(qp);
    const OcpQpInfo b = avx2->solve(qp);
    EXPECT_EQ(a.status, b.status) << "step " << step;
    EXPECT_NEAR(a.iterations, b.iterations, 1) << "step " << step;
    if (a.status == OcpQpStatus::Solved && b.status == OcpQpStatus::Solved) {
      ++solved;
      EXPECT_NEAR(a.objective, b.objective, 1e-7 * (1.0 + std::abs(a.objective)))
          << "step " << step;
      for (int k = 0; k <= options.horizon; ++k) {
        const auto& sa = generic->solution().stages[static_cast<std::size_t>(k)];
        const auto& sb = avx2->solution().stages[static_cast<std::size_t>(k)];
        EXPECT_LT((sa.x - sb.x).lpNorm<Eigen::Infinity>(), 1e-6)
            << "step " << step << " stage " << k;
        EXPECT_LT((sa.u - sb.u).lpNorm<Eigen::Infinity>(), 1e-6)
            << "step " << step << " stage " << k;
      }
    }
    ps = stepPlant(f.track, f.vehicle, ps, out.u, 0.025, 10);
    t += 0.025;
  }
  EXPECT_GE(solved, 55);
}

}  // namespace
}  // namespace pitwall
