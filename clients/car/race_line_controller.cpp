#include "clients/car/race_line_controller.hpp"

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "clients/car/first_states.hpp"
#include "solver/raceline/race_line_file.hpp"
#include "solver/vehicle/corridor.hpp"
#include "solver/vehicle/model_kind.hpp"

namespace pitwall::car {
namespace {

// A race line is read while the car waits for its next command: only a regular file of a line's
// size, not a FIFO or a device that would block the loop, nor a file that takes long to read.
// 16 MiB holds a TUM file of about 200 000 points, 50 times an F1 circuit's line.
constexpr std::uintmax_t kMaxLineFileBytes = std::uintmax_t{16} << 20;

void checkLineFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) return;  // the reader names a file it cannot open
  if (!fs::is_regular_file(status)) throw std::runtime_error(path + ": not a regular file");
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (!ec && bytes > kMaxLineFileBytes) {
    throw std::runtime_error(path + ": " + std::to_string(bytes) +
                             " bytes; a race line file has at most 16 MiB");
  }
}

}  // namespace

RaceLineController::RaceLineController(const VehicleParams& vehicle, const Track& track,
                                       const MpcOptions& options, bool centerline_reference,
                                       RaceLine line)
    : vehicle_(vehicle),
      track_(track),
      options_(options),
      centerline_reference_(centerline_reference),
      active_(build(std::move(line))) {}

std::unique_ptr<RaceLineController::LoadedLine> RaceLineController::build(RaceLine line) const {
  auto next = std::make_unique<LoadedLine>();
  next->line = std::move(line);
  next->reference = std::make_unique<ReferencePath>(
      centerline_reference_ ? ReferencePath::fromCenterline(track_, next->line)
                            : ReferencePath::fromRaceLine(next->line, track_));
  next->mpc = std::make_unique<MpcCurv>(vehicle_, *next->reference, options_);
  return next;
}

ControlOutput RaceLineController::control(const CarState& state) {
  return active_->mpc->control(state);
}

void RaceLineController::reset() {
  active_->mpc->reset();
}

void RaceLineController::prepare(const CarState& expected) {
  active_->mpc->prepare(expected);
}

void RaceLineController::prepareFirstStates() {
  active_->mpc->prepare(expectedFirstStates(active_->line, track_, vehicle_));
}

std::vector<std::string> RaceLineController::mismatches() const {
  std::vector<std::string> out;
  Corridor corridor = corridorOf(vehicle_);
  corridor.edge_margin_m = active_->mpc->trackMargin();
  if (const auto m = corridorMismatch(active_->line.corridor, corridor)) out.push_back(*m);
  if (const auto m = modelMismatch(active_->line.model, options_.model)) out.push_back(*m);
  return out;
}

std::unique_ptr<RaceLineController::LoadedLine> RaceLineController::read(
    const std::string& path) const {
  const auto start = std::chrono::steady_clock::now();
  checkLineFile(path);
  std::unique_ptr<LoadedLine> next = build(loadRaceLineFile(path));
  next->read_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return next;
}

LineLoad RaceLineController::install(std::unique_ptr<LoadedLine> next) {
  const auto start = std::chrono::steady_clock::now();
  // No plan is prepared here: that solve is not capped, and the car's next state waits for it.
  // The next control() starts the new line's plan cold, within the step's cap (docs/mpc.md,
  // "The first reply"), from the commands sent so far.
  next->mpc->continueCommandsOf(*active_->mpc);
  LineLoad out;
  out.points = next->line.size();
  out.length_m = next->line.length_m;
  out.lap_time_s = next->line.lap_time_s;
  out.load_ms = next->read_ms;
  active_ = std::move(next);
  out.warnings = mismatches();
  out.install_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace pitwall::car
