// The hierarchical exchange of the radiosity mode (host/indirect/hierarchical.hpp).
#include "host/indirect/hierarchical.hpp"

#include <luxgrid/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>

#include "host/cl/device_types.hpp"
#include "host/direct/occlusion_device.hpp"
#include "host/indirect/radiosity.hpp"
#include "host/scene/vec3.hpp"

namespace luxgrid::detail {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

constexpr double k_pi = 3.14159265358979323846;
// A node lies behind a plane when none of its corners is more than this (m) in front of it.
constexpr double k_plane_eps_m = 1e-5;
// A node seen in part is split when its F exceeds this many times the oracle's bound.
constexpr double k_visibility_split = 4.0;
// Links evaluated per device launch: bounds the device buffers whatever the link count.
constexpr std::size_t k_links_per_launch = 1u << 21;

lg_float4 f4(const Vec3& v, double w = 0.0) { return to_float4(v[0], v[1], v[2], w); }

}  // namespace

int HierarchicalRadiosity::build_face(std::size_t face, const std::vector<int>& blocks, int nbu, int nbv, int c0, int c1,
                                      int r0, int r1, int parent) {
  if (c1 - c0 == 1 && r1 - r0 == 1) {
    const int m = blocks[static_cast<std::size_t>(r0) * static_cast<std::size_t>(nbu) + static_cast<std::size_t>(c0)];
    if (m < 0) return -1;
    Node n;
    n.parent = parent;
    n.patch = m;
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back(n);
    finish_node(index, face);
    return index;
  }
  // Split the longer side in metres (both when they are within 1.5 of each other), so that
  // nodes stay about square on a 30 m wall 3 m high.
  const SceneFace& f = layout_.faces[face];
  const double pu = f.size_u / nbu, pv = f.size_v / nbv;
  const double eu = (c1 - c0) * pu, ev = (r1 - r0) * pv;
  const bool su = c1 - c0 > 1 && (eu * 1.5 >= ev || r1 - r0 == 1);
  const bool sv = r1 - r0 > 1 && (ev * 1.5 >= eu || c1 - c0 == 1);
  const int cm = su ? (c0 + c1) / 2 : c1, rm = sv ? (r0 + r1) / 2 : r1;
  const int ranges[4][4] = {{c0, cm, r0, rm}, {cm, c1, r0, rm}, {c0, cm, rm, r1}, {cm, c1, rm, r1}};
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  nodes_.back().parent = parent;
  int k = 0;
  for (const auto& q : ranges) {
    if (q[0] >= q[1] || q[2] >= q[3]) continue;
    const int c = build_face(face, blocks, nbu, nbv, q[0], q[1], q[2], q[3], index);
    if (c >= 0) nodes_[static_cast<std::size_t>(index)].child[k++] = c;
  }
  if (k == 0) {
    nodes_.pop_back();  // nothing below was added either
    return -1;
  }
  finish_node(index, face);
  return index;
}

void HierarchicalRadiosity::finish_node(int index, std::size_t face) {
  Node& n = nodes_[static_cast<std::size_t>(index)];
  const SceneFace& f = layout_.faces[face];
  n.normal = f.normal;
  if (n.patch >= 0) {
    const AnyPatch& p = layout_.patches[static_cast<std::size_t>(n.patch)];
    n.tu0 = p.iu0, n.tu1 = p.iu1, n.tv0 = p.iv0, n.tv1 = p.iv1;
    n.area = p.area;
    n.centre = p.centre;
  } else {
    n.tu0 = n.tv0 = 1 << 30;
    n.tu1 = n.tv1 = -1;
    Vec3 c{0, 0, 0};
    for (int k : n.child) {
      if (k < 0) continue;
      const Node& m = nodes_[static_cast<std::size_t>(k)];
      n.tu0 = std::min(n.tu0, m.tu0), n.tu1 = std::max(n.tu1, m.tu1);
      n.tv0 = std::min(n.tv0, m.tv0), n.tv1 = std::max(n.tv1, m.tv1);
      n.area += m.area;
      c = add(c, scale(m.centre, m.area));
    }
    n.centre = scale(c, 1.0 / n.area);
  }
  n.corner = f.point(n.tu0 * f.du, n.tv0 * f.dv);
  n.u = scale(f.u_axis, (n.tu1 - n.tu0) * f.du);
  n.v = scale(f.v_axis, (n.tv1 - n.tv0) * f.dv);
  n.size = std::sqrt(dot(n.u, n.u) + dot(n.v, n.v));
  const double rect = norm(n.u) * norm(n.v);
  n.fill = rect > 0 ? std::min(1.0, n.area / rect) : 1.0;
}

// The extent of a node's corners along a plane's normal: [lo, hi] of n . (x - o).
static void plane_extent(const Vec3& origin, const Vec3& normal, const Vec3& corner, const Vec3& u, const Vec3& v, double& lo,
                         double& hi) {
  const double d0 = dot(normal, sub(corner, origin));
  lo = hi = d0;
  const double du = dot(normal, u), dv = dot(normal, v);
  for (const double d : {d0 + du, d0 + dv, d0 + du + dv}) {
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
}

void HierarchicalRadiosity::refine(int r, int s, std::vector<std::int32_t>& out, long long& budget) const {
  const Node& R = nodes_[static_cast<std::size_t>(r)];
  const Node& S = nodes_[static_cast<std::size_t>(s)];
  // S in front of R's plane (a cylinder has none), and R in front of S's.
  double lo_s = 0, hi_s = 0, lo_r = 0, hi_r = 0;
  if (!R.cylinder) {
    plane_extent(R.size > 0 ? R.corner : R.centre, R.normal, S.corner, S.u, S.v, lo_s, hi_s);
    if (hi_s <= k_plane_eps_m) return;
  }
  if (R.size > 0) {
    plane_extent(S.corner, S.normal, R.corner, R.u, R.v, lo_r, hi_r);
  } else {
    lo_r = hi_r = dot(S.normal, sub(R.centre, S.corner));
  }
  if (hi_r <= k_plane_eps_m) return;
  if (!S.leaf()) {
    const Vec3 d = sub(S.centre, R.centre);
    const double dist = norm(d);
    const bool straddle = (!R.cylinder && lo_s < -k_plane_eps_m) || lo_r < -k_plane_eps_m;
    bool split = straddle || dist < 1.0 * (R.size + S.size);
    double F = 0.0;
    if (!split) {
      // F from the centres, with cosines floored so that a grazing centre line does not hide
      // a large node; the error estimate is its first-order variation across the node.
      const double cos_r = R.cylinder ? 0.5 : std::max(0.1, dot(R.normal, d) / dist);
      const double cos_s = std::max(0.1, -dot(S.normal, d) / dist);
      F = S.area * cos_r * cos_s / (k_pi * dist * dist);
      split = F * S.size / dist > epsilon_;
    }
    if (!split && !occluders_->empty()) {
      // A node hidden all through adds no link. One seen in part (the floor beside a desk's
      // shadow) keeps its link, whose visible fraction the device estimates from four rays,
      // unless it matters: then it is split until each part is seen all or nothing.
      int seen = 0;
      const double g[2] = {0.25, 0.75};
      for (int k = 0; k < 4; ++k) {
        const Vec3 y = add(S.corner, add(scale(S.u, g[k & 1]), scale(S.v, g[k >> 1])));
        if (!occluders_->blocked(R.centre, y)) ++seen;
      }
      if (seen == 0) return;
      split = seen < 4 && F > k_visibility_split * epsilon_;
    }
    if (split) {
      for (int c : S.child)
        if (c >= 0) refine(r, c, out, budget);
      return;
    }
  }
  out.push_back(s);
  if (--budget < 0) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "/radiosity_tolerance: the hierarchical exchange needs more than %lld links at this tolerance "
                  "and patch size (8 bytes each); use a larger radiosity_tolerance or patch_size",
                  link_budget_);
    throw InputError(buf);
  }
}

HierarchicalRadiosity::HierarchicalRadiosity(ClRuntime& runtime, const Scene& scene, const std::vector<SceneFace>& faces,
                                             const std::vector<std::vector<CellPart>>& parts, const Occluders& occluders,
                                             const std::vector<Sensor>* points, double tolerance, long long link_budget)
    : link_budget_(link_budget), tolerance_(tolerance), layout_(make_any_patch_layout(scene, faces, parts, occluders, points ? *points : scene.sensors)) {
  const auto t0 = Clock::now();
  epsilon_ = k_link_error_per_tolerance * tolerance;
  occluders_ = &occluders;

  // The sources: a quadtree per face of the enclosure.
  std::vector<std::vector<int>> of_face(layout_.faces.size());
  for (std::size_t j = 0; j < layout_.patches.size(); ++j)
    of_face[static_cast<std::size_t>(layout_.patches[j].face)].push_back(static_cast<int>(j));
  std::vector<int> roots;
  for (std::size_t f = 0; f < layout_.faces.size(); ++f) {
    if (of_face[f].empty()) continue;  // the working plane, or a face with no patch
    int nbu = 0, nbv = 0;
    for (int j : of_face[f]) {
      const AnyPatch& p = layout_.patches[static_cast<std::size_t>(j)];
      nbu = std::max(nbu, p.bu + 1), nbv = std::max(nbv, p.bv + 1);
    }
    std::vector<int> blocks(static_cast<std::size_t>(nbu) * static_cast<std::size_t>(nbv), -1);
    for (int j : of_face[f]) {
      const AnyPatch& p = layout_.patches[static_cast<std::size_t>(j)];
      blocks[static_cast<std::size_t>(p.bv) * static_cast<std::size_t>(nbu) + static_cast<std::size_t>(p.bu)] = j;
    }
    const int root = build_face(f, blocks, nbu, nbv, 0, nbu, 0, nbv, -1);
    if (root >= 0) roots.push_back(root);
  }
  source_nodes_ = nodes_.size();
  // The receivers: every patch (its leaf), then every point (working plane, sensors).
  receiver_node_.assign(layout_.patches.size(), -1);
  for (std::size_t i = 0; i < source_nodes_; ++i)
    if (nodes_[i].patch >= 0) receiver_node_[static_cast<std::size_t>(nodes_[i].patch)] = static_cast<int>(i);
  for (std::size_t k = 0; k < layout_.positions.size(); ++k) {
    Node n;
    const lg_float4& p = layout_.positions[k];
    const lg_float4& q = layout_.normals[k];
    n.centre = n.corner = {p.s[0], p.s[1], p.s[2]};
    n.normal = {q.s[0], q.s[1], q.s[2]};
    n.cylinder = q.s[3] == static_cast<float>(LG_SENSOR_CYLINDRICAL);
    receiver_node_.push_back(static_cast<int>(nodes_.size()));
    nodes_.push_back(n);
  }

  // Links: each receiver from every face's tree, on two threads over halves of the receivers
  // (each keeps its rows in order, so the rows concatenate).
  const std::size_t n_recv = receiver_node_.size();
  std::vector<std::int32_t> rows[2];
  std::vector<std::size_t> counts[2];
  long long budget[2] = {link_budget_ / 2, link_budget_ - link_budget_ / 2};
  const std::size_t half = n_recv / 2;
  std::exception_ptr failure[2];
  const auto link_range = [&](int t, std::size_t first, std::size_t last) {
    try {
      for (std::size_t i = first; i < last; ++i) {
        const std::size_t before = rows[t].size();
        for (int s : roots) refine(receiver_node_[i], s, rows[t], budget[t]);
        counts[t].push_back(rows[t].size() - before);
      }
    } catch (...) {
      failure[t] = std::current_exception();
    }
  };
  {
    std::thread other(link_range, 1, half, n_recv);
    link_range(0, 0, half);
    other.join();
  }
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
  occluders_ = nullptr;
  start_.assign(n_recv + 1, 0);
  {
    std::size_t i = 0;
    for (int t = 0; t < 2; ++t)
      for (std::size_t c : counts[t]) {
        start_[i + 1] = start_[i] + c;
        ++i;
      }
  }
  src_ = std::move(rows[0]);
  src_.insert(src_.end(), rows[1].begin(), rows[1].end());
  std::vector<std::int32_t>().swap(rows[1]);

  // Their form factors on the device, in launches of bounded size.
  const std::size_t n_links = src_.size();
  coef_.assign(n_links, 0.0f);
  if (n_links > 0) {
    std::vector<lg_any_patch> device(nodes_.size());
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const Node& n = nodes_[i];
      device[i].corner = f4(n.corner, n.area);
      device[i].u = f4(n.u);
      device[i].v = f4(n.v, n.fill);
      device[i].normal = f4(n.normal, n.cylinder ? LG_SENSOR_CYLINDRICAL : 0);
    }
    try {
      cl::Program program = runtime.build_program(any_radiosity_program_files(), "-cl-std=CL1.2 -DLG_VISIBILITY");
      const DeviceOccluders occ(runtime, occluders);
      cl::Context& ctx = runtime.context();
      cl::Buffer nbuf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, device.size() * sizeof(lg_any_patch), device.data());
      const std::size_t chunk = std::min(n_links, k_links_per_launch);
      cl::Buffer lbuf(ctx, CL_MEM_READ_ONLY, chunk * 2 * sizeof(cl_int));
      cl::Buffer fbuf(ctx, CL_MEM_WRITE_ONLY, chunk * sizeof(float));
      cl::Kernel kernel(program, "lg_hr_links");
      kernel.setArg(0, nbuf);
      kernel.setArg(1, lbuf);
      occ.bind(kernel, 3);
      kernel.setArg(8, fbuf);
      std::vector<cl_int> pairs(2 * chunk);
      std::size_t row = 0;
      for (std::size_t first = 0; first < n_links; first += chunk) {
        const std::size_t count = std::min(chunk, n_links - first);
        for (std::size_t k = 0; k < count; ++k) {
          while (start_[row + 1] <= first + k) ++row;
          pairs[2 * k] = receiver_node_[row];
          pairs[2 * k + 1] = src_[first + k];
        }
        runtime.queue().enqueueWriteBuffer(lbuf, CL_TRUE, 0, count * 2 * sizeof(cl_int), pairs.data());
        kernel.setArg(2, static_cast<cl_int>(count));
        runtime.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange((count + 63) / 64 * 64), cl::NDRange(64));
        runtime.queue().enqueueReadBuffer(fbuf, CL_TRUE, 0, count * sizeof(float), coef_.data() + first);
      }
    } catch (const cl::Error& e) {
      rethrow_cl_error(e, runtime.display_name(), "hierarchical radiosity links");
    }
  }

  // Closure: the share of each leaf's emitted flux that the links of the leaf and of its
  // ancestors carry to the enclosure's patches, c = sum over the chain of sum_r A_r F_rs / A_s.
  std::vector<double> c(source_nodes_, 0.0);
  for (std::size_t r = 0; r < layout_.patches.size(); ++r)
    for (std::size_t k = start_[r]; k < start_[r + 1]; ++k) {
      const auto s = static_cast<std::size_t>(src_[k]);
      c[s] += static_cast<double>(coef_[k]) * layout_.patches[r].area / nodes_[s].area;
    }
  for (std::size_t i = 0; i < source_nodes_; ++i)
    if (nodes_[i].parent >= 0) c[i] += c[static_cast<std::size_t>(nodes_[i].parent)];
  closure_.resize(layout_.patches.size());
  rho_.resize(layout_.patches.size());
  for (std::size_t p = 0; p < layout_.patches.size(); ++p) {
    rho_[p] = layout_.patches[p].rho;
    closure_[p] = c[static_cast<std::size_t>(receiver_node_[p])];  // a patch's receiver node is its leaf
  }
  setup_ms_ = ms_since(t0);
}

void HierarchicalRadiosity::gather(std::size_t first, std::size_t last, const std::vector<double>& Bp,
                                   std::vector<double>& H) const {
  for (std::size_t i = first; i < last; ++i) {
    double h = 0.0;
    for (std::size_t k = start_[i]; k < start_[i + 1]; ++k) h += static_cast<double>(coef_[k]) * Bp[static_cast<std::size_t>(src_[k])];
    H[i] = gamma_ * h;
  }
}

void HierarchicalRadiosity::pull(const std::vector<double>& B) {
  // A node's radiosity is its children's area mean (children come after their parent, so a
  // reverse sweep sees them first).
  Bp_.resize(source_nodes_);
  for (std::size_t i = source_nodes_; i-- > 0;) {
    const Node& n = nodes_[i];
    if (n.patch >= 0) {
      Bp_[i] = B[static_cast<std::size_t>(n.patch)];
      continue;
    }
    double s = 0.0;
    for (int k : n.child)
      if (k >= 0) s += nodes_[static_cast<std::size_t>(k)].area * Bp_[static_cast<std::size_t>(k)];
    Bp_[i] = s / n.area;
  }
}

void HierarchicalRadiosity::gather_rows(std::size_t first, std::size_t last, std::vector<double>& H) const {
  // The rows split between two threads by link count.
  const std::size_t total = start_[last] - start_[first];
  if (total > 200000) {
    const auto mid = static_cast<std::size_t>(
        std::lower_bound(start_.begin() + static_cast<std::ptrdiff_t>(first), start_.begin() + static_cast<std::ptrdiff_t>(last),
                         start_[first] + total / 2) -
        start_.begin());
    std::thread other([&] { gather(mid, last, Bp_, H); });
    gather(first, mid, Bp_, H);
    other.join();
  } else {
    gather(first, last, Bp_, H);
  }
}

void HierarchicalRadiosity::apply(const std::vector<double>& B, std::vector<double>& H, bool all_receivers) {
  pull(B);
  const std::size_t rows = all_receivers ? receiver_node_.size() : layout_.patches.size();
  H.resize(rows);
  gather_rows(0, rows, H);
}

void HierarchicalRadiosity::gather_points() {
  pull(warm_B_);
  warm_H_.resize(receiver_node_.size());
  gather_rows(layout_.patches.size(), receiver_node_.size(), warm_H_);
}

double HierarchicalRadiosity::energy_factor(const std::vector<double>& B) const {
  // gamma = sum A B / sum A B c: the links then carry exactly the flux the patches emit. With
  // no light yet, the factor of a uniform radiosity.
  double emitted = 0, carried = 0;
  for (std::size_t p = 0; p < closure_.size(); ++p) {
    const double a = layout_.patches[p].area, w = B.empty() ? 1.0 : B[p];
    emitted += a * w;
    carried += a * w * closure_[p];
  }
  if (!(emitted > 0)) return energy_factor({});
  return carried > 0 ? emitted / carried : 1.0;
}

void HierarchicalRadiosity::run(const std::vector<float>& direct_lux, AnyRadiosityRun& out) {
  const auto t0 = Clock::now();
  const std::size_t n = layout_.patches.size();
  const std::vector<double> E = layout_.patch_direct(direct_lux);
  std::vector<double> b(n), Kp(n), Ks(n);
  double bnorm = 0;
  for (std::size_t i = 0; i < n; ++i) {
    b[i] = rho_[i] * E[i];
    bnorm += b[i] * b[i];
  }
  bnorm = std::sqrt(bnorm);
  std::vector<double>& x = warm_B_;
  if (x.size() != n) x.assign(n, 0.0);
  // y = (I - rho K) v, keeping K v in Kv: K x is then updated with the same steps as x, so
  // the patches' irradiance of the answer costs no further product.
  const auto A = [&](const std::vector<double>& v, std::vector<double>& y, std::vector<double>& Kv) {
    apply(v, Kv, false);
    y.resize(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = v[i] - rho_[i] * Kv[i];
  };
  const auto dotv = [n](const std::vector<double>& a, const std::vector<double>& c) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += a[i] * c[i];
    return s;
  };
  SolveStats st;
  const auto s0 = Clock::now();
  // K x of the start value: the last update's final gather when x is its answer.
  if (warm_H_.size() != receiver_node_.size()) apply(x, warm_H_, true);
  // K carries the energy factor gamma of the answer, which depends on it: solve with the
  // factor of the start value, then again while the answer's factor differs (once or twice
  // from a cold start; a drag changes it by far less than the 1e-8 that asks for a repeat).
  const auto set_factor = [&](double g) {
    for (double& h : warm_H_) h *= g / gamma_;
    gamma_ = g;
  };
  set_factor(energy_factor(x));
  bool moved = false;
  for (int round = 0; round < 8 && bnorm > 0; ++round) {
    std::vector<double> r(n), r0, p(n, 0.0), v(n, 0.0), s(n), t(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = b[i] - (x[i] - rho_[i] * warm_H_[i]);
    r0 = r;
    double rho_old = 1, alpha = 1, omega = 1;
    st.relative_residual = std::sqrt(dotv(r, r)) / bnorm;
    while (st.relative_residual >= k_radiosity_solve_tolerance && st.iterations < 500) {
      const double rho_new = dotv(r0, r);
      if (rho_new == 0.0) break;
      const double beta = (rho_new / rho_old) * (alpha / omega);
      for (std::size_t i = 0; i < n; ++i) p[i] = r[i] + beta * (p[i] - omega * v[i]);
      A(p, v, Kp);
      const double r0v = dotv(r0, v);
      if (r0v == 0.0) break;
      alpha = rho_new / r0v;
      for (std::size_t i = 0; i < n; ++i) s[i] = r[i] - alpha * v[i];
      ++st.iterations;
      moved = true;
      if (std::sqrt(dotv(s, s)) / bnorm < k_radiosity_solve_tolerance) {
        for (std::size_t i = 0; i < n; ++i) {
          x[i] += alpha * p[i];
          warm_H_[i] += alpha * Kp[i];
        }
        break;
      }
      A(s, t, Ks);
      const double tt = dotv(t, t);
      omega = tt > 0 ? dotv(t, s) / tt : 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        x[i] += alpha * p[i] + omega * s[i];
        warm_H_[i] += alpha * Kp[i] + omega * Ks[i];
        r[i] = s[i] - omega * t[i];
      }
      rho_old = rho_new;
      st.relative_residual = std::sqrt(dotv(r, r)) / bnorm;
      if (omega == 0.0) break;
    }
    const double g = energy_factor(x);
    if (std::fabs(g / gamma_ - 1.0) < 1e-8) break;
    set_factor(g);
  }
  if (!(bnorm > 0)) {
    moved = std::any_of(x.begin(), x.end(), [](double v) { return v != 0.0; });
    x.assign(n, 0.0);
    if (moved) std::fill(warm_H_.begin(), warm_H_.end(), 0.0);
    moved = false;
  }
  st.milliseconds = ms_since(s0);

  // The points' irradiance from the final radiosities (the patches' was carried along), kept
  // with it as the next update's K x; the residual of the answer from it, as the dense solve
  // reports it.
  if (moved) gather_points();
  const std::vector<double>& H = warm_H_;
  if (bnorm > 0) {
    double rr = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = b[i] - (x[i] - rho_[i] * H[i]);
      rr += e * e;
    }
    st.relative_residual = std::sqrt(rr) / bnorm;
  }
  out.solve = st;
  const std::size_t n_points = layout_.positions.size();
  const std::vector<double> patch_H(H.begin(), H.begin() + static_cast<std::ptrdiff_t>(n));
  const std::vector<double> point_H(H.begin() + static_cast<std::ptrdiff_t>(n), H.begin() + static_cast<std::ptrdiff_t>(n + n_points));
  layout_.scatter(patch_H, point_H, out.indirect_lux);
  out.sensor_indirect_lux.assign(point_H.end() - static_cast<std::ptrdiff_t>(layout_.sensors), point_H.end());
  out.links = src_.size();
  out.gather_ms = ms_since(t0) - out.solve.milliseconds;
}

}  // namespace luxgrid::detail
