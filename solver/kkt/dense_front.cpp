#include "solver/kkt/dense_front.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

// The fronts' updates are short loops over columns of at most ~55 doubles; built a second time
// for AVX2 + FMA (picked by the loader where the CPU has them) they take ~27% fewer instructions.
// Only for GCC on x86-64 without a target CPU for the whole build (CMakeLists.txt).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define PITWALL_FRONT_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define PITWALL_FRONT_CLONES
#endif

namespace pitwall {
namespace {

// Bunch-Kaufman's growth bound: (1 + sqrt(17)) / 8.
constexpr double kAlpha = 0.6403882032022076;
// A pivot this small relative to its column as it stands is treated as zero: the factors
// would carry roundoff of the order of the matrix itself.
constexpr double kSingularRatio = 1e-14;
// Nor may a pivot be this small relative to its row as the front was assembled: after
// cancellation a whole column can sit at roundoff level, and a 1e-16 pivot would then pass the
// test above (two dependent defect rows did).
constexpr double kZeroPivot = 1e-13;

// Symmetric interchange of rows and columns a < b of the active part [k, n) of the lower
// triangle.
void interchange(const FrontView& f, int k, int a, int b) {
  const int n = f.size;
  std::swap(f.scratch[2 * n + a], f.scratch[2 * n + b]);
  for (int j = k; j < a; ++j) std::swap(f.at(a, j), f.at(b, j));
  std::swap(f.at(a, a), f.at(b, b));
  for (int j = a + 1; j < b; ++j) std::swap(f.at(j, a), f.at(b, j));
  for (int i = b + 1; i < n; ++i) std::swap(f.at(i, a), f.at(i, b));
}

double symmetricAt(const FrontView& f, int i, int j) {
  return i >= j ? f.at(i, j) : f.at(j, i);
}

}  // namespace

PITWALL_FRONT_CLONES bool factorFront(const FrontView& f, Inertia& inertia) {
  const int n = f.size;
  const int p = f.pivots;
  // The largest entry of every pivot row as assembled, for the zero-pivot test.
  double* scale = f.scratch + 2 * n;
  std::fill(scale, scale + p, 0.0);
  for (int j = 0; j < n; ++j) {
    const double* col = &f.at(0, j);
    for (int i = j; i < n; ++i) {
      const double v = std::fabs(col[i]);
      if (i < p) scale[i] = std::max(scale[i], v);
      if (j < p) scale[j] = std::max(scale[j], v);
    }
  }
  int k = 0;
  while (k < p) {
    const double absakk = std::fabs(f.at(k, k));
    int imax = k;
    double colmax = 0.0;
    for (int i = k + 1; i < p; ++i) {
      const double v = std::fabs(f.at(i, k));
      if (v > colmax) {
        colmax = v;
        imax = i;
      }
    }
    // The column's size including the trailing rows, for the singularity test.
    double column = std::max(absakk, colmax);
    for (int i = p; i < n; ++i) column = std::max(column, std::fabs(f.at(i, k)));
    if (!(std::max(absakk, colmax) > kSingularRatio * column) || column == 0.0) return false;

    int kp = k;
    int step = 1;
    if (absakk < kAlpha * colmax) {
      double rowmax = 0.0;
      for (int j = k; j < p; ++j) {
        if (j != imax) rowmax = std::max(rowmax, std::fabs(symmetricAt(f, imax, j)));
      }
      if (absakk * rowmax >= kAlpha * colmax * colmax) {
        kp = k;
      } else if (std::fabs(f.at(imax, imax)) >= kAlpha * rowmax) {
        kp = imax;
      } else {
        kp = imax;
        step = 2;
      }
    }
    const int kk = k + step - 1;
    if (kp != kk) interchange(f, k, kk, kp);
    f.swap[kk] = kp;

    if (step == 1) {
      f.kind[k] = 1;
      f.swap[k] = kp;
      const double d = f.at(k, k);
      if (!(std::fabs(d) > kSingularRatio * column) || !(std::fabs(d) > kZeroPivot * scale[k])) {
        return false;
      }
      const double inv = 1.0 / d;
      for (int j = k + 1; j < n; ++j) {
        const double c = f.at(j, k);
        if (c == 0.0) continue;
        const double l = c * inv;
        double* col = &f.at(0, j);
        const double* src = &f.at(0, k);
        for (int i = j; i < n; ++i) col[i] -= src[i] * l;
      }
      for (int j = k + 1; j < n; ++j) f.at(j, k) *= inv;
      (d > 0.0 ? inertia.positive : inertia.negative) += 1;
    } else {
      f.kind[k] = 2;
      f.kind[k + 1] = 0;
      f.swap[k] = k;
      const double d11 = f.at(k, k);
      const double d21 = f.at(k + 1, k);
      const double d22 = f.at(k + 1, k + 1);
      const double det = d11 * d22 - d21 * d21;
      if (!(std::fabs(det) > kSingularRatio * (std::fabs(d11 * d22) + d21 * d21)) ||
          !(std::fabs(det) > kZeroPivot * scale[k] * scale[k + 1])) {
        return false;
      }
      // l_j = D^-1 [a_jk, a_j,k+1] for every later row j, before any of them is overwritten.
      double* l1 = f.scratch;
      double* l2 = f.scratch + n;
      for (int j = k + 2; j < n; ++j) {
        const double w1 = f.at(j, k);
        const double w2 = f.at(j, k + 1);
        l1[j] = (d22 * w1 - d21 * w2) / det;
        l2[j] = (d11 * w2 - d21 * w1) / det;
      }
      const double* c1 = &f.at(0, k);
      const double* c2 = &f.at(0, k + 1);
      for (int j = k + 2; j < n; ++j) {
        if (l1[j] == 0.0 && l2[j] == 0.0) continue;
        double* col = &f.at(0, j);
        for (int i = j; i < n; ++i) col[i] -= c1[i] * l1[j] + c2[i] * l2[j];
      }
      for (int j = k + 2; j < n; ++j) {
        f.at(j, k) = l1[j];
        f.at(j, k + 1) = l2[j];
      }
      if (det < 0.0) {
        inertia.positive += 1;
        inertia.negative += 1;
      } else {
        (d11 > 0.0 ? inertia.positive : inertia.negative) += 2;
      }
    }
    k += step;
  }
  return true;
}

PITWALL_FRONT_CLONES void forwardFront(const FrontView& f, double* x) {
  const int n = f.size;
  int k = 0;
  while (k < f.pivots) {
    if (f.kind[k] == 1) {
      if (f.swap[k] != k) std::swap(x[k], x[f.swap[k]]);
      const double xk = x[k];
      if (xk != 0.0) {
        const double* l = &f.at(0, k);
        for (int i = k + 1; i < n; ++i) x[i] -= l[i] * xk;
      }
      x[k] = xk / f.at(k, k);
      k += 1;
    } else {
      if (f.swap[k + 1] != k + 1) std::swap(x[k + 1], x[f.swap[k + 1]]);
      const double x1 = x[k];
      const double x2 = x[k + 1];
      const double* l1 = &f.at(0, k);
      const double* l2 = &f.at(0, k + 1);
      for (int i = k + 2; i < n; ++i) x[i] -= l1[i] * x1 + l2[i] * x2;
      const double d11 = f.at(k, k);
      const double d21 = f.at(k + 1, k);
      const double d22 = f.at(k + 1, k + 1);
      const double det = d11 * d22 - d21 * d21;
      x[k] = (d22 * x1 - d21 * x2) / det;
      x[k + 1] = (d11 * x2 - d21 * x1) / det;
      k += 2;
    }
  }
}

PITWALL_FRONT_CLONES void backwardFront(const FrontView& f, double* x) {
  const int n = f.size;
  int k = f.pivots - 1;
  while (k >= 0) {
    if (f.kind[k] == 1) {
      const double* l = &f.at(0, k);
      double sum = 0.0;
      for (int i = k + 1; i < n; ++i) sum += l[i] * x[i];
      x[k] -= sum;
      if (f.swap[k] != k) std::swap(x[k], x[f.swap[k]]);
      k -= 1;
    } else {
      // k is the second row of the 2x2 pivot that starts at k - 1.
      const double* l1 = &f.at(0, k - 1);
      const double* l2 = &f.at(0, k);
      double s1 = 0.0;
      double s2 = 0.0;
      for (int i = k + 1; i < n; ++i) {
        s1 += l1[i] * x[i];
        s2 += l2[i] * x[i];
      }
      x[k - 1] -= s1;
      x[k] -= s2;
      if (f.swap[k] != k) std::swap(x[k], x[f.swap[k]]);
      k -= 2;
    }
  }
}

}  // namespace pitwall
