#include "solver/kkt/ma27_bridge.hpp"

#include <HSLLoader.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "solver/kkt/bordered_kkt.hpp"

namespace pitwall {
namespace {

struct ActiveSolver {
  bool active = false;
  LtoKktShape shape;
  std::unique_ptr<BorderedKkt> kkt;
  bool rejected = false;
  int factorizations = 0;
};

// MA27's routines carry no user pointer, so the solver they use is process-wide.
ActiveSolver& active() {
  static ActiveSolver solver;
  return solver;
}

void clearInfo(ipfint* info) {
  std::fill(info, info + 20, 0);
}

void blockChainMa27id(ipfint* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
}

// Analysis: build the chain for this pattern. Ipopt sizes A and IW from INFO(5) and INFO(6);
// the factors live in the solver, so A needs only the NZ values and IW nothing.
void blockChainMa27ad(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, ipfint*, ipfint*,
                      ipfint*, ipfint*, ipfint* nsteps, ipfint*, ipfint*, double*, ipfint* info,
                      double* ops) {
  clearInfo(info);
  *nsteps = 1;
  *ops = 0.0;
  ActiveSolver& s = active();
  s.kkt.reset();
  try {
    if (!s.active) throw std::logic_error("no block-chain scope");
    std::optional<BorderedLayout> layout = ltoBorderedKktLayout(s.shape, *n);
    if (!layout) throw std::invalid_argument("not the LTO's KKT system");
    s.kkt = std::make_unique<BorderedKkt>(std::move(*layout), *nz, irn, icn, true);
    *ops = s.kkt->factorFlops();
    info[4] = 1;
    info[5] = 1;
  } catch (const std::exception&) {
    s.rejected = true;
    info[0] = -1;  // Ipopt: fatal error of the linear solver
  }
}

void blockChainMa27bd(ipfint* n, ipfint*, const ipfint*, const ipfint*, double* a, ipfint*, ipfint*,
                      ipfint*, ipfint*, ipfint*, ipfint* maxfrt, ipfint*, ipfint*, double*,
                      ipfint* info) {
  clearInfo(info);
  *maxfrt = 1;
  ActiveSolver& s = active();
  if (!s.kkt || s.kkt->dimension() != *n) {
    s.rejected = true;
    info[0] = -1;
    return;
  }
  ++s.factorizations;
  if (!s.kkt->factor(a)) {
    info[0] = 3;       // rank deficient: Ipopt perturbs the system and factorises again
    info[1] = *n - 1;  // MA27's estimate of the rank; this solver knows only that it is short
    return;
  }
  info[14] = s.kkt->inertia().negative;
}

void blockChainMa27cd(ipfint* n, double*, ipfint*, ipfint*, ipfint*, double*, ipfint*, double* rhs,
                      ipfint*, ipfint*, ipfint*, double*) {
  ActiveSolver& s = active();
  if (s.kkt && s.kkt->dimension() == *n) s.kkt->solve(rhs);
}

}  // namespace

BlockChainMa27Scope::BlockChainMa27Scope(const LtoKktShape& shape) {
  static std::once_flag installed;
  std::call_once(installed, [] {
    LSL_setMA27(blockChainMa27ad, blockChainMa27bd, blockChainMa27cd, blockChainMa27id);
  });
  ActiveSolver& s = active();
  if (s.active) throw std::logic_error("a block-chain KKT scope is already active");
  s = ActiveSolver{};
  s.active = true;
  s.shape = shape;
}

BlockChainMa27Scope::~BlockChainMa27Scope() {
  active() = ActiveSolver{};
}

bool BlockChainMa27Scope::rejected() const {
  return active().rejected;
}
int BlockChainMa27Scope::factorizations() const {
  return active().factorizations;
}

std::unique_ptr<BlockChainKkt> BlockChainMa27Scope::releaseSolver() {
  ActiveSolver& s = active();
  if (!s.kkt) return nullptr;
  std::unique_ptr<BlockChainKkt> chain = s.kkt->releaseChain();
  s.kkt.reset();
  return chain;
}

}  // namespace pitwall
