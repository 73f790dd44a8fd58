// Closure balancing and solvers of the radiosity system (host/indirect/linear_solve.hpp).
#include "host/indirect/linear_solve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace luxgrid::detail {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

double max_closure_defect(const std::vector<float>& G, const std::vector<double>& area) {
  const std::size_t n = area.size();
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0;
    for (std::size_t j = 0; j < n; ++j) s += G[i * n + j];
    worst = std::max(worst, std::fabs(s / area[i] - 1.0));
  }
  return worst;
}

int balance_exchange(std::vector<float>& G, const std::vector<double>& area, double tolerance, int max_sweeps) {
  const std::size_t n = area.size();
  std::vector<double> s(n, 1.0), y(n);
  int sweep = 0;
  for (; sweep < max_sweeps; ++sweep) {
    column_matvec(G, n, s, y);  // G symmetric: column j == row j
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double row = s[i] * y[i];
      worst = std::max(worst, std::fabs(row / area[i] - 1.0));
      if (row > 0) s[i] *= std::sqrt(area[i] / row);
    }
    if (worst < tolerance) break;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) G[i * n + j] = static_cast<float>(s[i] * s[j] * G[i * n + j]);
  return sweep;
}

void column_matvec(const std::vector<float>& M, std::size_t n_out, const std::vector<double>& x, std::vector<double>& y) {
  const std::size_t n_in = x.size();
  y.assign(n_out, 0.0);
  double* yp = y.data();
  for (std::size_t j = 0; j < n_in; ++j) {
    const double xj = x[j];
    if (xj == 0.0) continue;
    const float* col = M.data() + j * n_out;
    for (std::size_t o = 0; o < n_out; ++o) yp[o] += static_cast<double>(col[o]) * xj;
  }
}

PackedSymmetric::PackedSymmetric(const std::vector<float>& full, std::size_t n) : n_(n) {
  data_.reserve(n * (n - (n > 0 ? 1 : 0)) / 2);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < j; ++i) data_.push_back(full[i * n + j]);
}

void PackedSymmetric::apply(const std::vector<double>& x, std::vector<double>& y) const {
  y.assign(n_, 0.0);
  double* yp = y.data();
  const double* xp = x.data();
  const float* c = data_.data();
  for (std::size_t j = 0; j < n_; ++j) {
    const double xj = xp[j];
    // Four partial sums: one chain would be latency-bound (no reassociation without fast-math).
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
    std::size_t i = 0;
    for (; i + 4 <= j; i += 4) {
      const double g0 = c[i], g1 = c[i + 1], g2 = c[i + 2], g3 = c[i + 3];
      yp[i] += g0 * xj;
      yp[i + 1] += g1 * xj;
      yp[i + 2] += g2 * xj;
      yp[i + 3] += g3 * xj;
      a0 += g0 * xp[i];
      a1 += g1 * xp[i + 1];
      a2 += g2 * xp[i + 2];
      a3 += g3 * xp[i + 3];
    }
    for (; i < j; ++i) {
      const double g = c[i];
      yp[i] += g * xj;
      a0 += g * xp[i];
    }
    yp[j] += (a0 + a1) + (a2 + a3);
    c += j;
  }
}

SolveStats solve_radiosity(const std::vector<float>& G, const std::vector<double>& area, const std::vector<double>& rho,
                           const std::vector<double>& E, std::vector<double>& B, RadSolver solver, double tolerance,
                           int max_iterations) {
  const std::size_t n = area.size();
  const ExchangeProduct host = [&G, n](const std::vector<double>& x, std::vector<double>& y) { column_matvec(G, n, x, y); };
  return solve_radiosity(host, G, area, rho, E, B, solver, tolerance, max_iterations);
}

SolveStats solve_radiosity(const ExchangeProduct& product, const std::vector<float>& G, const std::vector<double>& area,
                           const std::vector<double>& rho, const std::vector<double>& E, std::vector<double>& B,
                           RadSolver solver, double tolerance, int max_iterations) {
  const auto t0 = Clock::now();
  const std::size_t n = area.size();
  SolveStats st;
  if (B.size() != n) B.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (rho[i] <= 0) B[i] = 0;
  double bnorm = 0;  // ||rho E||
  for (std::size_t i = 0; i < n; ++i) bnorm += rho[i] * E[i] * rho[i] * E[i];
  bnorm = std::sqrt(bnorm);
  if (!(bnorm > 0)) {
    B.assign(n, 0.0);
    st.milliseconds = ms_since(t0);
    return st;
  }
  std::vector<double> y(n);
  // Residual of the original form, rho E - (I - rho F) B, with F B = (G B) / A.
  auto residual = [&](const std::vector<double>& x, std::vector<double>& r) {
    if (std::all_of(x.begin(), x.end(), [](double v) { return v == 0.0; }))
      y.assign(n, 0.0);
    else
      product(x, y);
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) {
      r[i] = rho[i] > 0 ? rho[i] * (E[i] + y[i] / area[i]) - x[i] : 0.0;
      s += r[i] * r[i];
    }
    return std::sqrt(s) / bnorm;
  };
  std::vector<double> r(n);

  if (solver == RadSolver::conjugate_gradients) {
    // PCG on (A/rho - G) B = A E. Symmetric residual rs = A/rho * r (original residual r),
    // Jacobi preconditioner z = rho/A * rs = r.
    st.relative_residual = residual(B, r);
    std::vector<double> z = r, p = r, q(n);
    std::vector<double> rs(n);
    for (std::size_t i = 0; i < n; ++i) rs[i] = rho[i] > 0 ? area[i] / rho[i] * r[i] : 0.0;
    double rz = 0;
    for (std::size_t i = 0; i < n; ++i) rz += rs[i] * z[i];
    while (st.relative_residual >= tolerance && st.iterations < max_iterations) {
      product(p, y);
      double pq = 0;
      for (std::size_t i = 0; i < n; ++i) {
        q[i] = rho[i] > 0 ? area[i] / rho[i] * p[i] - y[i] : 0.0;
        pq += p[i] * q[i];
      }
      if (!(pq > 0)) break;
      const double alpha = rz / pq;
      double rr = 0, rz_new = 0;
      for (std::size_t i = 0; i < n; ++i) {
        B[i] += alpha * p[i];
        rs[i] -= alpha * q[i];
        z[i] = rho[i] > 0 ? rho[i] / area[i] * rs[i] : 0.0;
        rr += z[i] * z[i];
        rz_new += rs[i] * z[i];
      }
      ++st.iterations;
      st.relative_residual = std::sqrt(rr) / bnorm;
      const double beta = rz_new / rz;
      rz = rz_new;
      for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    }
    // The recurrence's residual drifts from the true one by rounding: report the true one.
    st.relative_residual = residual(B, r);
  } else if (solver == RadSolver::jacobi) {
    st.relative_residual = residual(B, r);
    while (st.relative_residual >= tolerance && st.iterations < max_iterations) {
      for (std::size_t i = 0; i < n; ++i) B[i] += r[i];  // B <- rho (E + F B)
      ++st.iterations;
      st.relative_residual = residual(B, r);
    }
  } else {
    st.relative_residual = residual(B, r);
    while (st.relative_residual >= tolerance && st.iterations < max_iterations) {
      for (std::size_t i = 0; i < n; ++i) {  // G symmetric: row i == column i
        if (rho[i] <= 0) continue;
        const float* row = G.data() + i * n;
        double s = 0;
        for (std::size_t j = 0; j < n; ++j) s += static_cast<double>(row[j]) * B[j];
        B[i] = rho[i] * (E[i] + s / area[i]);
      }
      ++st.iterations;
      st.relative_residual = residual(B, r);
    }
  }
  st.milliseconds = ms_since(t0);
  return st;
}

}  // namespace luxgrid::detail
