#pragma once

#include <cstddef>

#include "solver/lto/lto_scheme.hpp"

namespace pitwall {

// Peak resident memory of one LTO solve on a grid of `intervals` (nodes + 1): the NLP, Ipopt's
// vectors and the KKT fronts all grow linearly with the grid. Measured with `pitwall lto
// --no-refine --nodes N` on FSG (Release, /usr/bin/time's maximum resident set). 2026-12-23, the
// paper's model: Hermite-Simpson 75 MB at N = 1000, 259 MB at 4000, 642 MB at 10000, 1248 MB at
// 20000 (with refinement allowed, which stopped at once there); Euler 125 MB at 4000, 292 MB at
// 10000. 2026-12-25, with the sensitivities: the car model (four friction rows per point, the
// default since then) Hermite-Simpson 301 MiB at 4000 and 730 MiB at 10000 (73 KiB per
// interval), Euler 335 MiB at 10000; the paper's 272, 664 and 309 MiB. The estimate is a line
// above every one of them (80 and 36 KiB per interval).
std::size_t ltoMemoryBytes(int intervals, LtoScheme scheme);

// The largest grid whose estimate fits `bytes` (0 when none does).
int ltoIntervalsWithin(std::size_t bytes, LtoScheme scheme);

}  // namespace pitwall
