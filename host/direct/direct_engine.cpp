#include "host/direct/direct_engine.hpp"
#include "host/scene/probe.hpp"

#include <luxgrid/error.hpp>
#include <luxgrid/geometry.hpp>

#include <algorithm>
#include <chrono>

#include "host/cl/device_quirks.hpp"
#include "host/direct/cell_mean_rule.hpp"
#include "host/direct/luminaire_frame.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace luxgrid::detail {
namespace {

bool supports_rgba_float_images(const cl::Context& context) {
  std::vector<cl::ImageFormat> formats;
  context.getSupportedImageFormats(CL_MEM_READ_ONLY, CL_MEM_OBJECT_IMAGE2D, &formats);
  for (const cl::ImageFormat& f : formats)
    if (f.image_channel_order == CL_RGBA && f.image_channel_data_type == CL_FLOAT) return true;
  return false;
}


double event_ms(const cl::Event& e) {
  const auto start = e.getProfilingInfo<CL_PROFILING_COMMAND_START>();
  const auto end = e.getProfilingInfo<CL_PROFILING_COMMAND_END>();
  return end > start ? static_cast<double>(end - start) * 1e-6 : 0.0;
}

std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

}  // namespace

const std::vector<std::string>& direct_program_files() {
  static const std::vector<std::string> files = {"kernels/luxgrid_types.h", "kernels/lg_math.h",   "kernels/photometric.h",
                                                 "kernels/occlusion.h",     "kernels/direct.cl",   "kernels/reduce.cl",
                                                 "kernels/sensors.cl"};
  return files;
}

std::string direct_program_options(bool luminaires_in_constant_memory, bool lid_in_image) {
  std::string o = std::string("-cl-std=CL1.2 -DLG_LUM_SPACE=") + (luminaires_in_constant_memory ? "__constant" : "__global");
  if (lid_in_image) o += " -DLG_LID_IMAGE";
  return o;
}

namespace {

/// One face's record in the flat slot space, its first slot aligned to LG_TEXEL_ALIGN after
/// `first` (which moves past its texels). `region` goes to normal.w (the occlusion variant's
/// region tests; 0 for the box room).
lg_face face_record(const Vec3& origin, const Vec3& u, const Vec3& v, const Vec3& n, double du, double dv, int nu, int nv,
                    bool wall, double workplane_height, double luminaire_plane_height, int region, cl_int& first) {
  lg_face f{};
  f.origin = to_float4(origin[0], origin[1], origin[2]);
  f.u_axis = to_float4(u[0], u[1], u[2]);
  f.v_axis = to_float4(v[0], v[1], v[2]);
  f.normal = to_float4(n[0], n[1], n[2], region);
  f.du = static_cast<cl_float>(du);
  f.dv = static_cast<cl_float>(dv);
  f.nu = nu;
  f.nv = nv;
  first = (first + LG_TEXEL_ALIGN - 1) / LG_TEXEL_ALIGN * LG_TEXEL_ALIGN;
  f.first_texel = first;
  f.is_wall = wall ? 1 : 0;
  f.band_low_z = static_cast<cl_float>(workplane_height);
  f.band_high_z = static_cast<cl_float>(luminaire_plane_height);
  first += nu * nv;
  return f;
}

}  // namespace

std::vector<lg_face> make_face_table(const std::array<FaceGrid, k_face_count>& grids, double workplane_height,
                                     double luminaire_plane_height) {
  std::vector<lg_face> table;
  cl_int first = 0;
  for (const FaceGrid& g : grids)
    table.push_back(face_record(g.origin, g.u_axis, g.v_axis, g.normal, g.du, g.dv, g.nu, g.nv, is_wall(g.face),
                                workplane_height, luminaire_plane_height, 0, first));
  return table;
}

namespace {

lg_luminaire device_entry(const LuminaireInstance& l, const Mat3& r) {
  lg_luminaire d{};
  d.position = to_float4(l.position[0], l.position[1], l.position[2], l.candela_scale);
  // Rows of R^T are the columns of R; their w components carry the photometric centre.
  d.to_local0 = to_float4(r[0][0], r[1][0], r[2][0], l.position[0]);
  d.to_local1 = to_float4(r[0][1], r[1][1], r[2][1], l.position[1]);
  d.to_local2 = to_float4(r[0][2], r[1][2], r[2][2], l.position[2]);
  d.extent = to_float4(0, 0, 0, 0);
  d.facing = to_float4(0, 0, 0, INFINITY);
  d.sides = to_float4(0, 0, 0, 0);
  d.lid = l.lid;
  d.block = 1;
  return d;
}

}  // namespace

std::shared_ptr<const OpeningEmitters> make_opening_emitters(const Photometry& p) {
  auto e = std::make_shared<OpeningEmitters>();
  e->model = opening_model(luminous_opening_shape(p));
  if (e->model.is_point()) return nullptr;
  e->levels = emitter_levels(e->model);
  return e;
}

std::size_t device_entry_count(const OpeningEmitters* opening) {
  if (!opening) return 1;
  std::size_t n = 0;
  for (const EmitterLevel& level : opening->levels) n += level.points.size();
  return n;
}

void append_device_luminaires(const LuminaireInstance& l, std::vector<lg_luminaire>& out) {
  const Mat3 r = rotation_matrix(l.rotation_deg);
  const lg_luminaire base = device_entry(l, r);
  if (!l.opening) {
    out.push_back(base);
    return;
  }
  const OpeningEmitters& o = *l.opening;
  for (const EmitterLevel& level : o.levels) {
    const auto block = static_cast<cl_int>(level.points.size());
    for (const EmitterPoint& p : level.points) {
      const OpeningPart& part = o.model.parts[p.part];
      lg_luminaire d = base;
      const Vec3 at = to_room(r, p.offset), n = to_room(r, part.normal);
      d.position = to_float4(l.position[0] + at[0], l.position[1] + at[1], l.position[2] + at[2], l.candela_scale * p.weight);
      d.extent = to_float4(o.model.half_extent[0], o.model.half_extent[1], o.model.half_extent[2], level.e_lo);
      d.facing = to_float4(n[0], n[1], n[2], level.e_hi);
      d.sides = to_float4(o.model.side_heights[0], o.model.side_heights[1], o.model.side_heights[2], o.model.side_heights[3]);
      d.share = part.normal == Vec3{0, 0, 0} ? LG_SHARE_ALL : o.model.share;
      d.block = block;
      out.push_back(d);
    }
  }
}

OccludedGeometry make_occluded_geometry(const Scene& scene, const std::vector<SceneFace>& faces,
                                        const std::vector<std::vector<CellPart>>& parts) {
  OccludedGeometry g;
  const double luminaire_plane = scene.effective_luminaire_plane_height();
  cl_int first = 0;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const SceneFace& f = faces[k];
    // normal.w: the region tests a sample point of a partial cell takes (kernels/direct.cl, lg_on_face).
    const int region = (f.region.empty() ? 0 : 1) + (f.holes.empty() ? 0 : 2);
    lg_face d = face_record(f.origin, f.u_axis, f.v_axis, f.normal, f.du, f.dv, f.nu, f.nv, f.kind == FaceKind::wall,
                            scene.workplane_height, luminaire_plane, region, first);
    // u_axis.w: the obstacle (the occluders' box) the face belongs to, -1 for a room face: a
    // point on a box's face never sees its own box in front of the face (lg_own_box).
    d.u_axis.s[3] = static_cast<float>(f.obstacle);
    g.cell_area.resize(static_cast<std::size_t>(d.first_texel), 0.0f);
    if (parts[k].empty()) {
      g.cell_area.resize(g.cell_area.size() + f.texel_count(), static_cast<float>(f.du * f.dv));
    } else {
      for (const CellPart& c : parts[k]) g.cell_area.push_back(static_cast<float>(c.area_m2));
    }
    g.faces.push_back(d);
  }
  g.cell_area.resize(round_up(static_cast<std::size_t>(first), LG_TEXEL_ALIGN), 0.0f);
  g.outline = room_outline_ccw(scene.room);
  g.occluders = make_occluders(scene);
  return g;
}

DirectEngine::DirectEngine(ClRuntime& runtime, const std::array<FaceGrid, k_face_count>& grids,
                           double workplane_height, double luminaire_plane_height,
                           const std::vector<const Photometry*>& distributions, std::size_t luminaire_capacity,
                           const DirectPathOverride& path)
    : runtime_(&runtime), faces_(make_face_table(grids, workplane_height, luminaire_plane_height)) {
  luminaire_capacity_ = std::max<std::size_t>(1, luminaire_capacity);
  setup(distributions, path);
}

DirectEngine::DirectEngine(ClRuntime& runtime, OccludedGeometry geometry, const std::vector<const Photometry*>& distributions,
                           std::size_t luminaire_capacity, const DirectPathOverride& path)
    : runtime_(&runtime), faces_(geometry.faces), occluded_(std::make_unique<OccludedGeometry>(std::move(geometry))) {
  luminaire_capacity_ = std::max<std::size_t>(1, luminaire_capacity);
  setup(distributions, path);
}

void DirectEngine::bind_occlusion(cl::Kernel& k, cl_uint first) {
  k.setArg(first, static_cast<cl_int>(faces_.size()));
  device_occluders_->bind(k, first + 1);
  k.setArg(first + 6, cell_area_buf_);
  k.setArg(first + 7, outline_buf_);
  k.setArg(first + 8, static_cast<cl_int>(occluded_->outline.size()));
}

void DirectEngine::setup(const std::vector<const Photometry*>& distributions, const DirectPathOverride& path) {
  ClRuntime& runtime = *runtime_;
  for (const lg_face& f : faces_) texel_count_ += static_cast<std::size_t>(f.nu) * static_cast<std::size_t>(f.nv);
  const lg_face& last = faces_.back();
  slot_count_ = round_up(static_cast<std::size_t>(last.first_texel) + static_cast<std::size_t>(last.nu) * static_cast<std::size_t>(last.nv),
                         LG_TEXEL_ALIGN);
  const std::string device = runtime.display_name();
  try {
    cl::Device& dev = runtime.device();
    lid_image_ = path.lid_in_image.value_or(!image_reads_are_slow(runtime.info()));
    // Without CL_RGBA / CL_FLOAT images (required of image-capable OpenCL 1.2 devices, but
    // checked) the atlas goes into a buffer with the same layout (same lookup, same values).
    if (lid_image_ && !(runtime.info().image_support && supports_rgba_float_images(runtime.context()))) lid_image_ = false;
    constexpr int k_buffer_atlas_max = 1 << 15;
    if (lid_image_) {
      const int max_w = static_cast<int>(std::min<std::size_t>(dev.getInfo<CL_DEVICE_IMAGE2D_MAX_WIDTH>(), k_buffer_atlas_max));
      const int max_h = static_cast<int>(std::min<std::size_t>(dev.getInfo<CL_DEVICE_IMAGE2D_MAX_HEIGHT>(), k_buffer_atlas_max));
      try {
        atlas_ = build_lid_atlas(distributions, max_w, max_h);
      } catch (const AtlasTooLarge&) {
        lid_image_ = false;  // larger than the device's images: the buffer path has no such limit
      }
    }
    if (!lid_image_) atlas_ = build_lid_atlas(distributions, k_buffer_atlas_max, k_buffer_atlas_max);

    // Luminaires go to constant memory when they fit beside the face and LID tables.
    const std::size_t constant_bytes = dev.getInfo<CL_DEVICE_MAX_CONSTANT_BUFFER_SIZE>();
    // The occlusion variant keeps its faces in global memory (a scene may have thousands).
    const std::size_t tables = (occluded_ ? 0 : faces_.size() * sizeof(lg_face)) + atlas_.lids.size() * sizeof(lg_lid);
    if (tables + 1024 > constant_bytes) {
      // A device limit, not bad input: the same scene runs on a device with more constant memory.
      throw RuntimeError(device + ": the scene's " + std::to_string(atlas_.lids.size()) +
                         " different photometry files need more constant memory than the device has (" +
                         std::to_string(constant_bytes) + " bytes)");
    }
    luminaires_constant_ = tables + luminaire_capacity_ * sizeof(lg_luminaire) + 1024 <= constant_bytes;
    // The vector kernels (CPU devices): the far pass eight texels per work item, and the refine
    // pass the children of a halved part in one float8 call (LG_VECTOR_PARTS).
    vector_kernel_ = path.vector_kernel.value_or(prefers_explicit_vectors(runtime.info()));
    program_ = runtime.build_program(direct_program_files(),
                                     direct_program_options(luminaires_constant_, lid_image_) + (occluded_ ? " -DLG_OCCLUSION" : "") +
                                         (vector_kernel_ ? " -DLG_VECTOR_PARTS" : ""),
                                     &build_report_);
    far_kernel_ = cl::Kernel(program_, vector_kernel_ ? "lg_direct_far8" : "lg_direct_far");
    face_max_kernel_ = cl::Kernel(program_, "lg_face_max");
    select_kernel_ = cl::Kernel(program_, "lg_refine_select");
    refine_kernel_ = cl::Kernel(program_, "lg_direct_refine");
    flux_kernel_ = cl::Kernel(program_, "lg_flux_partials");
    reduce_kernel_ = cl::Kernel(program_, "lg_reduce_partials");
    sensor_kernel_ = cl::Kernel(program_, "lg_sensors");

    // A power of two (the slice reduction needs none, but it keeps the groups aligned), never
    // above what the kernels allow.
    const std::size_t kernel_max = std::min({far_kernel_.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(dev),
                                             flux_kernel_.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(dev),
                                             select_kernel_.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(dev)});
    std::size_t wg = preferred_texel_work_group(runtime.info());
    while (wg > kernel_max && wg > 1) wg /= 2;
    local_size_ = std::max<std::size_t>(wg, 1);
    // The flux pass: one work item per 64 slots (LG_FLUX_CHUNK in kernels/direct.cl).
    flux_items_ = (slot_count_ + 63) / 64;
    flux_local_ = std::min<std::size_t>(64, local_size_);
    group_count_ = round_up(flux_items_, flux_local_) / flux_local_;
    far_items_ = vector_kernel_ ? slot_count_ / LG_TEXEL_ALIGN : slot_count_;
    far_local_ = std::min(local_size_, vector_kernel_ ? std::size_t{64} : local_size_);

    cl::Context& ctx = runtime.context();
    faces_buf_ = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, faces_.size() * sizeof(lg_face), faces_.data());
    lids_buf_ = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, atlas_.lids.size() * sizeof(lg_lid), atlas_.lids.data());
    angles_buf_ = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, atlas_.angles.size() * sizeof(float), atlas_.angles.data());
    luts_buf_ = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, atlas_.luts.size() * sizeof(cl_int), atlas_.luts.data());
    if (lid_image_) {
      atlas_image_ = cl::Image2D(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, cl::ImageFormat(CL_RGBA, CL_FLOAT),
                                 static_cast<std::size_t>(atlas_.width), static_cast<std::size_t>(atlas_.height), 0,
                                 atlas_.texels.data());
    } else {
      atlas_buf_ = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, atlas_.texels.size() * sizeof(float),
                              atlas_.texels.data());
    }
    luminaires_buf_ = cl::Buffer(ctx, CL_MEM_READ_ONLY, luminaire_capacity_ * sizeof(lg_luminaire));
    direct_buf_ = cl::Buffer(ctx, CL_MEM_READ_WRITE, slot_count_ * sizeof(float));
    bound_buf_ = cl::Buffer(ctx, CL_MEM_READ_WRITE, slot_count_ * sizeof(float));
    face_max_buf_ = cl::Buffer(ctx, CL_MEM_READ_WRITE, faces_.size() * sizeof(float));
    refine_list_buf_ = cl::Buffer(ctx, CL_MEM_READ_WRITE, slot_count_ * sizeof(cl_int));
    refine_count_buf_ = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_int));
    partial_buf_ = cl::Buffer(ctx, CL_MEM_READ_WRITE, group_count_ * LG_FLUX_CHANNELS * sizeof(float));
    channel_buf_ = cl::Buffer(ctx, CL_MEM_READ_WRITE, LG_FLUX_CHANNELS * sizeof(float));

    far_kernel_.setArg(0, faces_buf_);
    far_kernel_.setArg(1, luminaires_buf_);
    set_lid_args(far_kernel_, 3);
    far_kernel_.setArg(8, static_cast<cl_int>(slot_count_));
    far_kernel_.setArg(9, direct_buf_);
    far_kernel_.setArg(10, bound_buf_);
    face_max_kernel_.setArg(0, faces_buf_);
    face_max_kernel_.setArg(1, direct_buf_);
    face_max_kernel_.setArg(2, face_max_buf_);
    select_kernel_.setArg(0, faces_buf_);
    select_kernel_.setArg(1, direct_buf_);
    select_kernel_.setArg(2, bound_buf_);
    select_kernel_.setArg(3, face_max_buf_);
    select_kernel_.setArg(4, static_cast<cl_int>(slot_count_));
    select_kernel_.setArg(5, refine_list_buf_);
    select_kernel_.setArg(6, refine_count_buf_);
    refine_kernel_.setArg(0, faces_buf_);
    refine_kernel_.setArg(1, luminaires_buf_);
    set_lid_args(refine_kernel_, 3);
    refine_kernel_.setArg(8, refine_list_buf_);
    refine_kernel_.setArg(9, refine_count_buf_);
    refine_kernel_.setArg(10, face_max_buf_);
    refine_kernel_.setArg(11, direct_buf_);
    flux_kernel_.setArg(0, faces_buf_);
    flux_kernel_.setArg(1, direct_buf_);
    flux_kernel_.setArg(2, static_cast<cl_int>(slot_count_));
    flux_kernel_.setArg(3, partial_buf_);
    flux_kernel_.setArg(4, cl::Local(LG_FLUX_CHANNELS * flux_local_ * sizeof(float)));
    reduce_kernel_.setArg(0, partial_buf_);
    reduce_kernel_.setArg(1, static_cast<cl_int>(group_count_));
    reduce_kernel_.setArg(2, channel_buf_);
    if (occluded_) {
      device_occluders_ = std::make_unique<DeviceOccluders>(runtime, occluded_->occluders);
      cell_area_buf_ = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, occluded_->cell_area.size() * sizeof(float),
                                  occluded_->cell_area.data());
      std::vector<cl_float2> outline(std::max<std::size_t>(1, occluded_->outline.size()));
      for (std::size_t i = 0; i < occluded_->outline.size(); ++i) {
        outline[i].s[0] = static_cast<float>(occluded_->outline[i][0]);
        outline[i].s[1] = static_cast<float>(occluded_->outline[i][1]);
      }
      outline_buf_ = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, outline.size() * sizeof(cl_float2), outline.data());
      bind_occlusion(far_kernel_, 11);
      bind_occlusion(face_max_kernel_, 3);
      bind_occlusion(select_kernel_, 7);
      bind_occlusion(refine_kernel_, 12);
    }
  } catch (const cl::Error& e) {
    rethrow_cl_error(e, device, "setting up the direct stage");
  }
}

// Arguments first..first+4: lids, the LID table (image or buffer) and its pitch, angles, LUTs.
void DirectEngine::set_lid_args(cl::Kernel& k, int first) {
  const auto i = static_cast<cl_uint>(first);
  k.setArg(i, lids_buf_);
  if (lid_image_) {
    k.setArg(i + 1, atlas_image_);
  } else {
    k.setArg(i + 1, atlas_buf_);
  }
  k.setArg(i + 2, static_cast<cl_int>(atlas_.width));
  k.setArg(i + 3, angles_buf_);
  k.setArg(i + 4, luts_buf_);
}

void DirectEngine::set_luminaires(const std::vector<LuminaireInstance>& luminaires) {
  luminaires_.clear();
  for (const auto& l : luminaires) {
    if (l.lid < 0 || static_cast<std::size_t>(l.lid) >= atlas_.lids.size()) throw InputError("luminaire photometry index out of range");
    append_device_luminaires(l, luminaires_);
  }
  if (luminaires_.size() > luminaire_capacity_) {
    throw InputError("the engine was set up for " + std::to_string(luminaire_capacity_) + " emitting points, got " +
                     std::to_string(luminaires_.size()));
  }
  luminaires_dirty_ = true;
}

void DirectEngine::set_sensors(const std::vector<Sensor>& sensors) {
  sensors_.clear();
  for (const auto& s : sensors) {
    lg_sensor d{};
    d.position = to_float4(s.position[0], s.position[1], s.position[2]);
    d.normal = to_float4(s.normal[0], s.normal[1], s.normal[2], is_cylindrical(s) ? LG_SENSOR_CYLINDRICAL : 0);
    sensors_.push_back(d);
  }
  if (sensors_.empty()) return;
  try {
    cl::Context& ctx = runtime_->context();
    sensors_buf_ = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sensors_.size() * sizeof(lg_sensor), sensors_.data());
    sensor_lux_buf_ = cl::Buffer(ctx, CL_MEM_WRITE_ONLY, sensors_.size() * sizeof(float));
    sensor_kernel_.setArg(0, luminaires_buf_);
    set_lid_args(sensor_kernel_, 2);
    sensor_kernel_.setArg(7, sensors_buf_);
    sensor_kernel_.setArg(8, static_cast<cl_int>(sensors_.size()));
    sensor_kernel_.setArg(9, sensor_lux_buf_);
    if (occluded_) bind_occlusion(sensor_kernel_, 10);
  } catch (const cl::Error& e) {
    rethrow_cl_error(e, runtime_->display_name(), "uploading sensors");
  }
}

void DirectEngine::run(DirectRun& out, bool read_texels) {
  cl::CommandQueue& q = runtime_->queue();
  try {
    cl::Event upload, reset, far, face_max, select, read_count, refine, flux, reduce, sensors, read_flux, read_texels_ev,
        read_sensors;
    const auto n_lum = static_cast<cl_int>(luminaires_.size());
    if (luminaires_dirty_) {
      if (!luminaires_.empty()) {
        q.enqueueWriteBuffer(luminaires_buf_, CL_FALSE, 0, luminaires_.size() * sizeof(lg_luminaire), luminaires_.data(),
                             nullptr, &upload);
      }
      luminaires_dirty_ = false;
    }
    const cl_int zero = 0;
    q.enqueueWriteBuffer(refine_count_buf_, CL_FALSE, 0, sizeof(cl_int), &zero, nullptr, &reset);
    far_kernel_.setArg(2, n_lum);
    q.enqueueNDRangeKernel(far_kernel_, cl::NullRange, cl::NDRange(round_up(far_items_, far_local_)),
                           cl::NDRange(far_local_), nullptr, &far);
    q.enqueueNDRangeKernel(face_max_kernel_, cl::NullRange, cl::NDRange(faces_.size()), cl::NullRange, nullptr, &face_max);
    q.enqueueNDRangeKernel(select_kernel_, cl::NullRange, cl::NDRange(round_up(slot_count_, local_size_)),
                           cl::NDRange(local_size_), nullptr, &select);
    // The refine launch needs the list's length: one 4-byte read (the only wait inside an update).
    cl_int refine_count = 0;
    q.enqueueReadBuffer(refine_count_buf_, CL_TRUE, 0, sizeof(cl_int), &refine_count, nullptr, &read_count);
    const auto refined = static_cast<std::size_t>(std::max<cl_int>(refine_count, 0));
    if (refined > 0) {
      refine_kernel_.setArg(2, n_lum);
      const std::size_t refine_local = std::min<std::size_t>(local_size_, 16);
      q.enqueueNDRangeKernel(refine_kernel_, cl::NullRange, cl::NDRange(round_up(refined, refine_local)),
                             cl::NDRange(refine_local), nullptr, &refine);
    }
    if (!occluded_) {  // the occlusion variant's fluxes come from the texels, on the host
      q.enqueueNDRangeKernel(flux_kernel_, cl::NullRange, cl::NDRange(group_count_ * flux_local_), cl::NDRange(flux_local_),
                             nullptr, &flux);
      q.enqueueNDRangeKernel(reduce_kernel_, cl::NullRange, cl::NDRange(LG_FLUX_CHANNELS), cl::NullRange, nullptr, &reduce);
    }
    if (!sensors_.empty()) {
      sensor_kernel_.setArg(1, n_lum);
      q.enqueueNDRangeKernel(sensor_kernel_, cl::NullRange, cl::NDRange(sensors_.size()), cl::NullRange, nullptr, &sensors);
    }
    std::array<float, LG_FLUX_CHANNELS> channels{};
    if (!occluded_) q.enqueueReadBuffer(channel_buf_, CL_FALSE, 0, sizeof(channels), channels.data(), nullptr, &read_flux);
    if (read_texels) {
      slots_.resize(slot_count_);
      q.enqueueReadBuffer(direct_buf_, CL_FALSE, 0, slot_count_ * sizeof(float), slots_.data(), nullptr, &read_texels_ev);
    }
    if (!sensors_.empty()) {
      out.sensor_lux.resize(sensors_.size());
      q.enqueueReadBuffer(sensor_lux_buf_, CL_FALSE, 0, sensors_.size() * sizeof(float), out.sensor_lux.data(), nullptr, &read_sensors);
    } else {
      out.sensor_lux.clear();
    }
    q.finish();
    for (std::size_t c = 0; c < LG_FLUX_CHANNELS; ++c) out.channel_flux_lm[c] = channels[c];
    if (read_texels) {
      out.direct_lux.resize(texel_count_);
      auto dst = out.direct_lux.begin();
      for (const lg_face& f : faces_) {
        const auto begin = slots_.begin() + f.first_texel;
        dst = std::copy(begin, begin + static_cast<std::ptrdiff_t>(f.nu) * f.nv, dst);
      }
    }
    out.upload_ms = (upload() ? event_ms(upload) : 0.0) + event_ms(reset);
    out.refine_ms = refine() ? event_ms(refine) : 0.0;
    out.refined_texels = refined;
    out.kernel_ms = event_ms(far) + event_ms(face_max) + event_ms(select) + out.refine_ms;
    out.reduction_ms = occluded_ ? 0.0 : event_ms(flux) + event_ms(reduce);
    out.sensors_ms = sensors() ? event_ms(sensors) : 0.0;
    out.readback_ms = (occluded_ ? 0.0 : event_ms(read_flux)) + (read_texels ? event_ms(read_texels_ev) : 0.0) +
                      (sensors_.empty() ? 0.0 : event_ms(read_sensors)) + event_ms(read_count);
  } catch (const cl::Error& e) {
    rethrow_cl_error(e, runtime_->display_name(), "running the direct stage");
  }
}

}  // namespace luxgrid::detail
