#include "solver/track/periodic_smoother.hpp"

#include <cmath>

#include <Eigen/Sparse>

namespace pitwall {

std::vector<Eigen::Vector2d> smoothClosedCurve(const std::vector<Eigen::Vector2d>& points,
                                               double spacing, double cutoff_wavelength) {
  const std::size_t n = points.size();
  // Below two samples per cut-off wavelength the filter would have nothing to remove.
  if (n < 8 || cutoff_wavelength <= 2.0 * spacing) return points;
  const double gain = 2.0 * std::sin(M_PI * spacing / cutoff_wavelength);
  const double lambda = 1.0 / std::pow(gain, 6);
  const auto N = static_cast<Eigen::Index>(n);
  std::vector<Eigen::Triplet<double>> entries;
  static constexpr double kStencil[4] = {-1.0, 3.0, -3.0, 1.0};
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < 4; ++k) {
      entries.emplace_back(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>((i + k) % n),
                           kStencil[k]);
    }
  }
  Eigen::SparseMatrix<double> difference(N, N);
  difference.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseMatrix<double> identity(N, N);
  identity.setIdentity();
  const Eigen::SparseMatrix<double> system =
      identity + lambda * Eigen::SparseMatrix<double>(difference.transpose() * difference);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system);
  Eigen::MatrixXd rhs(N, 2);
  // Smooth around the centroid so the large absolute coordinates do not cost precision.
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) centroid += p;
  centroid /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i)
    rhs.row(static_cast<Eigen::Index>(i)) = (points[i] - centroid).transpose();
  const Eigen::MatrixXd smoothed = solver.solve(rhs);
  std::vector<Eigen::Vector2d> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = smoothed.row(static_cast<Eigen::Index>(i)).transpose() + centroid;
  return out;
}

}  // namespace pitwall
