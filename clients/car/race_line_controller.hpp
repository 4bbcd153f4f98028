#pragma once

// MPC-Curv on a race line that can be replaced while the car runs (docs/car.md, "Loading a new
// race line"). The car loop calls this controller between two periods, so a replacement takes
// effect at a period boundary by construction: the next state is answered on the new line.

#include <memory>
#include <string>
#include <vector>

#include "solver/mpc/mpc_curv.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/controller.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall::car {

// What a load did.
struct LineLoad {
  std::size_t points = 0;
  double length_m = 0.0;
  double lap_time_s = 0.0;
  double load_ms = 0.0;               // reading the file and building the path, wall time
  double install_ms = 0.0;            // taking it into use between two periods, wall time
  std::vector<std::string> warnings;  // the corridor or model the line was planned for differs
};

class RaceLineController : public Controller {
 public:
  // `track` must outlive the controller. Throws RaceLineError for a line that does not fit the
  // track, std::invalid_argument for options MpcCurv refuses.
  RaceLineController(const VehicleParams& vehicle, const Track& track, const MpcOptions& options,
                     bool centerline_reference, RaceLine line);

  ControlOutput control(const CarState& state) override;
  void reset() override;
  void prepare(const CarState& expected) override;
  // The plans for where a car starts (first_states.hpp).
  void prepareFirstStates();

  // A race line read and its path and controller built, not yet in use.
  struct LoadedLine {
    RaceLine line;
    std::unique_ptr<ReferencePath> reference;  // the controller's path, at a fixed address
    std::unique_ptr<MpcCurv> mpc;
    double read_ms = 0.0;  // reading the file and building, wall time
  };

  // Reads the race line file and builds its controller. Touches nothing of the line in use and
  // only reads this object, so it may run on another thread while control() runs (line_loader).
  // Throws (RaceLineError, std::exception) when the file cannot be read, is no race line, or does
  // not fit the track.
  std::unique_ptr<LoadedLine> read(const std::string& path) const;

  // Makes a read line the one followed from the next control() on, with the commands sent so far
  // continued; that step plans cold within its cap.
  LineLoad install(std::unique_ptr<LoadedLine> next);

  const RaceLine& line() const { return active_->line; }
  const ReferencePath& reference() const { return *active_->reference; }
  const MpcCurv& mpc() const { return *active_->mpc; }
  // What the line records against this controller's corridor and model (empty: nothing).
  std::vector<std::string> mismatches() const;

 private:
  std::unique_ptr<LoadedLine> build(RaceLine line) const;

  VehicleParams vehicle_;
  const Track& track_;
  MpcOptions options_;
  bool centerline_reference_;
  std::unique_ptr<LoadedLine> active_;
};

}  // namespace pitwall::car
