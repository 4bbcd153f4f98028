#pragma once

// The points of a parameter sweep and the order they are solved in. A sweep varies one or two
// parameters over a linspace each; its points are the grid of both (axis 0 major: point
// i0 * n1 + i1). They are solved in chains: each chain starts with a cold solve and walks from
// every point to its neighbour on the grid (continueLto), along the grid's snake (axis 1 up,
// then down, ...), so consecutive points of a chain differ in one parameter by one step.
// Chains are independent: a pool of workers solves them side by side.

#include <string>
#include <vector>

namespace pitwall {

struct SweepAxis {
  std::string key;  // a vehicle field ("tire_front.D") or an LTO option ("vx_max_mps")
  std::vector<double> values;
};

// n values from a to b, both included (n = 1: a). Throws std::invalid_argument for n < 1.
std::vector<double> linspace(double a, double b, int n);

// "mass_kg=150:250:11" -> {"mass_kg", linspace(150, 250, 11)}; "mass_kg=200" is one point.
// Throws std::invalid_argument naming the part that is wrong.
SweepAxis parseSweepAxis(const std::string& spec);

// Every point of the grid of the axes' sizes (1 or 2 of them), in snake order.
std::vector<int> snakeOrder(const std::vector<int>& sizes);

// At most this many points share a chain: a chain's first point is a cold solve, the others
// cost a fraction of one, so longer chains are cheaper in all but leave workers idle.
inline constexpr int kMaxPointsPerChain = 6;

// The snake cut into ceil(points / kMaxPointsPerChain) contiguous chains of nearly equal length.
std::vector<std::vector<int>> sweepChains(const std::vector<int>& sizes);

// The values of one point: one per axis.
std::vector<double> pointValues(const std::vector<SweepAxis>& axes, int point);

}  // namespace pitwall
