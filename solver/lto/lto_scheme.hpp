#pragma once

// How the LTO turns the model's ODE in s into algebraic constraints: which collocation points
// an interval has, which defect equations tie them together and how the lap time is integrated.
//
// Every scheme here writes each defect as a linear combination of the points' states and of
// their rates f = dx/ds, sum_t (a_t x_{p_t} + b_t Delta s_k f(z_{p_t})) = 0, and the cost as
// sum_p w_p c(z_p) with w_p from the quadrature of the intervals p belongs to. Because f and c are
// evaluated point by point, the Hessian of the Lagrangian stays block-diagonal per point whatever
// the scheme, and the NLP (lto_nlp.cpp) is written once for all of them.

#include <array>
#include <string>

namespace pitwall {

enum class LtoScheme {
  // The paper's forward Euler with the curvature held at the left node: first order, and its
  // exported line turns up to 30% tighter than the model's yaw rate where kappa ramps.
  Euler,
  // Separated Hermite-Simpson: a cubic state per interval, collocated at both ends and the
  // midpoint; fourth order for smooth arcs, A-stable.
  HermiteSimpson,
};

// "euler" | "hermite-simpson"; throws std::invalid_argument naming the choices.
LtoScheme parseLtoScheme(const std::string& name);
const char* toString(LtoScheme scheme);

struct DefectTerm {
  int point = 0;  // offset from the interval's first point (points_per_interval = next node)
  double state_coeff = 0.0;  // a_t
  double rate_coeff = 0.0;   // b_t, multiplies Delta s f(z_p)
};

struct DefectBlock {
  int terms = 0;
  std::array<DefectTerm, 3> term{};
};

struct SchemeTable {
  int points_per_interval = 1;  // 1 (nodes only) or 2 (node, midpoint)
  int defect_blocks = 1;        // each block is one equation per state
  std::array<DefectBlock, 2> block{};
  // Lap-time quadrature over the interval's points and the next node (offsets 0..points per
  // interval), in units of the interval's Delta s.
  std::array<double, 3> quadrature{};
  // The paper adds u^T R u + B(x) once per node, so its weight on the whole lap grows with N
  // (and the lap time with it: 19.278 s at N = 250, 19.350 s at N = 4000 on FSG). The other
  // schemes integrate it over s like the time, with R and q_beta per metre of track.
  bool per_node_regularization = false;
};

const SchemeTable& schemeTable(LtoScheme scheme);

}  // namespace pitwall
