// The radiosity mode in a room of any shape with obstacles (host/indirect/radiosity_any.hpp).
#include "host/indirect/radiosity_any.hpp"
#include "host/scene/probe.hpp"

#include <luxgrid/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "host/cl/device_types.hpp"
#include "host/direct/occlusion_device.hpp"
#include "host/indirect/patches.hpp"

namespace luxgrid::detail {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

/// Texels per patch along an axis: the patch size in whole texels (at least 1).
int block(double patch_size, double cell) { return std::max(1, static_cast<int>(std::lround(patch_size / cell))); }

/// The Basic Method band of a wall row by its centre's height: 0 below the working plane, 1
/// between the planes, 2 the frieze. Patches never straddle two.
int band_of(double z, double wp, double lp) { return z > lp ? 2 : (z >= wp ? 1 : 0); }

/// Row blocks of a face: walls cut at the band changes, then into blocks of k rows.
std::vector<std::array<int, 2>> row_blocks(const SceneFace& f, int k, double wp, double lp) {
  std::vector<std::array<int, 2>> out;
  int start = 0;
  while (start < f.nv) {
    int end = start + 1;
    if (f.kind == FaceKind::wall) {
      const int b = band_of(f.origin[2] + (start + 0.5) * f.dv, wp, lp);
      while (end < f.nv && band_of(f.origin[2] + (end + 0.5) * f.dv, wp, lp) == b) ++end;
    } else {
      end = f.nv;
    }
    for (int r = start; r < end; r += k) out.push_back({r, std::min(r + k, end)});
    start = end;
  }
  return out;
}

double face_rho(const Scene& s, const SceneFace& f, int band) {
  const Reflectances& r = s.reflectance;
  switch (f.kind) {
    case FaceKind::floor: return r.floor ? *r.floor : r.workplane.value_or(0.0);
    case FaceKind::ceiling: return r.ceiling;
    case FaceKind::wall: return band == 2 ? r.frieze.value_or(r.walls) : r.walls;
    case FaceKind::obstacle_top: return s.obstacles[static_cast<std::size_t>(f.obstacle)].reflectance.top;
    case FaceKind::obstacle_bottom: return s.obstacles[static_cast<std::size_t>(f.obstacle)].reflectance.bottom;
    case FaceKind::obstacle_side: return s.obstacles[static_cast<std::size_t>(f.obstacle)].reflectance.sides;
    case FaceKind::workplane: break;
  }
  return 0.0;
}

/// A cell that an obstacle covers (a floor cell under a desk, a wall cell behind a cabinet): a
/// point 1 mm in front of its centre lies inside a box. It takes no part in the exchange.
bool covered(const Occluders& occluders, const Vec3& p, const Vec3& n) {
  return occluders.inside_box({p[0] + 1e-3 * n[0], p[1] + 1e-3 * n[1], p[2] + 1e-3 * n[2]});
}

lg_float4 f4(const Vec3& v, double w = 0.0) { return to_float4(v[0], v[1], v[2], w); }

}  // namespace

const std::vector<std::string>& any_radiosity_program_files() {
  static const std::vector<std::string> files = {"kernels/luxgrid_types.h", "kernels/lg_math.h", "kernels/occlusion.h",
                                                 "kernels/radiosity.cl"};
  return files;
}

long long requested_any_patch_count(const Scene& s, const std::vector<SceneFace>& faces) {
  const double lp = s.effective_luminaire_plane_height();
  long long n = 0;
  for (const SceneFace& f : faces) {
    if (f.kind == FaceKind::workplane) continue;
    const int ku = block(s.patch_size, f.du), kv = block(s.patch_size, f.dv);
    const long long columns = (f.nu + ku - 1) / ku;
    n += columns * static_cast<long long>(row_blocks(f, kv, s.workplane_height, lp).size());
  }
  return n;
}

AnyPatchLayout make_any_patch_layout(const Scene& scene, const std::vector<SceneFace>& faces,
                                     const std::vector<std::vector<CellPart>>& parts, const Occluders& occluders,
                                     const std::vector<Sensor>& points) {
  AnyPatchLayout L;
  L.faces = faces;
  L.parts = parts;
  const double wp = scene.workplane_height, lp = scene.effective_luminaire_plane_height();
  for (const SceneFace& f : L.faces) {
    L.first_texel.push_back(L.texel_count);
    L.texel_count += f.texel_count();
  }

  // Patches: blocks of whole texels; the cells an obstacle covers are not part of them.
  L.patch_of.resize(L.faces.size());
  for (std::size_t f = 0; f < L.faces.size(); ++f) {
    const SceneFace& face = L.faces[f];
    L.patch_of[f].assign(face.texel_count(), -1);
    if (face.kind == FaceKind::workplane) {
      L.workplane_face = f;
      continue;
    }
    const int ku = block(scene.patch_size, face.du), kv = block(scene.patch_size, face.dv);
    const std::vector<std::array<int, 2>> rows = row_blocks(face, kv, wp, lp);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      for (int c = 0; c < face.nu; c += ku) {
        AnyPatch p;
        p.face = static_cast<int>(f);
        p.iu0 = c;
        p.iu1 = std::min(c + ku, face.nu);
        p.iv0 = rows[r][0];
        p.iv1 = rows[r][1];
        p.bu = c / ku;
        p.bv = static_cast<int>(r);
        p.rect_area = (p.iu1 - p.iu0) * face.du * (p.iv1 - p.iv0) * face.dv;
        const int index = static_cast<int>(L.patches.size());
        for (int iv = p.iv0; iv < p.iv1; ++iv)
          for (int iu = p.iu0; iu < p.iu1; ++iu) {
            const std::size_t i = static_cast<std::size_t>(iv) * static_cast<std::size_t>(face.nu) + static_cast<std::size_t>(iu);
            const double a = L.cell_area(f, i);
            if (!(a > 0.0) || covered(occluders, face.point((iu + 0.5) * face.du, (iv + 0.5) * face.dv), face.normal)) continue;
            p.area += a;
            L.patch_of[f][i] = index;
          }
        if (!(p.area > 0.0)) continue;
        p.rho = face_rho(scene, face, face.kind == FaceKind::wall ? band_of(face.origin[2] + (p.iv0 + 0.5) * face.dv, wp, lp) : 0);
        p.centre = face.point(0.5 * (p.iu0 + p.iu1) * face.du, 0.5 * (p.iv0 + p.iv1) * face.dv);
        L.patches.push_back(p);
      }
    }
  }

  // Gather points: the working plane's blocks (as if it were cut into patches), then the sensors.
  const SceneFace& w = L.faces[L.workplane_face];
  const int ku = block(scene.patch_size, w.du), kv = block(scene.patch_size, w.dv);
  L.nodes_u = (w.nu + ku - 1) / ku;
  L.nodes_v = (w.nv + kv - 1) / kv;
  L.node_step_u = ku;
  L.node_step_v = kv;
  L.node_present.assign(static_cast<std::size_t>(L.nodes_u * L.nodes_v), -1);
  for (int bv = 0; bv < L.nodes_v; ++bv)
    for (int bu = 0; bu < L.nodes_u; ++bu) {
      // The node: the centroid of the block's present cells.
      double su = 0, sv = 0, sa = 0;
      for (int iv = bv * kv; iv < std::min((bv + 1) * kv, w.nv); ++iv)
        for (int iu = bu * ku; iu < std::min((bu + 1) * ku, w.nu); ++iu) {
          const std::size_t i = static_cast<std::size_t>(iv) * static_cast<std::size_t>(w.nu) + static_cast<std::size_t>(iu);
          const double a = L.cell_area(L.workplane_face, i);
          if (!(a > 0.0)) continue;
          su += a * (iu + 0.5) * w.du;
          sv += a * (iv + 0.5) * w.dv;
          sa += a;
        }
      if (!(sa > 0.0)) continue;
      L.node_present[static_cast<std::size_t>(bv * L.nodes_u + bu)] = static_cast<int>(L.positions.size());
      L.node_block.push_back({bu, bv});
      L.positions.push_back(f4(w.point(su / sa, sv / sa)));
      L.normals.push_back(f4(w.normal));
    }
  for (const Sensor& sensor : points) {
    L.positions.push_back(f4(sensor.position));
    L.normals.push_back(f4(sensor.normal, is_cylindrical(sensor) ? LG_SENSOR_CYLINDRICAL : 0));
  }
  L.sensors = points.size();
  return L;
}

std::vector<lg_any_patch> AnyPatchLayout::device_patches() const {
  std::vector<lg_any_patch> device(patches.size());
  for (std::size_t j = 0; j < patches.size(); ++j) {
    const AnyPatch& p = patches[j];
    const SceneFace& face = faces[static_cast<std::size_t>(p.face)];
    const double a = (p.iu1 - p.iu0) * face.du, b = (p.iv1 - p.iv0) * face.dv;
    device[j].corner = f4(face.point(p.iu0 * face.du, p.iv0 * face.dv), p.area);
    device[j].u = f4({a * face.u_axis[0], a * face.u_axis[1], a * face.u_axis[2]});
    device[j].v = f4({b * face.v_axis[0], b * face.v_axis[1], b * face.v_axis[2]}, p.area / p.rect_area);
    device[j].normal = f4(face.normal);
  }
  return device;
}

std::vector<double> AnyPatchLayout::patch_direct(const std::vector<float>& direct_lux) const {
  std::vector<double> E(patches.size(), 0.0);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (std::size_t i = 0; i < patch_of[f].size(); ++i) {
      const int p = patch_of[f][i];
      if (p >= 0) E[static_cast<std::size_t>(p)] += static_cast<double>(direct_lux[first_texel[f] + i]) * cell_area(f, i);
    }
  for (std::size_t i = 0; i < patches.size(); ++i) E[i] /= patches[i].area;
  return E;
}

void AnyPatchLayout::scatter(const std::vector<double>& patch_lux, const std::vector<double>& point_lux,
                             std::vector<float>& texel_lux) const {
  texel_lux.assign(texel_count, 0.0f);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (std::size_t i = 0; i < patch_of[f].size(); ++i) {
      const int p = patch_of[f][i];
      if (p >= 0) texel_lux[first_texel[f] + i] = static_cast<float>(patch_lux[static_cast<std::size_t>(p)]);
    }
  const SceneFace& w = faces[workplane_face];
  for (int iv = 0; iv < w.nv; ++iv)
    for (int iu = 0; iu < w.nu; ++iu) {
      const int node = node_present[static_cast<std::size_t>((iv / node_step_v) * nodes_u + iu / node_step_u)];
      if (node < 0) continue;
      texel_lux[first_texel[workplane_face] + static_cast<std::size_t>(iv) * static_cast<std::size_t>(w.nu) +
                static_cast<std::size_t>(iu)] = static_cast<float>(point_lux[static_cast<std::size_t>(node)]);
    }
}

AnyRadiosity::AnyRadiosity(ClRuntime& runtime, const Scene& scene, const std::vector<SceneFace>& faces,
                           const std::vector<std::vector<CellPart>>& parts, const Occluders& occluders,
                           bool balance_closure, const std::vector<Sensor>* points)
    : layout_(make_any_patch_layout(scene, faces, parts, occluders, points ? *points : scene.sensors)) {
  const auto t0 = Clock::now();
  const std::size_t n = layout_.patches.size();
  const std::vector<lg_any_patch> device = layout_.device_patches();
  const std::vector<lg_float4>& positions = layout_.positions;
  const std::vector<lg_float4>& normals = layout_.normals;
  const std::size_t points_ = positions.size();

  G_.assign(n * n, 0.0f);
  K_.assign(points_ * n, 0.0f);
  try {
    cl::Program program = runtime.build_program(any_radiosity_program_files(), "-cl-std=CL1.2 -DLG_VISIBILITY");
    const DeviceOccluders occ(runtime, occluders);
    cl::Context& ctx = runtime.context();
    std::vector<lg_any_patch> d = device;
    if (d.empty()) d.resize(1);
    cl::Buffer pbuf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, d.size() * sizeof(lg_any_patch), d.data());
    if (n > 0) {
      cl::Kernel exchange(program, "lg_rad_exchange_any");
      cl::Buffer gbuf(ctx, CL_MEM_READ_WRITE, G_.size() * sizeof(float));
      runtime.queue().enqueueFillBuffer(gbuf, 0.0f, 0, G_.size() * sizeof(float));
      exchange.setArg(0, pbuf);
      exchange.setArg(1, static_cast<cl_int>(n));
      occ.bind(exchange, 2);
      exchange.setArg(7, gbuf);
      runtime.queue().enqueueNDRangeKernel(exchange, cl::NullRange, cl::NDRange(round_up(n, 16), round_up(n, 16)),
                                           cl::NDRange(16, 16));
      runtime.queue().enqueueReadBuffer(gbuf, CL_TRUE, 0, G_.size() * sizeof(float), G_.data());
    }
    if (n > 0 && points_ > 0) {
      cl::Kernel gather(program, "lg_rad_gather_any");
      cl::Buffer posbuf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, positions.size() * sizeof(lg_float4),
                        const_cast<lg_float4*>(positions.data()));
      cl::Buffer nrmbuf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, normals.size() * sizeof(lg_float4),
                        const_cast<lg_float4*>(normals.data()));
      cl::Buffer kbuf(ctx, CL_MEM_WRITE_ONLY, K_.size() * sizeof(float));
      gather.setArg(0, posbuf);
      gather.setArg(1, nrmbuf);
      gather.setArg(2, static_cast<cl_int>(points_));
      gather.setArg(3, pbuf);
      gather.setArg(4, static_cast<cl_int>(n));
      occ.bind(gather, 5);
      gather.setArg(10, kbuf);
      runtime.queue().enqueueNDRangeKernel(gather, cl::NullRange, cl::NDRange(round_up(points_, 16), round_up(n, 16)),
                                           cl::NDRange(16, 16));
      runtime.queue().enqueueReadBuffer(kbuf, CL_TRUE, 0, K_.size() * sizeof(float), K_.data());
    }
  } catch (const cl::Error& e) {
    rethrow_cl_error(e, runtime.display_name(), "radiosity exchange with occlusion");
  }

  area_.resize(n);
  rho_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    area_[i] = layout_.patches[i].area;
    rho_[i] = layout_.patches[i].rho;
  }
  // Closure and reciprocity: the rows of an enclosure sum to the patch's area. Visibility from
  // a few points leaves rows a little off; symmetric balancing restores both, as in the box.
  raw_closure_defect_ = n > 0 ? max_closure_defect(G_, area_) : 0.0;
  if (n > 0 && balance_closure) balance_exchange(G_, area_, 1e-10, 200);
  G_packed_ = PackedSymmetric(G_, n);
  setup_ms_ = ms_since(t0);
}

void AnyRadiosity::run(const std::vector<float>& direct_lux, AnyRadiosityRun& out) {
  const auto t0 = Clock::now();
  const std::size_t n = layout_.patches.size();
  const std::vector<double> E = layout_.patch_direct(direct_lux);

  // Warm start from the last update's solution: a drag changes the emission a little, so the
  // solve begins near its answer and stops at the same residual in fewer iterations.
  std::vector<double>& B = warm_B_;
  const ExchangeProduct product = [this](const std::vector<double>& x, std::vector<double>& y) { G_packed_.apply(x, y); };
  out.solve = solve_radiosity(product, G_, area_, rho_, E, B, RadSolver::conjugate_gradients, 1e-6, 1000);
  std::vector<double> GB;
  G_packed_.apply(B, GB);

  // Texels: the irradiance of their patch (H = (G B) / A: the patch's exact share of the
  // exchanged flux); the working plane and sensors from their gather rows.
  std::vector<double> patch_H(n);
  for (std::size_t i = 0; i < n; ++i) patch_H[i] = GB[i] / area_[i];
  const std::size_t points = layout_.positions.size();
  std::vector<double> H;
  if (points > 0 && n > 0) column_matvec(K_, points, B, H);
  H.resize(points, 0.0);
  layout_.scatter(patch_H, H, out.indirect_lux);
  out.sensor_indirect_lux.assign(H.end() - static_cast<std::ptrdiff_t>(layout_.sensors), H.end());
  out.links = 0;
  out.gather_ms = ms_since(t0) - out.solve.milliseconds;
}

}  // namespace luxgrid::detail
