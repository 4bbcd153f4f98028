#pragma once

// Second derivatives of a weighted sum of model outputs by forward-over-reverse AD.
//
// HessianJet<N> (jet.hpp) carries a full N x N Hessian through every operation of the model:
// each product costs ~4 N^2 flops whatever the weights. The LTO only needs the Hessian of one
// scalar per point, the Lagrangian's share sum_i w_i out_i. Recorded once with Jet<N> values
// (value and gradient) and swept back with Jet<N> adjoints, each operation costs a few Jet
// products (~4 N flops), and the adjoint of input j comes out as [dL/dz_j, d2L/dz_j dz]. On the
// LTO's points (N = 9) that is about five times fewer instructions than HessianJet.
//
// TapeJet<N> is a model scalar like Jet and HessianJet: the model template is evaluated with it
// unchanged. Each variable knows the tape it was recorded on; constants (from double) need none.
// The tape keeps its storage between recordings, so after the first point nothing allocates.

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "solver/model/jet.hpp"

namespace pitwall {

template <int N>
class HessianTape;

template <int N>
class TapeJet {
 public:
  using Value = Jet<N>;

  TapeJet() = default;
  TapeJet(double value) : x_(value) {}  // NOLINT: constants mix freely with jets

  double value() const { return x_.v; }

  TapeJet& operator+=(const TapeJet& b) { return *this = *this + b; }
  TapeJet& operator-=(const TapeJet& b) { return *this = *this - b; }
  TapeJet& operator*=(const TapeJet& b) { return *this = *this * b; }
  TapeJet& operator/=(const TapeJet& b) { return *this = *this / b; }

  friend TapeJet operator+(const TapeJet& a, const TapeJet& b) {
    return binary(a.x_ + b.x_, a, Value(1.0), b, Value(1.0));
  }
  friend TapeJet operator-(const TapeJet& a, const TapeJet& b) {
    return binary(a.x_ - b.x_, a, Value(1.0), b, Value(-1.0));
  }
  friend TapeJet operator-(const TapeJet& a) { return unary(-a.x_, a, Value(-1.0)); }
  friend TapeJet operator*(const TapeJet& a, const TapeJet& b) {
    return binary(a.x_ * b.x_, a, b.x_, b, a.x_);
  }
  friend TapeJet operator/(const TapeJet& a, const TapeJet& b) {
    const Value inv = 1.0 / b.x_;
    const Value q = a.x_ * inv;
    return binary(q, a, inv, b, -(q * inv));
  }
  // With a constant on one side the partial is that constant (no Jet product on the way back).
  friend TapeJet operator+(const TapeJet& a, double s) { return unary(a.x_ + Value(s), a, 1.0); }
  friend TapeJet operator+(double s, const TapeJet& a) { return a + s; }
  friend TapeJet operator-(const TapeJet& a, double s) { return unary(a.x_ - Value(s), a, 1.0); }
  friend TapeJet operator-(double s, const TapeJet& a) { return unary(Value(s) - a.x_, a, -1.0); }
  friend TapeJet operator*(const TapeJet& a, double s) { return unary(s * a.x_, a, Value(s)); }
  friend TapeJet operator*(double s, const TapeJet& a) { return a * s; }
  friend TapeJet operator/(const TapeJet& a, double s) { return a * (1.0 / s); }
  friend TapeJet operator/(double s, const TapeJet& b) {
    const Value inv = 1.0 / b.x_;
    const Value q = s * inv;
    return unary(q, b, -(q * inv));
  }

  friend TapeJet sin(const TapeJet& a) {
    const double s = std::sin(a.x_.v);
    const double c = std::cos(a.x_.v);
    return unary(a.x_.chain(s, c), a, a.x_.chain(c, -s));
  }
  friend TapeJet cos(const TapeJet& a) {
    const double s = std::sin(a.x_.v);
    const double c = std::cos(a.x_.v);
    return unary(a.x_.chain(c, -s), a, a.x_.chain(-s, -c));
  }
  friend TapeJet tan(const TapeJet& a) {
    const double t = std::tan(a.x_.v);
    const double d1 = 1.0 + t * t;
    return unary(a.x_.chain(t, d1), a, a.x_.chain(d1, 2.0 * t * d1));
  }
  friend TapeJet atan(const TapeJet& a) {
    const double d1 = 1.0 / (1.0 + a.x_.v * a.x_.v);
    return unary(a.x_.chain(std::atan(a.x_.v), d1), a, a.x_.chain(d1, -2.0 * a.x_.v * d1 * d1));
  }
  friend TapeJet sqrt(const TapeJet& a) {
    const double r = std::sqrt(a.x_.v);
    return unary(a.x_.chain(r, 0.5 / r), a, a.x_.chain(0.5 / r, -0.25 / (r * a.x_.v)));
  }

 private:
  friend class HessianTape<N>;

  // The result of an operation with local partials d = d(result)/d(operand), each a Jet: the
  // partial's value and its own gradient, which the reverse sweep needs for second derivatives.
  static TapeJet unary(const Value& result, const TapeJet& a, const Value& da) {
    TapeJet out;
    out.x_ = result;
    if (a.tape_ != nullptr) {
      out.tape_ = a.tape_;
      out.node_ = a.tape_->record(a.node_, da, -1, Value());
    }
    return out;
  }
  static TapeJet binary(const Value& result, const TapeJet& a, const Value& da, const TapeJet& b,
                        const Value& db) {
    if (a.tape_ == nullptr) return unary(result, b, db);
    if (b.tape_ == nullptr) return unary(result, a, da);
    TapeJet out;
    out.x_ = result;
    out.tape_ = a.tape_;
    out.node_ = a.tape_->record(a.node_, da, b.node_, db);
    return out;
  }

  Value x_;
  HessianTape<N>* tape_ = nullptr;
  int node_ = -1;
};

template <int N>
class HessianTape {
 public:
  using Value = Jet<N>;
  using Hessian = Eigen::Matrix<double, N, N>;

  // Starts a recording: the N independent variables at z (nodes 0 .. N-1).
  std::array<TapeJet<N>, N> variables(const std::array<double, N>& z) {
    nodes_.clear();
    std::array<TapeJet<N>, N> out;
    for (int i = 0; i < N; ++i) {
      out[i].x_ = Value::variable(z[i], i);
      out[i].tape_ = this;
      out[i].node_ = record(-1, Value(), -1, Value());
    }
    adjoint_ready_ = false;
    return out;
  }

  // Adds weight * output to the scalar whose Hessian hessian() returns.
  void seed(const TapeJet<N>& output, double weight) {
    prepareAdjoints();
    if (output.tape_ == this) adjoint_[output.node_].v += weight;
  }

  // The Hessian of the seeded sum with respect to the variables (the reverse sweep).
  void hessian(Hessian& h) {
    prepareAdjoints();
    for (int c = static_cast<int>(nodes_.size()) - 1; c >= N; --c) {
      const Value& adjoint = adjoint_[c];
      if (adjoint.v == 0.0 && adjoint.g.isZero(0.0)) continue;
      const Node& node = nodes_[c];
      if (node.a >= 0) accumulate(adjoint_[node.a], adjoint, node.da);
      if (node.b >= 0) accumulate(adjoint_[node.b], adjoint, node.db);
    }
    for (int j = 0; j < N; ++j) h.col(j) = adjoint_[j].g;
    adjoint_ready_ = false;
  }

  std::size_t size() const { return nodes_.size(); }

 private:
  friend class TapeJet<N>;

  struct Node {
    int a = -1;
    int b = -1;
    Value da;
    Value db;
  };

  int record(int a, const Value& da, int b, const Value& db) {
    nodes_.push_back(Node{a, b, da, db});
    return static_cast<int>(nodes_.size()) - 1;
  }

  void prepareAdjoints() {
    if (adjoint_ready_) return;
    adjoint_.assign(nodes_.size(), Value());
    adjoint_ready_ = true;
  }

  // target += adjoint * partial, as Jets (the product rule carries the second derivatives).
  static void accumulate(Value& target, const Value& adjoint, const Value& partial) {
    target.v += adjoint.v * partial.v;
    target.g += adjoint.v * partial.g + partial.v * adjoint.g;
  }

  std::vector<Node> nodes_;
  std::vector<Value> adjoint_;
  bool adjoint_ready_ = false;
};

template <int N>
double valueOf(const TapeJet<N>& x) {
  return x.value();
}

}  // namespace pitwall
