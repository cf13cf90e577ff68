// The SDK's dual numbers: every function's derivative against a central difference.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "kron/sdk/dual.h"

namespace kron {
namespace {

using sdk::Dual;

// d f / dx at x by the dual number, against (f(x + h) − f(x − h)) / 2h.
void ExpectDerivative(const std::string& name, const std::function<Dual<1>(Dual<1>)>& f_dual,
                      const std::function<double(double)>& f, double x) {
  const Dual<1> r = f_dual(Dual<1>::Seed(x, 0));
  EXPECT_NEAR(r.v, f(x), 1e-14 * (1 + std::abs(f(x)))) << name;
  const double h = 1e-6 * (1 + std::abs(x));
  const double fd = (f(x + h) - f(x - h)) / (2 * h);
  EXPECT_NEAR(r.d[0], fd, 1e-7 * (1 + std::abs(fd))) << name << " at " << x;
}

TEST(SdkDual, EveryFunctionHasItsDerivative) {
  using namespace kron::sdk;  // the names a model's templated residual calls
  struct Case {
    const char* name;
    std::function<Dual<1>(Dual<1>)> dual;
    std::function<double(double)> plain;
    double x;
  };
  const std::vector<Case> cases{
      {"sin", [](Dual<1> a) { return sin(a); }, [](double a) { return sin(a); }, 0.7},
      {"cos", [](Dual<1> a) { return cos(a); }, [](double a) { return cos(a); }, 0.7},
      {"tan", [](Dual<1> a) { return tan(a); }, [](double a) { return tan(a); }, 0.7},
      {"asin", [](Dual<1> a) { return asin(a); }, [](double a) { return asin(a); }, 0.3},
      {"acos", [](Dual<1> a) { return acos(a); }, [](double a) { return acos(a); }, 0.3},
      {"atan", [](Dual<1> a) { return atan(a); }, [](double a) { return atan(a); }, 1.3},
      {"sinh", [](Dual<1> a) { return sinh(a); }, [](double a) { return sinh(a); }, 0.4},
      {"cosh", [](Dual<1> a) { return cosh(a); }, [](double a) { return cosh(a); }, 0.4},
      {"tanh", [](Dual<1> a) { return tanh(a); }, [](double a) { return tanh(a); }, 0.4},
      {"exp", [](Dual<1> a) { return exp(a); }, [](double a) { return exp(a); }, 0.4},
      {"expm1", [](Dual<1> a) { return expm1(a); }, [](double a) { return expm1(a); }, 0.4},
      {"log", [](Dual<1> a) { return log(a); }, [](double a) { return log(a); }, 2.5},
      {"log1p", [](Dual<1> a) { return log1p(a); }, [](double a) { return log1p(a); }, 2.5},
      {"log10", [](Dual<1> a) { return log10(a); }, [](double a) { return log10(a); }, 2.5},
      {"log2", [](Dual<1> a) { return log2(a); }, [](double a) { return log2(a); }, 2.5},
      {"sqrt", [](Dual<1> a) { return sqrt(a); }, [](double a) { return sqrt(a); }, 2.5},
      {"cbrt", [](Dual<1> a) { return cbrt(a); }, [](double a) { return cbrt(a); }, 2.5},
      {"pow", [](Dual<1> a) { return pow(a, 1.7); }, [](double a) { return pow(a, 1.7); }, 2.5},
      {"pow dual", [](Dual<1> a) { return pow(a, a); }, [](double a) { return pow(a, a); }, 1.5},
      {"abs", [](Dual<1> a) { return abs(a); }, [](double a) { return abs(a); }, -0.8},
      {"fabs", [](Dual<1> a) { return fabs(a); }, [](double a) { return fabs(a); }, 0.8},
      {"atan2 y", [](Dual<1> a) { return atan2(a, Dual<1>(-0.5)); },
       [](double a) { return atan2(a, -0.5); }, 0.3},
      {"atan2 x", [](Dual<1> a) { return atan2(Dual<1>(0.3), a); },
       [](double a) { return atan2(0.3, a); }, -0.5},
      {"hypot", [](Dual<1> a) { return hypot(a, Dual<1>(2.0)); },
       [](double a) { return hypot(a, 2.0); }, 1.5},
      {"a smooth saturation", [](Dual<1> a) { return 0.5 * tanh(a / 0.5); },
       [](double a) { return 0.5 * tanh(a / 0.5); }, 0.2},
  };
  for (const Case& c : cases) ExpectDerivative(c.name, c.dual, c.plain, c.x);
}

}  // namespace
}  // namespace kron
