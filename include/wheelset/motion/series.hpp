// wheelset/motion/series.hpp — BivariateSeries<N>: a truncated bivariate Taylor series in (ψ, ϑ)
// about the origin, total order N, as a scalar type (arithmetic, sin, cos, sqrt; Eigen NumTraits)
// that flows through the contact equations and the rates to give the coefficients of eq. (6).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace wheelset {

// ---------------------------------------------------------------------------------------------
// Truncated bivariate Taylor series in (ψ, ϑ) about the origin, total order N.

template <int N>
class BivariateSeries {
 public:
  static_assert(N >= 0 && N <= 8, "order 0..8");
  static constexpr int kOrder = N;
  static constexpr int kSize = (N + 1) * (N + 2) / 2;
  // Position of the coefficient of ψ^i ϑ^j (graded order).
  static constexpr int index(int i, int j) { return (i + j) * (i + j + 1) / 2 + j; }

  BivariateSeries() = default;
  explicit BivariateSeries(double value) { c_[0] = value; }
  // The variable v (0: ψ, 1: ϑ) about `value`.
  static BivariateSeries variable(int v, double value = 0.0) {
    BivariateSeries s(value);
    if (N >= 1) s.c_[static_cast<std::size_t>(v == 0 ? index(1, 0) : index(0, 1))] = 1.0;
    return s;
  }

  double value() const { return c_[0]; }
  // Coefficient of ψ^i ϑ^j (∂^(i+j)/∂ψ^i∂ϑ^j divided by i! j!); 0 above the order.
  double coefficient(int i, int j) const {
    return (i < 0 || j < 0 || i + j > N) ? 0.0 : c_[static_cast<std::size_t>(index(i, j))];
  }
  double& operator[](int k) { return c_[static_cast<std::size_t>(k)]; }
  double operator[](int k) const { return c_[static_cast<std::size_t>(k)]; }

  BivariateSeries& operator+=(const BivariateSeries& o) {
    for (int k = 0; k < kSize; ++k) (*this)[k] += o[k];
    return *this;
  }
  BivariateSeries& operator-=(const BivariateSeries& o) {
    for (int k = 0; k < kSize; ++k) (*this)[k] -= o[k];
    return *this;
  }
  BivariateSeries& operator*=(const BivariateSeries& o) { return *this = *this * o; }
  BivariateSeries& operator/=(const BivariateSeries& o) { return *this = *this / o; }
  BivariateSeries& operator+=(double s) {
    c_[0] += s;
    return *this;
  }
  BivariateSeries& operator-=(double s) {
    c_[0] -= s;
    return *this;
  }
  BivariateSeries& operator*=(double s) {
    for (auto& x : c_) x *= s;
    return *this;
  }

  friend BivariateSeries operator+(BivariateSeries a, const BivariateSeries& b) { return a += b; }
  friend BivariateSeries operator-(BivariateSeries a, const BivariateSeries& b) { return a -= b; }
  friend BivariateSeries operator+(BivariateSeries a, double s) { return a += s; }
  friend BivariateSeries operator+(double s, BivariateSeries a) { return a += s; }
  friend BivariateSeries operator-(BivariateSeries a, double s) { return a -= s; }
  friend BivariateSeries operator-(double s, const BivariateSeries& a) { return -a + s; }
  friend BivariateSeries operator-(BivariateSeries a) {
    for (auto& x : a.c_) x = -x;
    return a;
  }
  friend BivariateSeries operator+(const BivariateSeries& a) { return a; }
  friend BivariateSeries operator*(BivariateSeries a, double s) { return a *= s; }
  friend BivariateSeries operator*(double s, BivariateSeries a) { return a *= s; }
  friend BivariateSeries operator/(BivariateSeries a, double s) { return a *= 1.0 / s; }
  friend BivariateSeries operator/(double s, const BivariateSeries& a) { return s * reciprocal(a); }
  friend BivariateSeries operator/(const BivariateSeries& a, const BivariateSeries& b) {
    return a * reciprocal(b);
  }
  friend BivariateSeries operator*(const BivariateSeries& a, const BivariateSeries& b) {
    BivariateSeries out;
    for (int n1 = 0; n1 <= N; ++n1)
      for (int j1 = 0; j1 <= n1; ++j1) {
        const double x = a[index(n1 - j1, j1)];
        if (x == 0.0) continue;
        for (int n2 = 0; n2 <= N - n1; ++n2)
          for (int j2 = 0; j2 <= n2; ++j2)
            out[index(n1 - j1 + n2 - j2, j1 + j2)] += x * b[index(n2 - j2, j2)];
      }
    return out;
  }

  // φ(f) = Σ_k φ^(k)(f0)/k! (f − f0)^k for the derivatives φ^(k)(f0), k = 0..N.
  friend BivariateSeries compose(const BivariateSeries& f, const std::array<double, N + 1>& d) {
    BivariateSeries tail = f;
    tail[0] = 0.0;
    BivariateSeries out(d[0]), power(1.0);
    double factorial = 1.0;
    for (int k = 1; k <= N; ++k) {
      power = power * tail;
      factorial *= k;
      out += power * (d[static_cast<std::size_t>(k)] / factorial);
    }
    return out;
  }
  friend BivariateSeries reciprocal(const BivariateSeries& f) {
    std::array<double, N + 1> d{};
    const double x = f.value();
    double p = 1.0 / x;
    for (int k = 0; k <= N; ++k, p *= -static_cast<double>(k) / x)
      d[static_cast<std::size_t>(k)] = p;
    return compose(f, d);
  }
  friend BivariateSeries sin(const BivariateSeries& f) {
    std::array<double, N + 1> d{};
    const double s = std::sin(f.value()), c = std::cos(f.value());
    for (int k = 0; k <= N; ++k) d[static_cast<std::size_t>(k)] = std::array{s, c, -s, -c}[k % 4];
    return compose(f, d);
  }
  friend BivariateSeries cos(const BivariateSeries& f) {
    std::array<double, N + 1> d{};
    const double s = std::sin(f.value()), c = std::cos(f.value());
    for (int k = 0; k <= N; ++k) d[static_cast<std::size_t>(k)] = std::array{c, -s, -c, s}[k % 4];
    return compose(f, d);
  }
  friend BivariateSeries sqrt(const BivariateSeries& f) {
    std::array<double, N + 1> d{};
    const double x = f.value();
    double p = std::sqrt(x);  // d^k/dx^k x^(1/2) = (1/2)(−1/2)…(1/2 − k + 1) x^(1/2 − k)
    for (int k = 0; k <= N; ++k) {
      d[static_cast<std::size_t>(k)] = p;
      p *= (0.5 - k) / x;
    }
    return compose(f, d);
  }

 private:
  std::array<double, kSize> c_{};
};

template <int N>
double value_of(const BivariateSeries<N>& x) {
  return x.value();
}

}  // namespace wheelset

namespace Eigen {
template <int N>
struct NumTraits<wheelset::BivariateSeries<N>> : GenericNumTraits<double> {
  using Real = wheelset::BivariateSeries<N>;
  using NonInteger = Real;
  using Nested = Real;
  using Literal = Real;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = wheelset::BivariateSeries<N>::kSize,
    AddCost = wheelset::BivariateSeries<N>::kSize,
    MulCost = wheelset::BivariateSeries<N>::kSize * wheelset::BivariateSeries<N>::kSize
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(1e-12); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static int digits10() { return std::numeric_limits<double>::digits10; }
};
}  // namespace Eigen
