#include "viewer/viewer.hpp"

#include "viewer/camera.hpp"
#include "viewer/compute_worker.hpp"
#include "viewer/marker_renderer.hpp"
#include "viewer/panel.hpp"
#include "viewer/room_renderer.hpp"
#include "viewer/scene_save.hpp"
#include "viewer/screenshot.hpp"
#include "viewer/viewer_state.hpp"
#include "viewer/window.hpp"

#include <luxgrid/error.hpp>
#include <luxgrid/luxgrid.hpp>

#include <epoxy/gl.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <vector>

namespace luxgrid::viewer {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

glm::dvec3 to_dvec3(const Vec3& v) { return glm::dvec3(v[0], v[1], v[2]); }

/// Where the 3D view and the panel sit, in window coordinates (ImGui's and the cursor's) and in
/// framebuffer pixels (glViewport's, which differ on high-DPI screens).
struct Layout {
  int window_width = 1, window_height = 1;
  int fb_width = 1, fb_height = 1;
  int view_width = 1;  ///< the 3D view spans window x in [0, view_width), full height
  float panel_x = 0.0f, panel_width = 0.0f;
  double fb_per_window_x = 1.0, fb_per_window_y = 1.0;
  int view_fb_width() const { return std::max(1, static_cast<int>(std::lround(view_width * fb_per_window_x))); }
};

Layout make_layout(const Window& window) {
  Layout l;
  window.window_size(l.window_width, l.window_height);
  window.framebuffer_size(l.fb_width, l.fb_height);
  l.window_width = std::max(1, l.window_width);
  l.window_height = std::max(1, l.window_height);
  l.panel_width = std::clamp(0.36f * static_cast<float>(l.window_width), 240.0f, 380.0f);
  l.view_width = std::max(1, l.window_width - static_cast<int>(l.panel_width));
  l.panel_x = static_cast<float>(l.view_width);
  l.fb_per_window_x = static_cast<double>(l.fb_width) / l.window_width;
  l.fb_per_window_y = static_cast<double>(l.fb_height) / l.window_height;
  return l;
}

std::vector<glm::dvec3> room_corners(const Room& room) {
  const PlanBounds b = plan_bounds(room);
  std::vector<glm::dvec3> c;
  for (int i = 0; i < 8; ++i) c.emplace_back(i & 1 ? b.x1 : b.x0, i & 2 ? b.y1 : b.y0, i & 4 ? room.height : 0.0);
  return c;
}

/// A cutaway view from above the near long wall: the wall between the camera and the room is
/// seen from behind and so not drawn, nor is the ceiling (seen from above), which shows the
/// floor, the working plane and three walls at once. Orbit below the ceiling, or use the inside
/// view, to see the ceiling.
OrbitCamera cutaway_camera(const Room& room, int width, int height) {
  OrbitCamera cam;
  const PlanBounds b = plan_bounds(room);
  cam.target = glm::dvec3(0.5 * (b.x0 + b.x1), 0.5 * (b.y0 + b.y1), room.height * 0.3);
  cam.yaw_deg = b.x1 - b.x0 >= b.y1 - b.y0 ? -90.0 : 180.0;
  cam.pitch_deg = 45.0;
  cam.distance = fit_distance(cam, room_corners(room), width, height, 12.0);
  return cam;
}

/// From inside the room, near a lower corner, looking at the opposite upper corner: every face
/// but the two nearest walls is in view, the ceiling included.
OrbitCamera inside_camera(const Room& room) {
  OrbitCamera cam;
  const PlanBounds b = plan_bounds(room);
  const double L = b.x1 - b.x0, W = b.y1 - b.y0;
  cam.target = glm::dvec3(b.x0 + L * 0.6, b.y0 + W * 0.6, room.height * 0.3);
  const glm::dvec3 eye(b.x0 + L * 0.06, b.y0 + W * 0.08, room.height * 0.55);
  const glm::dvec3 d = eye - cam.target;
  cam.distance = glm::length(d);
  cam.yaw_deg = glm::degrees(std::atan2(d.y, d.x));
  cam.pitch_deg = glm::degrees(std::asin(d.z / cam.distance));
  cam.fov_y_deg = 75.0;
  return cam;
}

std::vector<LuminaireMarker> markers_of(const ViewerState& s) {
  std::vector<LuminaireMarker> m;
  for (std::size_t i = 0; i < s.scene.luminaires.size(); ++i) {
    const LuminaireSpec& l = s.scene.luminaires[i];
    m.push_back({to_dvec3(l.position), l.rotation_deg, static_cast<int>(i) == s.selected});
  }
  return m;
}

/// Total illuminance of the floor texel under room point (x, y).
double floor_lux_at(const Results& r, double x, double y) {
  const FaceResult& f = r.face(Face::floor);
  const int iu = std::clamp(static_cast<int>((x - f.grid.origin[0]) / f.grid.du), 0, f.grid.nu - 1);
  const int iv = std::clamp(static_cast<int>((y - f.grid.origin[1]) / f.grid.dv), 0, f.grid.nv - 1);
  return f.total_lux(static_cast<std::size_t>(iv) * static_cast<std::size_t>(f.grid.nu) + static_cast<std::size_t>(iu));
}

/// `--screenshot-probes`: where named floor points appear in the screenshot, for the test that
/// checks that the picture's brightness follows the illuminance.
void write_probes(const std::string& path, const ViewerState& s, const Layout& l) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["width"] = l.fb_width;
  j["height"] = l.fb_height;
  j["view"] = {0, 0, l.view_fb_width(), l.fb_height};
  ordered_json probes = ordered_json::array();
  const auto add = [&](const std::string& name, double x, double y) {
    const auto px = project_to_pixel(s.camera, glm::dvec3(x, y, 0.0), l.view_width, l.window_height);
    ordered_json p;
    p["name"] = name;
    p["world"] = {x, y, 0.0};
    p["lux"] = floor_lux_at(*s.results, x, y);
    const bool visible = px && px->x >= 0 && px->x < l.view_width && px->y >= 0 && px->y < l.window_height;
    p["visible"] = visible;
    p["pixel"] = px ? ordered_json{px->x * l.fb_per_window_x, px->y * l.fb_per_window_y} : ordered_json(nullptr);
    probes.push_back(p);
  };
  for (std::size_t i = 0; i < s.scene.luminaires.size(); ++i) {
    const Vec3& p = s.scene.luminaires[i].position;
    add("floor_below_luminaire_" + std::to_string(i), p[0], p[1]);
  }
  const PlanBounds b = plan_bounds(s.scene.room);
  const double inset = 0.15;
  add("floor_corner_x0_y0", b.x0 + inset, b.y0 + inset);
  add("floor_corner_x1_y0", b.x1 - inset, b.y0 + inset);
  add("floor_corner_x1_y1", b.x1 - inset, b.y1 - inset);
  add("floor_corner_x0_y1", b.x0 + inset, b.y1 - inset);
  j["probes"] = probes;
  std::ofstream f(path);
  f << j.dump(2) << "\n";
  if (!f) throw RuntimeError("cannot write " + path);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

class Viewer {
 public:
  Viewer(const ViewerOptions& options, Scene scene)
      : options_(options),
        window_(options.width, options.height, "luxgrid view: " + scene.name, options.screenshot_path.empty()) {
    state_.scene = scene;
    state_.save_path = default_save_path(options.scene_path);
    Engine engine(std::move(scene), EngineOptions{options.device, false, std::nullopt});
    state_.device_name = engine.device_name();
    worker_ = std::make_unique<ComputeWorker>(std::move(engine), [] { post_empty_event(); });
    marker_renderer_ = std::make_unique<MarkerRenderer>();
    const Layout l = make_layout(window_);
    state_.camera = cutaway_camera(state_.scene.room, l.view_width, l.window_height);
    if (options.inside_view) {
      state_.camera = inside_camera(state_.scene.room);
      camera_preset_ = 1;
    }
    state_.draw.contours = options.isolux;
  }

  ~Viewer() {
    // GL objects go before the context, the worker (and its Engine) before the rest.
    room_renderer_.reset();
    marker_renderer_.reset();
    worker_.reset();
  }

  int run() {
    request_update();
    if (!options_.screenshot_path.empty() || options_.benchmark_drag > 0) {
      take(worker_->wait_for(last_request_));
      if (!state_.results) throw RuntimeError("the first update failed: " + state_.compute_error);
    }
    if (options_.benchmark_drag > 0) benchmark_drag();
    if (!options_.screenshot_path.empty()) return screenshot();
    if (options_.benchmark_drag > 0) return 0;
    while (!window_.should_close()) {
      // Sleep until input arrives or the worker finishes (it posts an empty event).
      wait_events(state_.busy ? 0.1 : 0.5);
      if (auto outcome = worker_->take_finished()) take(std::move(*outcome));
      frame();
      window_.swap();
    }
    return 0;
  }

 private:
  void request_update() {
    std::vector<LuminaireState> target = luminaire_states(state_.scene);
    last_request_ = worker_->request(std::move(target));
    state_.busy = true;
  }

  void take(ComputeOutcome outcome) {
    state_.busy = worker_->busy();
    state_.timings.wall_ms = outcome.wall_ms;
    if (!outcome.results) {
      state_.compute_error = outcome.error;
      return;
    }
    state_.compute_error.clear();
    const auto t0 = Clock::now();
    if (!room_renderer_) room_renderer_ = std::make_unique<RoomRenderer>(*outcome.results);
    else room_renderer_->upload(*outcome.results);
    if (finish_uploads_) glFinish();
    state_.timings.upload_ms = ms_since(t0);
    state_.results = std::move(outcome.results);
    ++state_.updates;
    if (!state_.lock_scale || state_.updates == 1) state_.draw.scale = make_color_scale(*state_.results);
  }

  void handle_mouse(const Layout& l) {
    ImGuiIO& io = ImGui::GetIO();
    const double mx = io.MousePos.x, my = io.MousePos.y;
    const bool in_view = mx >= 0 && mx < l.view_width && my >= 0 && my < l.window_height;
    if (in_view && !io.WantCaptureMouse) {
      if (io.MouseClicked[0]) {
        const Ray ray = ray_from_pixel(state_.camera, mx, my, l.view_width, l.window_height);
        std::vector<glm::dvec3> centres;
        for (const LuminaireSpec& lum : state_.scene.luminaires) centres.push_back(to_dvec3(lum.position));
        const int hit = pick_nearest_sphere(ray, centres, 1.5 * MarkerRenderer::k_marker_radius_m);
        if (hit >= 0) {
          state_.selected = hit;
          drag_.begin(ray, centres[static_cast<std::size_t>(hit)]);
        } else {
          orbiting_ = true;
        }
      }
      if (io.MouseClicked[1] || io.MouseClicked[2]) panning_ = true;
      if (io.MouseWheel != 0.0f) state_.camera.zoom(io.MouseWheel);
    }
    if (drag_.active() && io.MouseDown[0] && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
      const Ray ray = ray_from_pixel(state_.camera, mx, my, l.view_width, l.window_height);
      LuminaireSpec& lum = state_.scene.luminaires[static_cast<std::size_t>(state_.selected)];
      const PlanBounds b = plan_bounds(state_.scene.room);
      if (const auto p = drag_.update(ray, b.x0, b.x1, b.y0, b.y1, 0.01)) {
        lum.position = clamp_luminaire_position(state_.scene, {p->x, p->y, p->z}, lum.position);
        request_update();
      }
    } else if (orbiting_ && io.MouseDown[0]) {
      state_.camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
    }
    if (panning_ && (io.MouseDown[1] || io.MouseDown[2])) state_.camera.pan(io.MouseDelta.x, io.MouseDelta.y, l.window_height);
    if (!io.MouseDown[0]) {
      drag_.end();
      orbiting_ = false;
    }
    if (!io.MouseDown[1] && !io.MouseDown[2]) panning_ = false;
  }

  void draw_scene(const Layout& l) {
    glViewport(0, 0, l.fb_width, l.fb_height);
    glClearColor(0.13f, 0.13f, 0.15f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (!room_renderer_) return;
    if (state_.auto_contour_step) state_.draw.contour_step_lux = state_.draw.scale.tick_step / 2.0;
    glViewport(0, 0, l.view_fb_width(), l.fb_height);
    glEnable(GL_DEPTH_TEST);
    const double aspect = static_cast<double>(l.view_width) / l.window_height;
    const glm::mat4 vp = glm::mat4(state_.camera.projection(aspect) * state_.camera.view());
    const glm::vec3 eye = glm::vec3(state_.camera.eye());
    room_renderer_->draw_faces(state_.draw, vp, eye);
    std::optional<double> plane;
    if (drag_.active() && state_.selected >= 0) plane = state_.scene.luminaires[static_cast<std::size_t>(state_.selected)].position[2];
    marker_renderer_->draw(markers_of(state_), plane, plan_bounds(state_.scene.room), vp);
    room_renderer_->draw_workplane(state_.draw, vp);
    glDisable(GL_DEPTH_TEST);
    glViewport(0, 0, l.fb_width, l.fb_height);
  }

  void save() {
    try {
      save_scene(state_.scene, state_.save_path);
      state_.save_message = "saved " + state_.save_path;
    } catch (const Error& e) {
      state_.save_message = e.what();
    }
  }

  /// One frame: input, panel, 3D view, ImGui; leaves the picture in the back buffer.
  Layout frame() {
    window_.begin_imgui_frame();
    const Layout l = make_layout(window_);
    handle_mouse(l);
    if (!room_renderer_) {
      ImGui::SetNextWindowPos(ImVec2(20.0f, 20.0f));
      ImGui::Begin("starting", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoTitleBar);
      ImGui::Text("computing the first update on %s ...", state_.device_name.c_str());
      if (!state_.compute_error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", state_.compute_error.c_str());
      ImGui::End();
    } else {
      const PanelActions a = draw_panel(state_, l.panel_x, l.panel_width, static_cast<float>(l.window_height));
      if (a.luminaires_changed) request_update();
      if (a.save) save();
      if (a.reset_camera) {
        camera_preset_ = (camera_preset_ + 1) % 2;
        state_.camera = camera_preset_ == 0 ? cutaway_camera(state_.scene.room, l.view_width, l.window_height)
                                            : inside_camera(state_.scene.room);
      }
    }
    draw_scene(l);
    window_.render_imgui();
    return l;
  }

  int screenshot() {
    // ImGui lays out a new window over its first frames; the third one is settled.
    Layout l;
    for (int i = 0; i < 3; ++i) {
      wait_events(0.0);
      l = frame();
      if (i < 2) window_.swap();
    }
    write_back_buffer_png(options_.screenshot_path, l.fb_width, l.fb_height);
    if (!options_.probes_path.empty()) write_probes(options_.probes_path, state_, l);
    std::printf("screenshot: %s (%d x %d), %s, last update %.1f ms on %s\n", options_.screenshot_path.c_str(), l.fb_width,
                l.fb_height, state_.scene.name.c_str(), state_.timings.wall_ms, state_.device_name.c_str());
    return 0;
  }

  /// `--benchmark-drag N`: moves luminaire 0 around an ellipse in its plane, one update per
  /// frame, as a drag does, waiting for each (so none is dropped), and prints the medians.
  void benchmark_drag() {
    window_.set_vsync(false);
    finish_uploads_ = true;
    const PlanBounds b = plan_bounds(state_.scene.room);
    const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1), rx = 0.35 * (b.x1 - b.x0), ry = 0.35 * (b.y1 - b.y0);
    LuminaireSpec& lum = state_.scene.luminaires.at(0);
    const Vec3 start = lum.position;
    constexpr int k_warmup = 3;
    std::vector<double> wall, engine_total, kernel, reduction, solve, readback, upload, frame_ms;
    for (int k = 0; k < k_warmup + options_.benchmark_drag; ++k) {
      const double a = 2.0 * 3.14159265358979323846 * k / std::max(1, options_.benchmark_drag);
      lum.position = clamp_luminaire_position(state_.scene, {cx + rx * std::cos(a), cy + ry * std::sin(a), start[2]}, lum.position);
      const auto t0 = Clock::now();
      request_update();
      take(worker_->wait_for(last_request_));
      if (!state_.compute_error.empty()) throw RuntimeError("benchmark update failed: " + state_.compute_error);
      wait_events(0.0);
      frame();
      glFinish();
      window_.swap();
      if (k < k_warmup) continue;
      const StageTimings& t = state_.results->timing;
      wall.push_back(state_.timings.wall_ms);
      engine_total.push_back(t.total_ms);
      kernel.push_back(t.direct_kernel_ms);
      reduction.push_back(t.reduction_ms);
      solve.push_back(t.solve_ms);
      readback.push_back(t.readback_ms);
      upload.push_back(state_.timings.upload_ms);
      frame_ms.push_back(ms_since(t0));
    }
    lum.position = start;
    const Results& r = *state_.results;
    std::size_t texels = 0;
    for (const FaceResult& f : r.faces) texels += f.grid.texel_count();
    std::printf("benchmark-drag: %s, %zu luminaires, %zu texels (texel %.3f m), %d updates of luminaire 0 on %s\n",
                state_.scene.name.c_str(), state_.scene.luminaires.size(), texels, state_.scene.texel_size,
                options_.benchmark_drag, state_.device_name.c_str());
    std::printf("  median ms: update %.2f (engine total %.2f: kernel %.2f, reduction %.2f, solve %.3f, readback %.2f), "
                "GL upload %.2f, update + upload %.2f, whole frame %.2f\n",
                median(wall), median(engine_total), median(kernel), median(reduction), median(solve), median(readback), median(upload),
                median(wall) + median(upload), median(frame_ms));
    std::printf("  update range ms: min %.2f, max %.2f\n", *std::min_element(wall.begin(), wall.end()),
                *std::max_element(wall.begin(), wall.end()));
    std::fflush(stdout);
    finish_uploads_ = false;
    window_.set_vsync(true);
    if (options_.screenshot_path.empty()) return;
    request_update();  // back to the scene's pose for the screenshot
    take(worker_->wait_for(last_request_));
  }

  ViewerOptions options_;
  Window window_;
  ViewerState state_;
  std::unique_ptr<ComputeWorker> worker_;
  std::unique_ptr<RoomRenderer> room_renderer_;
  std::unique_ptr<MarkerRenderer> marker_renderer_;
  std::uint64_t last_request_ = 0;
  PlaneDrag drag_;
  bool orbiting_ = false, panning_ = false, finish_uploads_ = false;
  int camera_preset_ = 0;
};

}  // namespace

int run_viewer(const ViewerOptions& options) {
  Scene scene = load_scene(options.scene_path);  // a bad scene is reported before any window opens
  Viewer viewer(options, std::move(scene));
  return viewer.run();
}

}  // namespace luxgrid::viewer
