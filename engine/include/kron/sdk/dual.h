/// @file
/// Forward-mode dual numbers with a fixed number of derivative directions.
///
/// A model author writes one residual templated on the scalar type T. The SDK calls it
/// with T = double for the residual and with T = Dual<N> for the Jacobian, where N is
/// the number of independent quantities of one instance (its variables, their time
/// derivatives and its inputs). Dual<N> carries the value and the N partial
/// derivatives:  f(a + b ε) = f(a) + f'(a) b ε,  ε² = 0.
///
/// Differentiable: + − * / (with doubles on either side), sin cos tan asin acos atan
/// atan2 sinh cosh tanh exp expm1 log log1p log10 log2 sqrt cbrt pow (double or dual
/// exponent) hypot abs fabs; call them unqualified or as kron::sdk::f, not std::f. The functions without
/// a useful derivative (floor, ceil, round, trunc, fmod, erf, ...) are a compile error
/// that names this list.
#ifndef KRON_SDK_DUAL_H_
#define KRON_SDK_DUAL_H_

#include <array>
#include <cmath>

namespace kron::sdk {

namespace detail {
#if defined(KRON_SDK_LIBMVEC)
// glibc's libmvec holds SIMD variants of sin and cos under the x86-64 vector function
// ABI (_ZGVbN2v_sin for SSE2, _ZGVdN4v_sin for AVX2, ...). Declared so, libm's own
// sin and cos under another name, a loop under `#pragma omp simd` (the SDK's batch
// loops, model.h) calls them 2 or 4 lanes at a time; anywhere else they are libm's.
// kron_add_plugin() defines KRON_SDK_LIBMVEC for GCC on x86-64 and links libmvec.
extern "C" double kron_sdk_vector_sin(double) noexcept __asm__("sin")
    __attribute__((simd("notinbranch"), const));
extern "C" double kron_sdk_vector_cos(double) noexcept __asm__("cos")
    __attribute__((simd("notinbranch"), const));
inline double Sin(double a) { return kron_sdk_vector_sin(a); }
inline double Cos(double a) { return kron_sdk_vector_cos(a); }
#else
inline double Sin(double a) { return std::sin(a); }
inline double Cos(double a) { return std::cos(a); }
#endif
}  // namespace detail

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
  return Chain(a, detail::Sin(a.v), detail::Cos(a.v));
}
template <int N>
Dual<N> cos(const Dual<N>& a) {
  return Chain(a, detail::Cos(a.v), -detail::Sin(a.v));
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

template <int N>
Dual<N> tan(const Dual<N>& a) {
  const double t = std::tan(a.v);
  return Chain(a, t, 1.0 + t * t);
}
template <int N>
Dual<N> asin(const Dual<N>& a) {
  return Chain(a, std::asin(a.v), 1.0 / std::sqrt(1.0 - a.v * a.v));
}
template <int N>
Dual<N> acos(const Dual<N>& a) {
  return Chain(a, std::acos(a.v), -1.0 / std::sqrt(1.0 - a.v * a.v));
}
template <int N>
Dual<N> atan(const Dual<N>& a) {
  return Chain(a, std::atan(a.v), 1.0 / (1.0 + a.v * a.v));
}
template <int N>
Dual<N> sinh(const Dual<N>& a) {
  return Chain(a, std::sinh(a.v), std::cosh(a.v));
}
template <int N>
Dual<N> cosh(const Dual<N>& a) {
  return Chain(a, std::cosh(a.v), std::sinh(a.v));
}
template <int N>
Dual<N> log1p(const Dual<N>& a) {
  return Chain(a, std::log1p(a.v), 1.0 / (1.0 + a.v));
}
template <int N>
Dual<N> log10(const Dual<N>& a) {
  return Chain(a, std::log10(a.v), 1.0 / (a.v * std::log(10.0)));
}
template <int N>
Dual<N> log2(const Dual<N>& a) {
  return Chain(a, std::log2(a.v), 1.0 / (a.v * std::log(2.0)));
}
template <int N>
Dual<N> cbrt(const Dual<N>& a) {
  const double c = std::cbrt(a.v);
  return Chain(a, c, 1.0 / (3.0 * c * c));
}
template <int N>
Dual<N> expm1(const Dual<N>& a) {
  return Chain(a, std::expm1(a.v), std::exp(a.v));
}
/// |a|, with the derivative sign(a) (0 at a = 0).
template <int N>
Dual<N> abs(const Dual<N>& a) {
  return Chain(a, std::abs(a.v), a.v > 0 ? 1.0 : a.v < 0 ? -1.0 : 0.0);
}
template <int N>
Dual<N> fabs(const Dual<N>& a) {
  return abs(a);
}
template <int N>
Dual<N> pow(const Dual<N>& a, const Dual<N>& b) {
  return exp(b * log(a));
}
/// atan2(y, x), the angle of (x, y): d = (x dy − y dx) / (x² + y²).
template <int N>
Dual<N> atan2(const Dual<N>& y, const Dual<N>& x) {
  const double r2 = x.v * x.v + y.v * y.v;
  Dual<N> r(std::atan2(y.v, x.v));
  for (int k = 0; k < N; ++k) r.d[k] = (x.v * y.d[k] - y.v * x.d[k]) / r2;
  return r;
}
template <int N>
Dual<N> hypot(const Dual<N>& a, const Dual<N>& b) {
  return sqrt(a * a + b * b);
}

// Functions without a (useful) derivative: calling one on a dual number is a compile
// error that says so, not a page of failed overloads.
#define KRON_SDK_NOT_DIFFERENTIABLE(f)                                                          \
  template <int N, class... Rest>                                                               \
  Dual<N> f(const Dual<N>&, const Rest&...) {                                                   \
    static_assert(N < 0, "kron::sdk::" #f                                                       \
                         " is not provided for dual numbers (the Jacobian's scalar type): "     \
                         "the differentiable functions are + - * /, sin cos tan asin acos atan " \
                         "atan2 sinh cosh tanh exp expm1 log log1p log10 log2 sqrt cbrt pow hypot abs fabs; "   \
                         "see docs/plugin-guide.md");                                           \
    return {};                                                                                  \
  }
KRON_SDK_NOT_DIFFERENTIABLE(floor)
KRON_SDK_NOT_DIFFERENTIABLE(ceil)
KRON_SDK_NOT_DIFFERENTIABLE(round)
KRON_SDK_NOT_DIFFERENTIABLE(trunc)
KRON_SDK_NOT_DIFFERENTIABLE(fmod)
KRON_SDK_NOT_DIFFERENTIABLE(erf)
KRON_SDK_NOT_DIFFERENTIABLE(erfc)
KRON_SDK_NOT_DIFFERENTIABLE(tgamma)
KRON_SDK_NOT_DIFFERENTIABLE(lgamma)
#undef KRON_SDK_NOT_DIFFERENTIABLE

// The same names for plain doubles, so that templated code can call kron::sdk::sin
// (or `using namespace kron::sdk`) whatever its scalar type.
inline double sin(double a) { return detail::Sin(a); }
inline double cos(double a) { return detail::Cos(a); }
inline double tan(double a) { return std::tan(a); }
inline double asin(double a) { return std::asin(a); }
inline double acos(double a) { return std::acos(a); }
inline double atan(double a) { return std::atan(a); }
inline double atan2(double y, double x) { return std::atan2(y, x); }
inline double sinh(double a) { return std::sinh(a); }
inline double cosh(double a) { return std::cosh(a); }
inline double tanh(double a) { return std::tanh(a); }
inline double exp(double a) { return std::exp(a); }
inline double expm1(double a) { return std::expm1(a); }
inline double log(double a) { return std::log(a); }
inline double log1p(double a) { return std::log1p(a); }
inline double log10(double a) { return std::log10(a); }
inline double log2(double a) { return std::log2(a); }
inline double cbrt(double a) { return std::cbrt(a); }
inline double sqrt(double a) { return std::sqrt(a); }
inline double pow(double a, double p) { return std::pow(a, p); }
inline double hypot(double a, double b) { return std::hypot(a, b); }
inline double abs(double a) { return std::abs(a); }
inline double fabs(double a) { return std::fabs(a); }

/// The value part of a scalar, for code templated on double or Dual.
inline double Value(double x) { return x; }
template <int N>
double Value(const Dual<N>& x) {
  return x.v;
}

}  // namespace kron::sdk

#endif  // KRON_SDK_DUAL_H_
