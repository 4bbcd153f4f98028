#include "solver/mpc/closed_loop.hpp"

#include "solver/mpc/mpc_curv.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/simulator.hpp"

namespace pitwall {

SimResult runClosedLoop(const Track& track, const VehicleParams& vehicle, const RaceLine& line,
                        const ClosedLoopOptions& options, const SimProgressCallback& progress) {
  const ReferencePath reference = options.centerline_reference
                                      ? ReferencePath::fromCenterline(track, line)
                                      : ReferencePath::fromRaceLine(line, track);
  MpcCurv mpc(vehicle, reference, options.mpc);
  SimOptions sim = options.sim;
  // The `model` plant is the controller's own model.
  sim.model = options.mpc.model;
  const VehicleParams& plant = options.plant_vehicle ? *options.plant_vehicle : vehicle;
  if (options.flying_start) {
    sim.start = StartMode::Flying;
    // On the line with the command of its acceleration, for the car that drives.
    sim.initial_state = options.start_state ? *options.start_state
                                            : flyingStart(line, plant, longitudinalModelOf(sim));
  } else {
    sim.start = StartMode::Rest;
  }
  SimResult result = runSimulation(track, plant, mpc, sim, progress);
  result.learnt_grip = learntGripOf(mpc);
  return result;
}

std::optional<SimResult::LearntGrip> learntGripOf(const MpcCurv& mpc) {
  const GripObserver* observer = mpc.gripObserver();
  if (!observer) return std::nullopt;
  return SimResult::LearntGrip{mpc.plannedGripScale(), observer->estimate(),
                               observer->information(), observer->samples(),
                               observer->determined()};
}

}  // namespace pitwall
