// Built against wheelset::core alone (no Eigen, Ceres, NLopt or SUNDIALS): the EN 15302
// equivalent conicity of a cone's Δr table, Δr = 2 h y, is h by the nonlinear method.
#include <wheelset/en15302/conicity.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  const double h = 0.05;
  std::vector<double> y, dr;
  for (int i = -100; i <= 100; ++i) {
    y.push_back(i * 1e-4);
    dr.push_back(2 * h * y.back());
  }
  const wheelset::DeltaRFunction table(y, dr, "cone");
  const double tan_ge = wheelset::equivalent_conicity(table, 3e-3).nonlinear;
  std::printf("cone h = %.3f: tan ge at 3 mm = %.6f\n", h, tan_ge);
  return std::abs(tan_ge - h) < 1e-4 ? 0 : 1;
}
