#pragma once

// One frontal matrix of the block-chain KKT solver (block_chain_kkt.hpp): a dense symmetric
// matrix whose leading `pivots` rows and columns are eliminated by a Bunch-Kaufman LDL^T (1x1 and
// 2x2 pivots, the rule of LAPACK's dsytf2), pivoting only among those rows. What is left in the
// trailing rows is the Schur complement the next front takes over. Only the lower triangle of
// the column-major storage is read or written.

#include <cstddef>

namespace pitwall {

struct Inertia {
  int positive = 0;
  int negative = 0;
  int zero = 0;
};

struct FrontView {
  double* a = nullptr;  // size x size, column-major
  int size = 0;
  int pivots = 0;
  int* swap = nullptr;  // [pivots]: row interchanged with row i at step i (i itself if none)
  int* kind = nullptr;  // [pivots]: 1 = 1x1 pivot, 2 = first row of a 2x2 pivot, 0 = its second
  double* scratch = nullptr;  // [3 * size]

  double& at(int row, int col) const {
    return a[static_cast<std::size_t>(col) * static_cast<std::size_t>(size) +
             static_cast<std::size_t>(row)];
  }
};

// Factors the leading block in place and adds the pivots' signs to `inertia`. Returns false
// when no pivot of acceptable size is left among the leading rows: the matrix is singular as far
// as Ipopt is concerned (it then regularises and asks again).
bool factorFront(const FrontView& f, Inertia& inertia);

// x has f.size entries. Forward: x[0, pivots) becomes D^-1 L^-1 P x, and the trailing entries
// the right-hand side of the Schur complement system. Backward: with the trailing entries
// already solved, x[0, pivots) becomes the solution.
void forwardFront(const FrontView& f, double* x);
void backwardFront(const FrontView& f, double* x);

}  // namespace pitwall
