#pragma once

#include "solver/lto/lto_grid.hpp"
#include "solver/lto/lto_options.hpp"
#include "solver/lto/lto_result.hpp"
#include "solver/lto/lto_vehicle.hpp"
#include "solver/lto/multiplier_resampling.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

class Track;

// The last grid of a solve and the primal-dual point Ipopt ended at on it.
struct LtoSolutionPoint {
  LtoGrid grid;
  std::vector<double> z;
  LtoMultipliers multipliers;
};

// Solves the paper's minimum-lap-time problem on the track's centre line. Never throws for a
// solver failure: the status says what happened. Throws std::invalid_argument for bad options.
// Ipopt 3.11's MUMPS is not thread-safe, so concurrent calls in one process are serialised.
// `last`, when given, receives the last grid's solution point (for resolveLto).
LtoResult solveLto(const Track& track, const VehicleParams& vehicle, const LtoOptions& options,
                   const LtoProgressCallback& progress = {}, LtoSolutionPoint* last = nullptr);

// One solve of a nearby car on the grid of `from`, warm-started there in the primal and the dual
// variables, without refinement: what the sensitivities' finite-difference check re-solves
// (the same grid, so that the difference is the car's, not the mesh's). Track bounds follow the
// car's edge margin; options.nodes and refine are not used.
LtoResult resolveLto(const Track& track, const VehicleParams& vehicle, const LtoOptions& options,
                     const LtoSolutionPoint& from);

// A solve of a nearby car that starts where `from` ended: on its grid, warm-started in the
// primal and the dual variables, then refined by this car's own criterion as solveLto refines
// (so the grid only gains the intervals this car asks for). A sweep walks from one point to the
// next with it. When the warm start does not converge within the refined grids' short budget,
// the result is that of a cold solveLto. `last` as for solveLto.
LtoResult continueLto(const Track& track, const VehicleParams& vehicle, const LtoOptions& options,
                      const LtoSolutionPoint& from, const LtoProgressCallback& progress = {},
                      LtoSolutionPoint* last = nullptr);

}  // namespace pitwall
