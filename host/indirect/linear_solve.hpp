#pragma once
// Linear algebra of the radiosity mode, with no geometry and no device: closure balancing of
// the exchange matrix, the solvers of (I - rho F) B = rho E, and the matrix products they use.
#include <functional>
#include <vector>

namespace luxgrid::detail {

/// Largest |sum_j G_ij / A_i - 1| over the rows.
double max_closure_defect(const std::vector<float>& G, const std::vector<double>& area);

/// Symmetric balancing G_ij <- s_i s_j G_ij so that every row sums to A_i (exact closure of
/// the closed box) while keeping reciprocity. Returns the number of sweeps.
int balance_exchange(std::vector<float>& G, const std::vector<double>& area, double tolerance = 1e-10,
                     int max_sweeps = 100);

struct SolveStats {
  int iterations = 0;
  double relative_residual = 0.0;  ///< ||rho E - (I - rho F) B||_2 / ||rho E||_2
  double milliseconds = 0.0;
};

enum class RadSolver { conjugate_gradients, gauss_seidel, jacobi };

/// Solves (I - rho F) B = rho E with F_ij = G_ij / A_i, until the relative residual is below
/// `tolerance`. Conjugate gradients work on the symmetric positive definite form
/// (A / rho - G) B = A E over the patches with rho > 0 (those with rho = 0 have B = 0), with
/// the Jacobi preconditioner A / rho. `B` is the start value when it has the right size.
SolveStats solve_radiosity(const std::vector<float>& G, const std::vector<double>& area, const std::vector<double>& rho,
                           const std::vector<double>& E, std::vector<double>& B, RadSolver solver = RadSolver::conjugate_gradients,
                           double tolerance = 1e-6, int max_iterations = 1000);

/// y = G x, supplied by the caller (e.g. on the device).
using ExchangeProduct = std::function<void(const std::vector<double>& x, std::vector<double>& y)>;

/// The same with G applied by `product` (Gauss-Seidel still reads the rows of `G`).
SolveStats solve_radiosity(const ExchangeProduct& product, const std::vector<float>& G, const std::vector<double>& area,
                           const std::vector<double>& rho, const std::vector<double>& E, std::vector<double>& B,
                           RadSolver solver, double tolerance, int max_iterations);

/// The upper triangle of a symmetric float matrix, packed by columns (column j holds rows
/// 0..j-1; the diagonal is 0), applied on the host: half the memory traffic of the full matrix.
class PackedSymmetric {
 public:
  PackedSymmetric() = default;
  explicit PackedSymmetric(const std::vector<float>& full, std::size_t n);
  void apply(const std::vector<double>& x, std::vector<double>& y) const;

 private:
  std::size_t n_ = 0;
  std::vector<float> data_;
};

/// y = M x for a column-major (n_out x n_in) float matrix, double accumulation.
void column_matvec(const std::vector<float>& M, std::size_t n_out, const std::vector<double>& x, std::vector<double>& y);

}  // namespace luxgrid::detail
