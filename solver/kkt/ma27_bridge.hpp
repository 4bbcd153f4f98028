#pragma once

// Debian's Ipopt 3.11 is built without HSL, but its MA27 interface calls the four MA27 routines
// through function pointers that a program may install (LSL_setMA27, HSLLoader.h). This bridge
// installs routines with MA27's calling convention that factorise with the LTO's block chain
// (lto_kkt_layout.hpp), bordered by an energy budget's row when the NLP has one
// (bordered_kkt.hpp). Ipopt's own logic is untouched: it reads the inertia from INFO(15),
// regularises on INFO(1) = 3 (singular) and solves through MA27CD, as it would with HSL.

#include <memory>

#include "solver/kkt/block_chain_kkt.hpp"
#include "solver/kkt/lto_kkt_layout.hpp"

namespace pitwall {

// While a scope lives, every Ipopt run in the process with linear_solver "ma27" factorises
// through the block chain of `shape`. One scope at a time (the LTO serialises its Ipopt runs);
// a second one throws std::logic_error.
class BlockChainMa27Scope {
 public:
  explicit BlockChainMa27Scope(const LtoKktShape& shape);
  ~BlockChainMa27Scope();
  BlockChainMa27Scope(const BlockChainMa27Scope&) = delete;
  BlockChainMa27Scope& operator=(const BlockChainMa27Scope&) = delete;

  // Ipopt asked for a system that is not the LTO's, or whose pattern did not fit the chain: the
  // run failed in its linear algebra, not in the NLP.
  bool rejected() const;
  int factorizations() const;
  // The solver of the last system Ipopt analysed in this scope (null when none fitted or the
  // system had a border), handed over so its analysis and storage serve a later system of the
  // same shape (the sensitivities' adjoint, BlockChainKkt::mapPattern). Ipopt must not
  // factorise through this scope after.
  std::unique_ptr<BlockChainKkt> releaseSolver();
};

}  // namespace pitwall
