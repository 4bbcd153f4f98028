#pragma once

// Forward-mode automatic differentiation scalars for the model template.
//
// Jet<N> carries a value and its gradient with respect to N inputs; HessianJet<N> also carries the
// Hessian. The model (bicycle_model.hpp) is written once over a scalar type S, so evaluating it
// with these types gives exact first and second derivatives of the very code the simulator runs.
// Everything is fixed-size: no evaluation allocates. Eigen 3.4's AutoDiffScalar has no atan and
// nests poorly for second derivatives, hence these two small types.

#include <cmath>

#include <Eigen/Core>

namespace pitwall {

template <int N>
struct Jet {
  using Gradient = Eigen::Matrix<double, N, 1>;
  double v = 0.0;
  Gradient g = Gradient::Zero();

  Jet() = default;
  Jet(double value) : v(value) {}  // NOLINT: constants mix freely with jets
  Jet(double value, const Gradient& grad) : v(value), g(grad) {}
  static Jet variable(double value, int index) {
    Jet j(value);
    j.g[index] = 1.0;
    return j;
  }

  // Chain rule for a unary function with derivative d at v.
  Jet chain(double fv, double d) const { return Jet(fv, d * g); }

  Jet& operator+=(const Jet& b) {
    v += b.v;
    g += b.g;
    return *this;
  }
  Jet& operator-=(const Jet& b) {
    v -= b.v;
    g -= b.g;
    return *this;
  }
  Jet& operator*=(const Jet& b) { return *this = *this * b; }
  Jet& operator/=(const Jet& b) { return *this = *this / b; }

  friend Jet operator+(Jet a, const Jet& b) { return a += b; }
  friend Jet operator-(Jet a, const Jet& b) { return a -= b; }
  friend Jet operator-(const Jet& a) { return Jet(-a.v, -a.g); }
  friend Jet operator*(const Jet& a, const Jet& b) { return Jet(a.v * b.v, b.v * a.g + a.v * b.g); }
  friend Jet operator*(double s, const Jet& a) { return Jet(s * a.v, s * a.g); }
  friend Jet operator*(const Jet& a, double s) { return Jet(s * a.v, s * a.g); }
  friend Jet operator/(const Jet& a, const Jet& b) {
    const double inv = 1.0 / b.v;
    const double q = a.v * inv;
    return Jet(q, inv * (a.g - q * b.g));
  }
  friend Jet operator/(const Jet& a, double s) { return Jet(a.v / s, a.g / s); }
  friend Jet operator/(double s, const Jet& b) {
    const double q = s / b.v;
    return Jet(q, (-q / b.v) * b.g);
  }

  friend Jet sin(const Jet& a) { return a.chain(std::sin(a.v), std::cos(a.v)); }
  friend Jet cos(const Jet& a) { return a.chain(std::cos(a.v), -std::sin(a.v)); }
  friend Jet tan(const Jet& a) {
    const double t = std::tan(a.v);
    return a.chain(t, 1.0 + t * t);
  }
  friend Jet atan(const Jet& a) { return a.chain(std::atan(a.v), 1.0 / (1.0 + a.v * a.v)); }
  friend Jet sqrt(const Jet& a) {
    const double r = std::sqrt(a.v);
    return a.chain(r, 0.5 / r);
  }
};

template <int N>
struct HessianJet {
  using Gradient = Eigen::Matrix<double, N, 1>;
  using Hessian = Eigen::Matrix<double, N, N>;
  double v = 0.0;
  Gradient g = Gradient::Zero();
  Hessian h = Hessian::Zero();

  HessianJet() = default;
  HessianJet(double value) : v(value) {}  // NOLINT: constants mix freely with jets
  HessianJet(double value, const Gradient& grad, const Hessian& hess)
      : v(value), g(grad), h(hess) {}
  static HessianJet variable(double value, int index) {
    HessianJet j(value);
    j.g[index] = 1.0;
    return j;
  }

  // Chain rule for a unary function with first derivative d1 and second derivative d2 at v.
  HessianJet chain(double fv, double d1, double d2) const {
    return HessianJet(fv, d1 * g, d1 * h + d2 * (g * g.transpose()));
  }

  HessianJet& operator+=(const HessianJet& b) {
    v += b.v;
    g += b.g;
    h += b.h;
    return *this;
  }
  HessianJet& operator-=(const HessianJet& b) {
    v -= b.v;
    g -= b.g;
    h -= b.h;
    return *this;
  }
  HessianJet& operator*=(const HessianJet& b) { return *this = *this * b; }
  HessianJet& operator/=(const HessianJet& b) { return *this = *this / b; }

  friend HessianJet operator+(HessianJet a, const HessianJet& b) { return a += b; }
  friend HessianJet operator-(HessianJet a, const HessianJet& b) { return a -= b; }
  friend HessianJet operator-(const HessianJet& a) { return HessianJet(-a.v, -a.g, -a.h); }
  friend HessianJet operator*(const HessianJet& a, const HessianJet& b) {
    const Hessian cross = a.g * b.g.transpose();
    return HessianJet(a.v * b.v, b.v * a.g + a.v * b.g,
                      b.v * a.h + a.v * b.h + cross + cross.transpose());
  }
  friend HessianJet operator*(double s, const HessianJet& a) {
    return HessianJet(s * a.v, s * a.g, s * a.h);
  }
  friend HessianJet operator*(const HessianJet& a, double s) { return s * a; }
  friend HessianJet operator/(const HessianJet& a, const HessianJet& b) {
    return a * reciprocal(b);
  }
  friend HessianJet operator/(const HessianJet& a, double s) { return (1.0 / s) * a; }
  friend HessianJet operator/(double s, const HessianJet& b) { return s * reciprocal(b); }

  friend HessianJet reciprocal(const HessianJet& a) {
    const double inv = 1.0 / a.v;
    return a.chain(inv, -inv * inv, 2.0 * inv * inv * inv);
  }
  friend HessianJet sin(const HessianJet& a) {
    const double s = std::sin(a.v);
    return a.chain(s, std::cos(a.v), -s);
  }
  friend HessianJet cos(const HessianJet& a) {
    const double c = std::cos(a.v);
    return a.chain(c, -std::sin(a.v), -c);
  }
  friend HessianJet tan(const HessianJet& a) {
    const double t = std::tan(a.v);
    const double d1 = 1.0 + t * t;
    return a.chain(t, d1, 2.0 * t * d1);
  }
  friend HessianJet atan(const HessianJet& a) {
    const double d1 = 1.0 / (1.0 + a.v * a.v);
    return a.chain(std::atan(a.v), d1, -2.0 * a.v * d1 * d1);
  }
  friend HessianJet sqrt(const HessianJet& a) {
    const double r = std::sqrt(a.v);
    return a.chain(r, 0.5 / r, -0.25 / (r * a.v));
  }
};

// Value of any model scalar, for code that branches or reports.
inline double valueOf(double x) {
  return x;
}
template <int N>
double valueOf(const Jet<N>& x) {
  return x.v;
}
template <int N>
double valueOf(const HessianJet<N>& x) {
  return x.v;
}

}  // namespace pitwall
