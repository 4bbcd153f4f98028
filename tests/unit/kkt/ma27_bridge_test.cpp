// The MA27 bridge through Ipopt itself: a system that is not the LTO's is refused (and the LTO
// falls back to MUMPS for that run), and scopes do not nest.
#include <stdexcept>

#include <gtest/gtest.h>
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include "solver/kkt/ma27_bridge.hpp"

namespace pitwall {
namespace {

// min (x - 1)^2 + (y - 2)^2  s.t.  x + y = 1: any KKT solver solves it in one step.
class TinyNlp : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& s) override {
    n = 2;
    m = 1;
    nnz_jac = 2;
    nnz_h = 2;
    s = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    xl[0] = xl[1] = -10.0;
    xu[0] = xu[1] = 10.0;
    gl[0] = gu[0] = 1.0;
    return true;
  }
  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    x[0] = x[1] = 0.0;
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = (x[0] - 1.0) * (x[0] - 1.0) + (x[1] - 2.0) * (x[1] - 2.0);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    g[0] = 2.0 * (x[0] - 1.0);
    g[1] = 2.0 * (x[1] - 2.0);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    g[0] = x[0] + x[1];
    return true;
  }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index* r, Index* c,
                  Number* v) override {
    if (v == nullptr) {
      r[0] = r[1] = 0;
      c[0] = 0;
      c[1] = 1;
    } else {
      v[0] = v[1] = 1.0;
    }
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number of, Index, const Number*, bool, Index, Index* r,
              Index* c, Number* v) override {
    if (v == nullptr) {
      r[0] = c[0] = 0;
      r[1] = c[1] = 1;
    } else {
      v[0] = v[1] = 2.0 * of;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {}
};

Ipopt::ApplicationReturnStatus solveWithMa27() {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("linear_solver", "ma27");
  app->Options()->SetStringValue("linear_system_scaling", "none");
  if (app->Initialize("") != Ipopt::Solve_Succeeded) return Ipopt::Internal_Error;
  // Ipopt's SmartPtr takes ownership of a new'd TNLP.
  return app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(new TinyNlp()));
}

TEST(BlockChainMa27Bridge, RefusesASystemThatIsNotTheLtos) {
  LtoKktShape shape;
  shape.points = 20;
  shape.intervals = 10;
  shape.points_per_interval = 2;
  shape.defect_rows_per_interval = 14;
  shape.inequalities_per_point = 6;
  shape.variables_per_point = 9;
  BlockChainMa27Scope scope(shape);
  const Ipopt::ApplicationReturnStatus status = solveWithMa27();
  EXPECT_TRUE(scope.rejected());
  EXPECT_NE(status, Ipopt::Solve_Succeeded);
  EXPECT_EQ(scope.factorizations(), 0);
}

TEST(BlockChainMa27Bridge, ScopesDoNotNest) {
  const LtoKktShape shape{4, 2, 2, 2, 1, 2};
  BlockChainMa27Scope outer(shape);
  EXPECT_THROW(BlockChainMa27Scope inner(shape), std::logic_error);
}

}  // namespace
}  // namespace pitwall
