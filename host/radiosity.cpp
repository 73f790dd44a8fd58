// Radiosity mode: patches, device exchange matrix and gather operator, balancing, solvers,
// and the per-update solve + gather (host/radiosity.hpp, docs/method.md "Radiosity mode").
#include "host/radiosity.hpp"

#include <luxgrid/error.hpp>

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace luxgrid::detail {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Device mirrors of lg_rad_patch / lg_rad_point (kernels/radiosity.cl).
struct DevPatch {
  cl_float4 lo;
  cl_float4 hi;
  cl_int axis;
  cl_float side;
  cl_float area;
  cl_int pad;
};
static_assert(sizeof(DevPatch) == 48, "lg_rad_patch layout");
struct DevPoint {
  cl_float4 position;
  cl_float4 normal;
  cl_int axis;
  cl_int pad0, pad1, pad2;
};
static_assert(sizeof(DevPoint) == 48, "lg_rad_point layout");

cl_float4 f4(const Vec3& v, double w = 0.0) {
  cl_float4 r;
  r.s[0] = static_cast<float>(v[0]);
  r.s[1] = static_cast<float>(v[1]);
  r.s[2] = static_cast<float>(v[2]);
  r.s[3] = static_cast<float>(w);
  return r;
}

std::vector<DevPatch> device_patches(const std::vector<RadPatch>& patches) {
  std::vector<DevPatch> d(patches.size());
  for (std::size_t i = 0; i < patches.size(); ++i) {
    d[i].lo = f4(patches[i].lo);
    d[i].hi = f4(patches[i].hi);
    d[i].axis = patches[i].axis;
    d[i].side = static_cast<float>(patches[i].side);
    d[i].area = static_cast<float>(patches[i].area());
    d[i].pad = 0;
  }
  return d;
}

const std::vector<std::string>& radiosity_program_files() {
  static const std::vector<std::string> files = {"kernels/lg_math.h", "kernels/radiosity.cl"};
  return files;
}

std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

Vec3 at(const FaceGrid& g, double u, double v) {
  return {g.origin[0] + u * g.u_axis[0] + v * g.v_axis[0], g.origin[1] + u * g.u_axis[1] + v * g.v_axis[1],
          g.origin[2] + u * g.u_axis[2] + v * g.v_axis[2]};
}

int normal_axis(const FaceGrid& g) {
  for (int a = 0; a < 3; ++a)
    if (std::fabs(g.normal[static_cast<std::size_t>(a)]) > 0.5) return a;
  return 2;
}

double overlap(double a0, double a1, double b0, double b1) { return std::max(0.0, std::min(a1, b1) - std::max(a0, b0)); }

// 1-D overlaps of the uniform texel cells (n cells of size d) with the patch cuts.
template <class Overlap>
std::vector<Overlap> overlaps(int n, double d, const std::vector<double>& cuts) {
  std::vector<Overlap> out;
  std::size_t k = 0;
  for (int t = 0; t < n; ++t) {
    const double a = t * d, b = (t + 1 == n) ? cuts.back() : (t + 1) * d;
    while (k + 2 < cuts.size() && cuts[k + 1] <= a) ++k;
    for (std::size_t p = k; p + 1 < cuts.size() && cuts[p] < b; ++p) {
      const double len = overlap(a, b, cuts[p], cuts[p + 1]);
      if (len > 0) out.push_back({t, static_cast<int>(p), len});
    }
  }
  return out;
}

// Solves the small dense system M s = r in place (partial pivoting); false if singular.
bool solve_small(std::vector<std::vector<double>> M, std::vector<double>& r) {
  const std::size_t n = r.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t piv = c;
    for (std::size_t i = c + 1; i < n; ++i)
      if (std::fabs(M[i][c]) > std::fabs(M[piv][c])) piv = i;
    if (!(std::fabs(M[piv][c]) > 0)) return false;
    std::swap(M[c], M[piv]);
    std::swap(r[c], r[piv]);
    for (std::size_t i = c + 1; i < n; ++i) {
      const double f = M[i][c] / M[c][c];
      for (std::size_t k = c; k < n; ++k) M[i][k] -= f * M[c][k];
      r[i] -= f * r[c];
    }
  }
  for (std::size_t c = n; c-- > 0;) {
    for (std::size_t k = c + 1; k < n; ++k) r[c] -= M[c][k] * r[k];
    r[c] /= M[c][c];
  }
  return true;
}

}  // namespace

double RadPatch::area() const {
  double a = 1.0;
  for (int k = 0; k < 3; ++k)
    if (k != axis) a *= hi[static_cast<std::size_t>(k)] - lo[static_cast<std::size_t>(k)];
  return a;
}

AxisRect RadPatch::rect() const {
  const auto u = static_cast<std::size_t>((axis + 1) % 3), v = static_cast<std::size_t>((axis + 2) % 3);
  return {axis, coord(), {lo[u], hi[u]}, {lo[v], hi[v]}};
}

std::vector<double> rule_cuts(double lo, double hi, double size) {
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / size - 1e-6)));
  std::vector<double> c(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) c[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / n;
  c.back() = hi;
  return c;
}

long long requested_patch_count(const Room& room, double wp, double lum, double patch_size) {
  if (!(patch_size > 0)) return std::numeric_limits<long long>::max();
  auto cells = [&](double extent) {
    const double n = std::ceil(extent / patch_size - 1e-6);
    return std::max(1.0, std::min(n, 1e15));
  };
  double rows = 0;  // wall rows: each band cut on its own
  const double planes[4] = {0.0, wp, lum, room.height};
  for (int k = 0; k < 3; ++k)
    if (planes[k + 1] > planes[k]) rows += cells(planes[k + 1] - planes[k]);
  const double total = 2 * cells(room.length) * cells(room.width) + 2 * rows * (cells(room.length) + cells(room.width));
  return total >= 9e18 ? std::numeric_limits<long long>::max() : static_cast<long long>(total);
}

PatchModel make_room_patches(const std::array<FaceGrid, k_face_count>& grids, const Room& room, double wp, double lum,
                             double patch_size) {
  if (!(patch_size > 0)) throw InputError("patch_size must be > 0");
  PatchModel m;
  for (std::size_t f = 0; f < 6; ++f) {
    const FaceGrid& g = grids[f];
    const double a = g.du * g.nu, b = g.dv * g.nv;
    FacePatchCuts& c = m.faces[f];
    c.first = static_cast<int>(m.patches.size());
    c.u = rule_cuts(0.0, a, patch_size);
    if (is_wall(g.face)) {
      // Rows cut separately in each band: [0, wp], [wp, lum], [lum, H].
      const double planes[4] = {0.0, wp, lum, room.height};
      c.v = {0.0};
      for (int k = 0; k < 3; ++k) {
        if (!(planes[k + 1] > planes[k])) continue;
        const auto part = rule_cuts(planes[k], planes[k + 1], patch_size);
        c.v.insert(c.v.end(), part.begin() + 1, part.end());
      }
    } else {
      c.v = rule_cuts(0.0, b, patch_size);
    }
    const int axis = normal_axis(g);
    for (int iv = 0; iv < c.nv(); ++iv) {
      for (int iu = 0; iu < c.nu(); ++iu) {
        RadPatch p;
        p.face = static_cast<int>(f);
        p.axis = axis;
        p.side = g.normal[static_cast<std::size_t>(axis)] > 0 ? 1.0 : -1.0;
        const Vec3 c0 = at(g, c.u[static_cast<std::size_t>(iu)], c.v[static_cast<std::size_t>(iv)]);
        const Vec3 c1 = at(g, c.u[static_cast<std::size_t>(iu) + 1], c.v[static_cast<std::size_t>(iv) + 1]);
        for (std::size_t k = 0; k < 3; ++k) {
          p.lo[k] = std::min(c0[k], c1[k]);
          p.hi[k] = std::max(c0[k], c1[k]);
        }
        p.lo[static_cast<std::size_t>(axis)] = p.hi[static_cast<std::size_t>(axis)] = g.origin[static_cast<std::size_t>(axis)];
        p.iu = iu;
        p.iv = iv;
        if (g.face == Face::floor) {
          p.band = RadBand::floor;
        } else if (g.face == Face::ceiling) {
          p.band = RadBand::ceiling;
        } else {
          const double zc = 0.5 * (p.lo[2] + p.hi[2]);
          p.band = zc > lum ? RadBand::frieze : (zc > wp ? RadBand::walls : RadBand::lower_walls);
        }
        m.patches.push_back(p);
      }
    }
  }
  return m;
}

double exact_exchange(const RadPatch& p, const RadPatch& q) {
  const auto pa = static_cast<std::size_t>(p.axis), qa = static_cast<std::size_t>(q.axis);
  const double pm = 0.5 * (p.lo[qa] + p.hi[qa]), qm = 0.5 * (q.lo[pa] + q.hi[pa]);
  if (!(q.side * (pm - q.coord()) > 0) || !(p.side * (qm - p.coord()) > 0)) return 0.0;
  const AxisRect rp = p.rect(), rq = q.rect();
  if (pa == qa) return p.area() * parallel_rectangles_ff(rp.u, rp.v, rq.u, rq.v, q.coord() - p.coord());
  const std::size_t ca = 3 - pa - qa;
  const double a0 = std::fabs(p.lo[qa] - q.coord()), a1 = std::fabs(p.hi[qa] - q.coord());
  const double b0 = std::fabs(q.lo[pa] - p.coord()), b1 = std::fabs(q.hi[pa] - p.coord());
  if ((p.lo[qa] - q.coord()) * (p.hi[qa] - q.coord()) < 0 || (q.lo[pa] - p.coord()) * (q.hi[pa] - p.coord()) < 0)
    throw std::invalid_argument("exact_exchange: a patch straddles the other's plane");
  return p.area() * perpendicular_rectangles_ff({p.lo[ca], p.hi[ca]}, {std::min(a0, a1), std::max(a0, a1)},
                                                {q.lo[ca], q.hi[ca]}, {std::min(b0, b1), std::max(b0, b1)});
}

std::vector<float> device_exchange_matrix(ClRuntime& runtime, const std::vector<RadPatch>& patches, double* milliseconds) {
  const auto t0 = Clock::now();
  const std::size_t n = patches.size();
  std::vector<float> G(n * n, 0.0f);
  if (n == 0) return G;
  try {
    cl::Program program = runtime.build_program(radiosity_program_files(), "-cl-std=CL1.2");
    cl::Kernel kernel(program, "lg_rad_exchange");
    auto dev = device_patches(patches);
    cl::Buffer pbuf(runtime.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, dev.size() * sizeof(DevPatch), dev.data());
    cl::Buffer gbuf(runtime.context(), CL_MEM_WRITE_ONLY, G.size() * sizeof(float));
    kernel.setArg(0, pbuf);
    kernel.setArg(1, static_cast<cl_int>(n));
    kernel.setArg(2, gbuf);
    const std::size_t gs = round_up(n, 16);
    runtime.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(gs, gs), cl::NDRange(16, 1));
    runtime.queue().enqueueReadBuffer(gbuf, CL_TRUE, 0, G.size() * sizeof(float), G.data());
  } catch (const cl::Error& e) {
    rethrow_cl_error(e, runtime.display_name(), "radiosity exchange matrix");
  }
  if (milliseconds) *milliseconds = ms_since(t0);
  return G;
}

std::vector<float> device_gather_operator(ClRuntime& runtime, const std::vector<GatherPoint>& points,
                                          const std::vector<RadPatch>& patches, double* milliseconds) {
  const auto t0 = Clock::now();
  const std::size_t np = points.size(), nq = patches.size();
  std::vector<float> KT(np * nq, 0.0f);
  if (np == 0 || nq == 0) return KT;
  try {
    cl::Program program = runtime.build_program(radiosity_program_files(), "-cl-std=CL1.2");
    cl::Kernel kernel(program, "lg_rad_gather_operator");
    std::vector<DevPoint> dp(np);
    for (std::size_t i = 0; i < np; ++i) {
      dp[i].position = f4(points[i].position, points[i].plane_coord);
      dp[i].normal = f4(points[i].normal);
      dp[i].axis = points[i].plane_axis;
      dp[i].pad0 = dp[i].pad1 = dp[i].pad2 = 0;
    }
    auto dq = device_patches(patches);
    cl::Buffer pbuf(runtime.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, dp.size() * sizeof(DevPoint), dp.data());
    cl::Buffer qbuf(runtime.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, dq.size() * sizeof(DevPatch), dq.data());
    cl::Buffer kbuf(runtime.context(), CL_MEM_WRITE_ONLY, KT.size() * sizeof(float));
    kernel.setArg(0, pbuf);
    kernel.setArg(1, static_cast<cl_int>(np));
    kernel.setArg(2, qbuf);
    kernel.setArg(3, static_cast<cl_int>(nq));
    kernel.setArg(4, kbuf);
    runtime.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(round_up(np, 16), nq), cl::NDRange(16, 1));
    runtime.queue().enqueueReadBuffer(kbuf, CL_TRUE, 0, KT.size() * sizeof(float), KT.data());
  } catch (const cl::Error& e) {
    rethrow_cl_error(e, runtime.display_name(), "radiosity gather operator");
  }
  if (milliseconds) *milliseconds = ms_since(t0);
  return KT;
}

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

// ---------------------------------------------------------------------------------------------

RadiositySolver::RadiositySolver(ClRuntime& runtime, const std::array<FaceGrid, k_face_count>& grids, const Room& room,
                                 double wp, double lum, double patch_size, const RadiosityReflectances& refl,
                                 const std::vector<Sensor>& sensors)
    : grids_(grids), workplane_height_(wp), luminaire_plane_height_(lum), height_(room.height) {
  const auto t0 = Clock::now();
  model_ = make_room_patches(grids, room, wp, lum, patch_size);
  const auto& P = model_.patches;
  const std::size_t n = P.size();
  area_.resize(n);
  rho_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    area_[i] = P[i].area();
    switch (P[i].band) {
      case RadBand::floor: rho_[i] = refl.floor; break;
      case RadBand::ceiling: rho_[i] = refl.ceiling; break;
      case RadBand::frieze: rho_[i] = refl.frieze; break;
      case RadBand::walls:
      case RadBand::lower_walls: rho_[i] = refl.walls; break;
    }
  }

  // Exchange matrix on the device, then exact closure by symmetric balancing.
  G_ = device_exchange_matrix(runtime, P, &exchange_ms_);
  raw_closure_defect_ = max_closure_defect(G_, area_);
  balance_exchange(G_, area_);

  // Gather nodes per face: the patch centres plus one node just inside each border (never on
  // the edge: a point on an edge sees the adjacent face edge-on). The working plane uses the
  // floor's cuts.
  std::vector<GatherPoint> points;
  for (std::size_t f = 0; f < k_face_count; ++f) {
    const FaceGrid& g = grids[f];
    const FacePatchCuts& cuts = model_.faces[f == 6 ? 0 : f];
    FaceTables& t = tables_[f];
    auto nodes = [](const std::vector<double>& c) {
      double min_size = c.back() - c.front();
      for (std::size_t k = 0; k + 1 < c.size(); ++k) min_size = std::min(min_size, c[k + 1] - c[k]);
      const double eps = std::min(1e-3, 0.01 * min_size);
      std::vector<double> x = {c.front() + eps};
      for (std::size_t k = 0; k + 1 < c.size(); ++k) x.push_back(0.5 * (c[k] + c[k + 1]));
      x.push_back(c.back() - eps);
      return x;
    };
    const auto nu = nodes(cuts.u), nv = nodes(cuts.v);
    t.first_node = points.size();
    t.nodes_u = static_cast<int>(nu.size());
    t.nodes_v = static_cast<int>(nv.size());
    const int axis = normal_axis(g);
    for (double v : nv)
      for (double u : nu) points.push_back({at(g, u, v), g.normal, axis, g.origin[static_cast<std::size_t>(axis)]});
    auto interp = [](int n, double d, const std::vector<double>& x) {
      Axis1D a;
      for (int i = 0; i < n; ++i) {
        const double s = (i + 0.5) * d;
        std::size_t k = 0;
        while (k + 2 < x.size() && x[k + 1] <= s) ++k;
        const double w = std::clamp((s - x[k]) / (x[k + 1] - x[k]), 0.0, 1.0);  // flat beyond the end nodes
        a.node.push_back(static_cast<int>(k));
        a.weight.push_back(w);
      }
      return a;
    };
    t.iu = interp(g.nu, g.du, nu);
    t.iv = interp(g.nv, g.dv, nv);
    if (f < 6) {
      t.ou = overlaps<Overlap>(g.nu, g.du, cuts.u);
      t.ov = overlaps<Overlap>(g.nv, g.dv, cuts.v);
    }
    if (is_wall(g.face)) {
      const double planes[4] = {0.0, wp, lum, room.height};
      for (int b = 0; b < 3; ++b) {
        t.band_fraction[static_cast<std::size_t>(b)].resize(static_cast<std::size_t>(g.nv));
        for (int iv = 0; iv < g.nv; ++iv)
          t.band_fraction[static_cast<std::size_t>(b)][static_cast<std::size_t>(iv)] =
              overlap(iv * g.dv, (iv + 1) * g.dv, planes[b], planes[b + 1]) / g.dv;
      }
    }
  }
  std::size_t first_texel = 0;
  for (std::size_t f = 0; f < k_face_count; ++f) {
    tables_[f].first_texel = first_texel;
    first_texel += grids[f].texel_count();
  }
  points_ = points.size();
  KT_ = device_gather_operator(runtime, points, P, &gather_operator_ms_);
  G_packed_ = PackedSymmetric(G_, n);

  // Exact flux factors from each patch to the working plane (only patches above it see it).
  RadPatch wpp;
  wpp.face = -1;
  wpp.axis = 2;
  wpp.side = 1.0;
  wpp.lo = {0.0, 0.0, wp};
  wpp.hi = {room.length, room.width, wp};
  workplane_weight_.assign(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    if (P[j].lo[2] >= wp && !(P[j].axis == 2 && P[j].coord() == wp)) workplane_weight_[j] = exact_exchange(P[j], wpp);
  }

  // Sensors: gathered at their own position and normal from every patch in front of them.
  for (const Sensor& s : sensors) {
    std::vector<double> row(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      if (std::fabs(s.position[static_cast<std::size_t>(P[j].axis)] - P[j].coord()) < 1e-9) continue;  // its own plane
      row[j] = point_to_rectangle_ff(s.position, s.normal, P[j].rect());
    }
    sensor_rows_.push_back(std::move(row));
  }
  precompute_ms_ = ms_since(t0);
}

void RadiositySolver::run(const std::vector<float>& direct_lux, RadiosityRun& out, RadSolver solver) const {
  const auto& P = model_.patches;
  const std::size_t n = P.size();
  const auto t0 = Clock::now();

  // Patch direct irradiance: area mean of the texel cells over the patch (exact flux split).
  out.patch_direct_lux.assign(n, 0.0);
  for (std::size_t f = 0; f < 6; ++f) {
    const FaceTables& t = tables_[f];
    const FaceGrid& g = grids_[f];
    const FacePatchCuts& c = model_.faces[f];
    for (const Overlap& ov : t.ov) {
      for (const Overlap& ou : t.ou) {
        const std::size_t texel = t.first_texel + static_cast<std::size_t>(ov.texel) * static_cast<std::size_t>(g.nu) +
                                  static_cast<std::size_t>(ou.texel);
        const std::size_t patch = static_cast<std::size_t>(c.first + ov.patch * c.nu() + ou.patch);
        out.patch_direct_lux[patch] += static_cast<double>(direct_lux[texel]) * ou.length * ov.length;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) out.patch_direct_lux[i] /= area_[i];

  std::vector<double> GB;  // the product of the last residual evaluation: G B for the final B
  const ExchangeProduct product = [this, &GB](const std::vector<double>& x, std::vector<double>& y) {
    G_packed_.apply(x, y);
    GB = y;
  };
  out.patch_radiosity.clear();  // cold start: each update is solved from B = 0
  out.solve = solve_radiosity(product, G_, area_, rho_, out.patch_direct_lux, out.patch_radiosity, solver, 1e-6, 1000);

  const auto t1 = Clock::now();
  const bool zero = std::all_of(out.patch_radiosity.begin(), out.patch_radiosity.end(), [](double v) { return v == 0.0; });
  if (GB.size() != n || zero) G_packed_.apply(out.patch_radiosity, GB);
  out.patch_irradiance_lux.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.patch_irradiance_lux[i] = GB[i] / area_[i];
  std::vector<double> H;
  column_matvec(KT_, points_, out.patch_radiosity, H);
  out.workplane_indirect_flux_lm = 0;
  for (std::size_t j = 0; j < n; ++j) out.workplane_indirect_flux_lm += workplane_weight_[j] * out.patch_radiosity[j];

  out.indirect_lux.assign(tables_[6].first_texel + grids_[6].texel_count(), 0.0f);
  std::vector<double> field;
  for (std::size_t f = 0; f < k_face_count; ++f) {
    const FaceTables& t = tables_[f];
    const FaceGrid& g = grids_[f];
    field.resize(g.texel_count());
    for (int iv = 0; iv < g.nv; ++iv) {
      const std::size_t kv = static_cast<std::size_t>(t.iv.node[static_cast<std::size_t>(iv)]);
      const double wv = t.iv.weight[static_cast<std::size_t>(iv)];
      const double* row0 = H.data() + t.first_node + kv * static_cast<std::size_t>(t.nodes_u);
      const double* row1 = row0 + t.nodes_u;
      for (int iu = 0; iu < g.nu; ++iu) {
        const std::size_t ku = static_cast<std::size_t>(t.iu.node[static_cast<std::size_t>(iu)]);
        const double wu = t.iu.weight[static_cast<std::size_t>(iu)];
        const double a = row0[ku] + wu * (row0[ku + 1] - row0[ku]);
        const double b = row1[ku] + wu * (row1[ku + 1] - row1[ku]);
        field[static_cast<std::size_t>(iv) * static_cast<std::size_t>(g.nu) + static_cast<std::size_t>(iu)] = a + wv * (b - a);
      }
    }
    // Energy: rescale so that the texel integral of each band equals the patch-level flux
    // (straddling wall texels split by area, as the contract's band figures).
    const double cell = g.cell_area_m2();
    std::vector<double> row_factor(static_cast<std::size_t>(g.nv), 1.0);
    if (is_wall(g.face)) {
      std::vector<double> target(3, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        if (P[i].face != static_cast<int>(f)) continue;
        const int b = P[i].band == RadBand::lower_walls ? 0 : (P[i].band == RadBand::walls ? 1 : 2);
        target[static_cast<std::size_t>(b)] += GB[i];
      }
      std::vector<double> row_sum(static_cast<std::size_t>(g.nv), 0.0);
      for (std::size_t k = 0; k < field.size(); ++k) row_sum[k / static_cast<std::size_t>(g.nu)] += field[k] * cell;
      std::vector<int> active;
      for (int b = 0; b < 3; ++b) {
        double band_integral = 0;
        for (int iv = 0; iv < g.nv; ++iv)
          band_integral += row_sum[static_cast<std::size_t>(iv)] * t.band_fraction[static_cast<std::size_t>(b)][static_cast<std::size_t>(iv)];
        if (band_integral > 0) active.push_back(b);
      }
      std::vector<std::vector<double>> M(active.size(), std::vector<double>(active.size(), 0.0));
      std::vector<double> s(active.size());
      for (std::size_t x = 0; x < active.size(); ++x) {
        s[x] = target[static_cast<std::size_t>(active[x])];
        for (std::size_t y = 0; y < active.size(); ++y)
          for (int iv = 0; iv < g.nv; ++iv)
            M[x][y] += row_sum[static_cast<std::size_t>(iv)] *
                       t.band_fraction[static_cast<std::size_t>(active[x])][static_cast<std::size_t>(iv)] *
                       t.band_fraction[static_cast<std::size_t>(active[y])][static_cast<std::size_t>(iv)];
      }
      bool ok = solve_small(M, s);
      for (double v : s) ok = ok && v > 0.5 && v < 2.0;
      if (ok) {
        for (int iv = 0; iv < g.nv; ++iv) {
          double fct = 0;
          for (std::size_t x = 0; x < active.size(); ++x)
            fct += s[x] * t.band_fraction[static_cast<std::size_t>(active[x])][static_cast<std::size_t>(iv)];
          row_factor[static_cast<std::size_t>(iv)] = fct;
        }
      } else {  // degenerate bands: one factor for the face
        double total = 0, integral = 0;
        for (double v : target) total += v;
        for (double v : row_sum) integral += v;
        std::fill(row_factor.begin(), row_factor.end(), integral > 0 ? total / integral : 0.0);
      }
    } else {
      double target = 0;
      if (f == 6) {
        target = out.workplane_indirect_flux_lm;
      } else {
        for (std::size_t i = 0; i < n; ++i)
          if (P[i].face == static_cast<int>(f)) target += GB[i];
      }
      double integral = 0;
      for (double v : field) integral += v * cell;
      std::fill(row_factor.begin(), row_factor.end(), integral > 0 ? target / integral : 0.0);
    }
    for (std::size_t k = 0; k < field.size(); ++k)
      out.indirect_lux[t.first_texel + k] = static_cast<float>(field[k] * row_factor[k / static_cast<std::size_t>(g.nu)]);
  }

  out.sensor_indirect_lux.assign(sensor_rows_.size(), 0.0);
  for (std::size_t s = 0; s < sensor_rows_.size(); ++s)
    for (std::size_t j = 0; j < n; ++j) out.sensor_indirect_lux[s] += sensor_rows_[s][j] * out.patch_radiosity[j];
  out.gather_ms = ms_since(t0) - out.solve.milliseconds;  // everything but the solve
  (void)t1;
}

}  // namespace luxgrid::detail
