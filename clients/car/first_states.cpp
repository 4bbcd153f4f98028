#include "clients/car/first_states.hpp"

#include "solver/sim/simulator.hpp"

namespace pitwall::car {

std::vector<CarState> expectedFirstStates(const RaceLine& line, const Track& track,
                                          const VehicleParams& vehicle) {
  CarState on_line;
  on_line.x = line.x.at(0);
  on_line.y = line.y.at(0);
  on_line.psi = line.psi.at(0);
  const double s = track.project({on_line.x, on_line.y}).s;
  CarState on_centre;
  on_centre.x = track.position(s).x();
  on_centre.y = track.position(s).y();
  on_centre.psi = track.heading(s);
  // A real car rolling: its v_x moves as the vehicle file's whole car's does.
  return {on_line, on_centre, flyingStart(line, vehicle, ModelKind::Car)};
}

}  // namespace pitwall::car
