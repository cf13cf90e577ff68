/// @file
/// Forward-mode dual numbers with a fixed number of derivative directions.
///
/// A model author writes one residual templated on the scalar type T. The SDK calls it
/// with T = double for the residual and with T = Dual<N> for the Jacobian, where N is
/// the number of independent quantities of one instance (its variables, their time
/// derivatives and its inputs). Dual<N> carries the value and the N partial
/// derivatives:  f(a + b ε) = f(a) + f'(a) b ε,  ε² = 0.
#ifndef KRON_SDK_DUAL_H_
#define KRON_SDK_DUAL_H_

#include <array>
#include <cmath>

namespace kron::sdk {

/// A value and its gradient with respect to N seeded directions.
template <int N>
struct Dual {
  double v = 0.0;
  std::array<double, N> d{};

  constexpr Dual() = default;
  constexpr Dual(double value) : v(value) {}  // NOLINT: constants promote implicitly

  /// A variable: value `value`, seeded in direction `k`.
  static constexpr Dual Seed(double value, int k) {
    Dual x(value);
    x.d[k] = 1.0;
    return x;
  }

  constexpr Dual& operator+=(const Dual& o) {
    v += o.v;
    for (int k = 0; k < N; ++k) d[k] += o.d[k];
    return *this;
  }
  constexpr Dual& operator-=(const Dual& o) {
    v -= o.v;
    for (int k = 0; k < N; ++k) d[k] -= o.d[k];
    return *this;
  }
  constexpr Dual& operator*=(const Dual& o) {
    for (int k = 0; k < N; ++k) d[k] = d[k] * o.v + v * o.d[k];
    v *= o.v;
    return *this;
  }
  constexpr Dual& operator/=(const Dual& o) {
    const double inv = 1.0 / o.v;
    for (int k = 0; k < N; ++k) d[k] = (d[k] - v * inv * o.d[k]) * inv;
    v *= inv;
    return *this;
  }
};

template <int N>
constexpr Dual<N> operator-(Dual<N> a) {
  a.v = -a.v;
  for (auto& x : a.d) x = -x;
  return a;
}
template <int N>
constexpr Dual<N> operator+(Dual<N> a, const Dual<N>& b) {
  return a += b;
}
template <int N>
constexpr Dual<N> operator-(Dual<N> a, const Dual<N>& b) {
  return a -= b;
}
template <int N>
constexpr Dual<N> operator*(Dual<N> a, const Dual<N>& b) {
  return a *= b;
}
template <int N>
constexpr Dual<N> operator/(Dual<N> a, const Dual<N>& b) {
  return a /= b;
}
template <int N>
constexpr Dual<N> operator+(Dual<N> a, double b) {
  a.v += b;
  return a;
}
template <int N>
constexpr Dual<N> operator+(double a, Dual<N> b) {
  b.v += a;
  return b;
}
template <int N>
constexpr Dual<N> operator-(Dual<N> a, double b) {
  a.v -= b;
  return a;
}
template <int N>
constexpr Dual<N> operator-(double a, const Dual<N>& b) {
  return Dual<N>(a) - b;
}
template <int N>
constexpr Dual<N> operator*(Dual<N> a, double b) {
  a.v *= b;
  for (auto& x : a.d) x *= b;
  return a;
}
template <int N>
constexpr Dual<N> operator*(double a, Dual<N> b) {
  return b * a;
}
template <int N>
constexpr Dual<N> operator/(Dual<N> a, double b) {
  return a * (1.0 / b);
}
template <int N>
constexpr Dual<N> operator/(double a, const Dual<N>& b) {
  return Dual<N>(a) / b;
}

// Elementary functions: value f(v), derivative f'(v) times the gradient.
template <int N>
Dual<N> Chain(const Dual<N>& a, double f, double df) {
  Dual<N> r(f);
  for (int k = 0; k < N; ++k) r.d[k] = df * a.d[k];
  return r;
}
template <int N>
Dual<N> sin(const Dual<N>& a) {
  return Chain(a, std::sin(a.v), std::cos(a.v));
}
template <int N>
Dual<N> cos(const Dual<N>& a) {
  return Chain(a, std::cos(a.v), -std::sin(a.v));
}
template <int N>
Dual<N> exp(const Dual<N>& a) {
  const double e = std::exp(a.v);
  return Chain(a, e, e);
}
template <int N>
Dual<N> log(const Dual<N>& a) {
  return Chain(a, std::log(a.v), 1.0 / a.v);
}
template <int N>
Dual<N> sqrt(const Dual<N>& a) {
  const double s = std::sqrt(a.v);
  return Chain(a, s, 0.5 / s);
}
template <int N>
Dual<N> pow(const Dual<N>& a, double p) {
  return Chain(a, std::pow(a.v, p), p * std::pow(a.v, p - 1.0));
}
template <int N>
Dual<N> tanh(const Dual<N>& a) {
  const double t = std::tanh(a.v);
  return Chain(a, t, 1.0 - t * t);
}

// The same names for plain doubles, so that templated code can call kron::sdk::sin
// (or `using namespace kron::sdk`) whatever its scalar type.
inline double sin(double a) { return std::sin(a); }
inline double cos(double a) { return std::cos(a); }
inline double exp(double a) { return std::exp(a); }
inline double log(double a) { return std::log(a); }
inline double sqrt(double a) { return std::sqrt(a); }
inline double pow(double a, double p) { return std::pow(a, p); }
inline double tanh(double a) { return std::tanh(a); }

/// The value part of a scalar, for code templated on double or Dual.
inline double Value(double x) { return x; }
template <int N>
double Value(const Dual<N>& x) {
  return x.v;
}

}  // namespace kron::sdk

#endif  // KRON_SDK_DUAL_H_
