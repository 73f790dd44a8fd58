// A parameter sweep with the luxgrid library: how the working-plane illuminance, its uniformity
// and the utilance of a 6 x 4 x 3 m room change with the spacing of a 2 x 2 luminaire grid.
//
// The scene is built in code. One Engine serves the whole sweep: set_luminaire_pose only
// rewrites the luminaire table on the device, so each further point costs one direct kernel
// launch, the reductions and the 4 x 4 Basic Method solve.
//
//   sweep                       the sweep, luminaires I(gamma) = 1000 cos(gamma) cd
//   sweep --photometry F.ies    the sweep with the luminaires of an IES/LDT file
//   sweep --scene S.json        the same figures for one scene file only
//   sweep --device SPEC         the OpenCL device (index, cpu, gpu or part of the name)
#include <luxgrid/luxgrid.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr double k_pi = 3.14159265358979323846;
constexpr double k_luminaire_height_m = 2.8;
constexpr double k_first_spacing_m = 1.0;
constexpr double k_last_spacing_m = 3.0;
constexpr int k_spacing_steps = 5;

struct Options {
  std::string scene_file;
  std::string photometry_file;
  std::string device;
};

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw luxgrid::InputError(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--scene") o.scene_file = value();
    else if (arg == "--photometry") o.photometry_file = value();
    else if (arg == "--device") o.device = value();
    else throw luxgrid::InputError("unknown argument '" + arg + "' (usage: sweep [--scene FILE.json | --photometry FILE] [--device SPEC])");
  }
  if (!o.scene_file.empty() && !o.photometry_file.empty())
    throw luxgrid::InputError("--scene and --photometry exclude each other");
  return o;
}

// A rotationally symmetric downlight, I(gamma) = 1000 cos(gamma) cd for gamma <= 90 degrees
// and nothing upwards: pi * 1000 lm.
luxgrid::Photometry cosine_downlight() {
  std::vector<double> gamma_deg;
  std::vector<double> candela;
  for (int g = 0; g <= 90; g += 5) {
    gamma_deg.push_back(g);
    candela.push_back(g == 90 ? 0.0 : 1000.0 * std::cos(g * k_pi / 180.0));
  }
  return luxgrid::photometry_from_table({0.0}, std::move(gamma_deg), std::move(candela), "cosine-1000cd");
}

// Photometric centres of the 2 x 2 grid, centred in the room, `spacing_m` apart in x and y.
std::vector<luxgrid::Vec3> grid_positions(const luxgrid::Room& room, double spacing_m) {
  std::vector<luxgrid::Vec3> positions;
  for (int ix = 0; ix < 2; ++ix)
    for (int iy = 0; iy < 2; ++iy)
      positions.push_back({room.length / 2 + (ix - 0.5) * spacing_m, room.width / 2 + (iy - 0.5) * spacing_m,
                           k_luminaire_height_m});
  return positions;
}

luxgrid::Scene sweep_scene(std::shared_ptr<const luxgrid::Photometry> photometry, const std::string& photometry_path,
                           double spacing_m) {
  luxgrid::Scene scene;
  scene.name = "sweep";
  scene.room = {6.0, 4.0, 3.0};
  scene.workplane_height = 0.85;
  scene.luminaire_plane_height = k_luminaire_height_m;
  scene.reflectance.ceiling = 0.8;
  scene.reflectance.frieze = 0.55;
  scene.reflectance.walls = 0.55;
  scene.reflectance.workplane = 0.4;
  scene.maintenance_factor = 0.8;
  scene.texel_size = 0.05;
  for (const luxgrid::Vec3& position : grid_positions(scene.room, spacing_m)) {
    luxgrid::LuminaireSpec luminaire;
    luminaire.photometry_path = photometry_path;
    luminaire.photometry = photometry;
    luminaire.position = position;
    scene.luminaires.push_back(luminaire);
  }
  return scene;
}

void print_header(const char* first_column) {
  std::printf("%-12s %22s %22s %22s\n", first_column, "workplane_mean_lux", "uniformity_u0", "utilance");
}

int run_scene_file(const Options& o) {
  luxgrid::EngineOptions engine_options;
  engine_options.device = o.device;
  luxgrid::Engine engine(luxgrid::load_scene(o.scene_file), engine_options);
  const luxgrid::Results r = engine.compute();
  std::printf("# %s on %s (indirect: %s)\n", r.scene_name.c_str(), r.device.c_str(), r.indirect_mode.c_str());
  print_header("scene");
  // Full precision: scripts/check-embed compares these with the CLI's summary.json.
  std::printf("%-12s %22.17g %22.17g %22.17g\n", r.scene_name.c_str(), r.workplane.mean_lux, r.workplane.uniformity_u0,
              r.utilance);
  return 0;
}

int run_sweep(const Options& o) {
  std::shared_ptr<const luxgrid::Photometry> photometry;
  std::string photometry_path;
  if (o.photometry_file.empty()) {
    photometry = std::make_shared<const luxgrid::Photometry>(cosine_downlight());
    photometry_path = "cosine-1000cd";
  } else {
    photometry = std::make_shared<const luxgrid::Photometry>(luxgrid::read_photometry_file(o.photometry_file));
    photometry_path = o.photometry_file;
  }

  luxgrid::EngineOptions engine_options;
  engine_options.device = o.device;
  luxgrid::Engine engine(sweep_scene(photometry, photometry_path, k_first_spacing_m), engine_options);
  std::printf("# luxgrid %s: 6 x 4 x 3 m room, 2 x 2 luminaires (%s) at z = %.2f m, on %s\n",
              luxgrid::k_version_string, photometry_path.c_str(), k_luminaire_height_m, engine.device_name().c_str());
  print_header("spacing_m");

  const luxgrid::Room room = engine.scene().room;
  for (int step = 0; step < k_spacing_steps; ++step) {
    const double spacing_m =
        k_first_spacing_m + (k_last_spacing_m - k_first_spacing_m) * step / (k_spacing_steps - 1);
    const std::vector<luxgrid::Vec3> positions = grid_positions(room, spacing_m);
    for (std::size_t i = 0; i < positions.size(); ++i) engine.set_luminaire_pose(i, positions[i], {0.0, 0.0, 0.0});
    const luxgrid::Results r = engine.compute();
    std::printf("%-12.2f %22.6f %22.8f %22.8f\n", spacing_m, r.workplane.mean_lux, r.workplane.uniformity_u0, r.utilance);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse_options(argc, argv);
    return o.scene_file.empty() ? run_sweep(o) : run_scene_file(o);
  } catch (const luxgrid::Error& e) {
    std::fprintf(stderr, "sweep: error: %s\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sweep: error: internal error: %s\n", e.what());
    return 1;
  }
}
