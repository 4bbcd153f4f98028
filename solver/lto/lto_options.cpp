#include "solver/lto/lto_options.hpp"

#include <stdexcept>

namespace pitwall {

LtoLinearSolver parseLtoLinearSolver(const std::string& name) {
  if (name == "block-chain") return LtoLinearSolver::BlockChain;
  if (name == "mumps") return LtoLinearSolver::Mumps;
  throw std::invalid_argument("unknown linear solver '" + name +
                              "': use block-chain (default) or mumps");
}

const char* toString(LtoLinearSolver solver) {
  switch (solver) {
    case LtoLinearSolver::BlockChain:
      return "block-chain";
    case LtoLinearSolver::Mumps:
      return "mumps";
  }
  return "block-chain";
}

}  // namespace pitwall
