#pragma once
// Gauss-Legendre rules for the tests' independent references (Newton's method on P_n).
#include <cmath>
#include <vector>

namespace luxgrid::test {

struct QuadratureRule {
  std::vector<double> x, w;
};

/// The n-point rule on [a, b].
inline QuadratureRule gauss_legendre(int n, double a, double b) {
  const double pi = 3.14159265358979323846;
  QuadratureRule r;
  for (int i = 0; i < n; ++i) {
    double z = std::cos(pi * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-16) break;
    }
    r.x.push_back(0.5 * (a + b) + 0.5 * (b - a) * z);
    r.w.push_back(0.5 * (b - a) * 2.0 / ((1.0 - z * z) * dp * dp));
  }
  return r;
}

/// `panels` equal panels of the n-point rule on [a, b].
inline QuadratureRule composite_gauss_legendre(int n, int panels, double a, double b) {
  QuadratureRule all;
  const double h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const QuadratureRule r = gauss_legendre(n, a + p * h, a + (p + 1) * h);
    all.x.insert(all.x.end(), r.x.begin(), r.x.end());
    all.w.insert(all.w.end(), r.w.begin(), r.w.end());
  }
  return all;
}

}  // namespace luxgrid::test
