#pragma once

#include <cstddef>

#include <nlohmann/json.hpp>

#include "api/job_laps.hpp"
#include "api/sector_choice.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall::api {

// The body of GET /v1/jobs/{id}/analysis and POST /v1/analysis (docs/api.md "Lap analysis"):
// the laps, the chosen lap's channels over s, its plan's (a sim's or a log's LTO line) with the
// time difference along s, the g-g points with the car's friction envelope at a few speeds, the
// sector table, and the run's summary.
nlohmann::json lapAnalysisJson(const JobLaps& laps, std::size_t lap_index,
                               const SectorChoice& sectors, const VehicleParams& vehicle);

// The g-g diagram of a lap: its (a_x, a_y, v_x) and the envelope of `vehicle` at the speeds of
// envelopeSpeeds over the lap's range.
nlohmann::json ggJson(const DrivenLap& lap, const VehicleParams& vehicle);

}  // namespace pitwall::api
