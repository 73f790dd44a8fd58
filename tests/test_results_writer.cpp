// The result files of a synthetic computation, read back and checked against the contract
// ("Results in OUTDIR", "Texel grid of a face", "Axes of the grids"). Every expected value is
// recomputed here from the contract's rules, not taken from the writer.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <luxgrid/io.hpp>
#include <luxgrid/error.hpp>
#include <luxgrid/results.hpp>

#include <array>
#include <algorithm>
#include <clocale>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <locale>
#include <sstream>
#include <string>
#include <vector>

#include "host/output/colormap.hpp"
#include "host/output/image_legend.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using luxgrid::Face;
using luxgrid::Vec3;
using json = nlohmann::json;

constexpr double k_length = 2.0, k_width = 1.0, k_height = 0.75, k_workplane = 0.5, k_texel = 0.25;

// The contract's grid of each face: origin (corner at u = v = 0), axes and extents.
struct ContractFace {
  Face face;
  Vec3 origin, u, v;
  double a, b;  // extent along u, along v
};

std::array<ContractFace, 7> contract_faces() {
  const Vec3 ex{1, 0, 0}, ey{0, 1, 0}, ez{0, 0, 1};
  return {{
      {Face::floor, {0, 0, 0}, ex, ey, k_length, k_width},
      {Face::ceiling, {0, 0, k_height}, ex, ey, k_length, k_width},
      {Face::wall_x0, {0, 0, 0}, ey, ez, k_width, k_height},
      {Face::wall_x1, {k_length, 0, 0}, ey, ez, k_width, k_height},
      {Face::wall_y0, {0, 0, 0}, ex, ez, k_length, k_height},
      {Face::wall_y1, {0, k_width, 0}, ex, ez, k_length, k_height},
      {Face::workplane, {0, 0, k_workplane}, ex, ey, k_length, k_width},
  }};
}

int cells(double extent) { return std::max(1, static_cast<int>(std::ceil(extent / k_texel - 1e-6))); }

Vec3 centre(const ContractFace& f, int iu, int iv) {
  const double du = f.a / cells(f.a), dv = f.b / cells(f.b);
  Vec3 c;
  for (int k = 0; k < 3; ++k)
    c[static_cast<std::size_t>(k)] = f.origin[static_cast<std::size_t>(k)] + (iu + 0.5) * du * f.u[static_cast<std::size_t>(k)] +
                                     (iv + 0.5) * dv * f.v[static_cast<std::size_t>(k)];
  return c;
}

float direct_at(const Vec3& c) { return static_cast<float>(c[0] + 10.0 * c[1] + 100.0 * c[2]); }
float indirect_of(Face f) { return 0.25f * static_cast<float>(static_cast<int>(f) + 1); }

luxgrid::Results synthetic_results(bool with_sensors) {
  luxgrid::Results r;
  r.scene_name = "synthetic-2x1";
  r.device = "test device (none)";
  r.indirect_mode = "basic";
  r.maintenance_factor = 0.8;
  const auto grids = luxgrid::make_face_grids(luxgrid::Room{k_length, k_width, k_height}, k_workplane, k_texel);
  const auto defs = contract_faces();
  r.faces.resize(7);
  for (std::size_t fi = 0; fi < 7; ++fi) {
    luxgrid::FaceResult& fr = r.faces[fi];
    fr.grid = grids[fi];
    const ContractFace& d = defs[fi];
    const int nu = cells(d.a), nv = cells(d.b);
    double sum = 0, mn = 1e300, mx = -1e300;
    for (int iv = 0; iv < nv; ++iv)
      for (int iu = 0; iu < nu; ++iu) {
        fr.direct_lux.push_back(direct_at(centre(d, iu, iv)));
        fr.indirect_lux.push_back(indirect_of(d.face));
        const double e = fr.total_lux(fr.direct_lux.size() - 1);
        sum += e;
        mn = std::min(mn, e);
        mx = std::max(mx, e);
      }
    fr.mean_lux = sum / (nu * nv);
    fr.min_lux = mn;
    fr.max_lux = mx;
    fr.direct_flux_lm = 1000.0 + static_cast<double>(fi);
  }
  for (std::size_t s = 0; s < 4; ++s) {
    auto& x = r.surfaces[s];
    x.area_m2 = 1.5 + static_cast<double>(s);
    x.direct_flux_lm = 100.0 / 3.0 + static_cast<double>(s);
    x.total_flux_lm = 200.0 / 7.0 + static_cast<double>(s);
    x.direct_lux = 0.1 + static_cast<double>(s);
    x.indirect_lux = 0.2 + static_cast<double>(s);
    x.mean_lux = 0.3 + static_cast<double>(s);
  }
  r.workplane = {123.456789012345, 50.5, 250.25, 0.409, 0.2018, 8, 4};
  if (with_sensors) {
    r.sensors.push_back({{"desk", {0.5, 0.25, 0.5}, {0, 0, 1}}, 300.125, 20.5});
    r.sensors.push_back({{"odd, \"name\"", {1.5, 0.5, 0.75}, {0, 0, -1}}, 1.0 / 3.0, 0.0});
  }
  r.luminaire_count = 3;
  r.luminaire_lumens = 4321.123456789;
  r.utilance = 0.612345678901;
  r.reflectance_used = {{"ceiling", 0.7}, {"frieze", 0.5}, {"walls", 0.5}, {"workplane", 0.19}};
  r.timing = {1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 0.0, 25.0};
  return r;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::vector<std::string> lines_of(const fs::path& p) {
  auto lines = split(read_text(p), '\n');
  EXPECT_TRUE(!lines.empty() && lines.back().empty()) << p << " must end with a newline";
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<std::string> channel_names;
  OIIO::TypeDesc format;
  std::vector<float> f;
  std::vector<unsigned char> u8;
};

Image read_image(const fs::path& p, bool as_float) {
  Image img;
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) {
    ADD_FAILURE() << "cannot open " << p << ": " << OIIO::geterror();
    return img;
  }
  const OIIO::ImageSpec& spec = in->spec();
  img.width = spec.width;
  img.height = spec.height;
  img.channels = spec.nchannels;
  img.channel_names = spec.channelnames;
  img.format = spec.format;
  const std::size_t n = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * static_cast<std::size_t>(img.channels);
  bool ok;
  if (as_float) {
    img.f.resize(n);
    ok = in->read_image(0, 0, 0, img.channels, OIIO::TypeDesc::FLOAT, img.f.data());
  } else {
    img.u8.resize(n);
    ok = in->read_image(0, 0, 0, img.channels, OIIO::TypeDesc::UINT8, img.u8.data());
  }
  EXPECT_TRUE(ok) << in->geterror();
  in->close();
  return img;
}

/// The contract's image layout, stated per face: pixel (x, y), y down, -> texel (iu, iv).
void expected_texel(Face f, int nu, int nv, int x, int y, int& iu, int& iv) {
  iv = nv - 1 - y;  // image up = +v for every face (+y for plans, +z for walls)
  switch (f) {
    case Face::wall_y0:  // seen from inside, looking -y: image right = -x = -u
    case Face::wall_x1:  // looking +x: image right = -y = -u
      iu = nu - 1 - x;
      break;
    default:  // plans: right = +x = +u; wall_y1 (looking +y): +x = +u; wall_x0 (looking -x): +y = +u
      iu = x;
      break;
  }
}

double srgb_to_linear(int c) {
  const double v = c / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}
double luminance(int r, int g, int b) {
  return 0.2126 * srgb_to_linear(r) + 0.7152 * srgb_to_linear(g) + 0.0722 * srgb_to_linear(b);
}

TEST(ResultsWriter, SummaryJsonHasEveryContractKey) {
  const luxgrid::Results r = synthetic_results(true);
  luxgrid::test::TempDir td;
  const fs::path out = td.path() / "nested" / "out";
  luxgrid::write_results(r, out.string());
  const json j = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(j, json::parse(luxgrid::results_summary_json(r)));

  EXPECT_EQ(j.at("format"), "luxgrid-results/1");
  EXPECT_EQ(j.at("scene"), "synthetic-2x1");
  EXPECT_EQ(j.at("device"), "test device (none)");
  EXPECT_EQ(j.at("indirect"), "basic");
  EXPECT_EQ(j.at("reflectance_used").size(), 4u);
  EXPECT_EQ(j.at("reflectance_used").at("workplane").get<double>(), 0.19);
  EXPECT_EQ(j.at("reflectance_used").at("ceiling").get<double>(), 0.7);
  EXPECT_EQ(j.at("maintenance_factor").get<double>(), 0.8);
  EXPECT_EQ(j.at("solver").at("method"), "none");
  EXPECT_EQ(j.at("solver").at("iterations").get<int>(), 0);
  EXPECT_TRUE(j.at("solver").at("converged").get<bool>());
  EXPECT_FALSE(j.contains("radiosity")) << "only in radiosity mode";
  EXPECT_EQ(j.at("warnings"), json::array());

  const char* surfaces[] = {"ceiling", "frieze", "walls", "workplane"};
  for (int s = 0; s < 4; ++s) {
    const json& x = j.at("surfaces").at(surfaces[s]);
    EXPECT_EQ(x.at("area_m2").get<double>(), 1.5 + s);
    EXPECT_EQ(x.at("direct_flux_lm").get<double>(), 100.0 / 3.0 + s);  // full double precision
    EXPECT_EQ(x.at("total_flux_lm").get<double>(), 200.0 / 7.0 + s);
    EXPECT_EQ(x.at("direct_lux").get<double>(), 0.1 + s);
    EXPECT_EQ(x.at("indirect_lux").get<double>(), 0.2 + s);
    EXPECT_EQ(x.at("mean_lux").get<double>(), 0.3 + s);
  }
  const json& wp = j.at("workplane");
  EXPECT_EQ(wp.at("mean_lux").get<double>(), 123.456789012345);
  EXPECT_EQ(wp.at("min_lux").get<double>(), 50.5);
  EXPECT_EQ(wp.at("max_lux").get<double>(), 250.25);
  EXPECT_EQ(wp.at("uniformity_u0").get<double>(), 0.409);
  EXPECT_EQ(wp.at("diversity_ud").get<double>(), 0.2018);
  EXPECT_EQ(wp.at("nu").get<int>(), 8);
  EXPECT_EQ(wp.at("nv").get<int>(), 4);

  for (const ContractFace& d : contract_faces()) {
    const std::string name(luxgrid::face_name(d.face));
    ASSERT_TRUE(j.at("faces").contains(name)) << name;
    const json& x = j.at("faces").at(name);
    const auto& fr = r.face(d.face);
    EXPECT_EQ(x.at("nu").get<int>(), cells(d.a)) << name;
    EXPECT_EQ(x.at("nv").get<int>(), cells(d.b)) << name;
    EXPECT_NEAR(x.at("area_m2").get<double>(), d.a * d.b, 1e-12) << name;
    EXPECT_EQ(x.at("mean_lux").get<double>(), fr.mean_lux) << name;
    EXPECT_EQ(x.at("min_lux").get<double>(), fr.min_lux) << name;
    EXPECT_EQ(x.at("max_lux").get<double>(), fr.max_lux) << name;
  }
  EXPECT_EQ(j.at("luminaires").at("count").get<int>(), 3);
  EXPECT_EQ(j.at("luminaires").at("luminaire_lumens").get<double>(), 4321.123456789);
  EXPECT_EQ(j.at("luminaires").at("items"), json::array()) << "a hand-made result set has no items";
  EXPECT_EQ(j.at("utilance").get<double>(), 0.612345678901);

  const json& t = j.at("timing_ms");
  EXPECT_EQ(t.at("total").get<double>(), 25.0);
  for (const char* k : {"upload", "direct_kernel", "reduction", "sensors", "readback", "solve", "indirect"})
    EXPECT_TRUE(t.contains(k)) << k;
  EXPECT_EQ(t.at("upload").get<double>(), 1.5);
  EXPECT_EQ(t.at("readback").get<double>(), 5.5);

  ASSERT_EQ(j.at("sensors").size(), 2u);
  EXPECT_EQ(j.at("sensors")[0].at("name"), "desk");
  EXPECT_EQ(j.at("sensors")[0].at("lux").get<double>(), 320.625);
  EXPECT_EQ(j.at("sensors")[1].at("name"), "odd, \"name\"");
  EXPECT_EQ(j.at("sensors")[1].at("direct_lux").get<double>(), 1.0 / 3.0);

  double max_total = 0;
  for (const auto& f : r.faces) max_total = std::max(max_total, f.max_lux);
  const json& cs = j.at("color_scale");
  EXPECT_EQ(cs.at("min_lux").get<double>(), 0.0);
  EXPECT_GE(cs.at("max_lux").get<double>(), max_total);
  EXPECT_LE(cs.at("max_lux").get<double>(), 1.5 * max_total);  // a rounded max, not a wild one
  EXPECT_EQ(cs.at("map"), "viridis");
}

TEST(ResultsWriter, CsvRowsAreTexelCentresVMajor) {
  const luxgrid::Results r = synthetic_results(true);
  luxgrid::test::TempDir td;
  const fs::path out = td.path() / "out";
  luxgrid::write_results(r, out.string());
  for (const ContractFace& d : contract_faces()) {
    const std::string name(luxgrid::face_name(d.face));
    const auto lines = lines_of(out / (name + ".csv"));
    const int nu = cells(d.a), nv = cells(d.b);
    ASSERT_EQ(lines.size(), static_cast<std::size_t>(nu * nv + 1)) << name;
    EXPECT_EQ(lines[0], "x,y,z,direct_lux,indirect_lux,lux") << name;
    for (int k = 0; k < nu * nv; ++k) {
      const int iu = k % nu, iv = k / nu;  // v-major
      const auto f = split(lines[static_cast<std::size_t>(k) + 1], ',');
      ASSERT_EQ(f.size(), 6u) << name << " row " << k;
      const Vec3 c = centre(d, iu, iv);
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(std::strtod(f[static_cast<std::size_t>(a)].c_str(), nullptr), c[static_cast<std::size_t>(a)], 1e-8)
            << name << " row " << k << " (iu " << iu << ", iv " << iv << ")";
      // Floats round-trip exactly (shortest representation, so >= the needed digits).
      const float dl = direct_at(c), il = indirect_of(d.face);
      EXPECT_EQ(std::strtof(f[3].c_str(), nullptr), dl) << name << " row " << k;
      EXPECT_EQ(std::strtof(f[4].c_str(), nullptr), il) << name << " row " << k;
      EXPECT_EQ(std::strtof(f[5].c_str(), nullptr), dl + il) << name << " row " << k;
    }
  }
  const auto s = lines_of(out / "sensors.csv");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], "name,x,y,z,nx,ny,nz,direct_lux,indirect_lux,lux");
  EXPECT_EQ(s[1], "desk,0.5,0.25,0.5,0,0,1,300.125,20.5,320.625");
  const std::string quoted = "\"odd, \"\"name\"\"\",";
  ASSERT_EQ(s[2].rfind(quoted, 0), 0u) << s[2];
  const auto rest = split(s[2].substr(quoted.size()), ',');
  ASSERT_EQ(rest.size(), 9u);
  EXPECT_EQ(rest[5], "-1");
  EXPECT_EQ(std::strtod(rest[6].c_str(), nullptr), 1.0 / 3.0);
}

TEST(ResultsWriter, NumbersIgnoreTheLocale) {
  // A German-style C++ locale (decimal comma, thousands dot), and the C locale too if installed.
  struct CommaPunct : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
    char do_thousands_sep() const override { return '.'; }
    std::string do_grouping() const override { return "\3"; }
  };
  const std::locale before = std::locale::global(std::locale(std::locale::classic(), new CommaPunct));
  const std::string c_before = std::setlocale(LC_NUMERIC, nullptr);
  std::setlocale(LC_NUMERIC, "de_DE.UTF-8");  // may be unavailable; then only the C++ locale varies
  luxgrid::test::TempDir td;
  const fs::path out = td.path() / "out";
  luxgrid::Results r = synthetic_results(false);
  r.faces[0].direct_lux[0] = 1234567.5f;
  std::string error;
  try {
    luxgrid::write_results(r, out.string());
  } catch (const std::exception& e) {
    error = e.what();
  }
  const std::string summary = luxgrid::results_summary_json(r);
  std::setlocale(LC_NUMERIC, c_before.c_str());
  std::locale::global(before);
  ASSERT_EQ(error, "");
  const auto lines = lines_of(out / "floor.csv");
  EXPECT_EQ(split(lines[1], ',').size(), 6u) << lines[1];
  EXPECT_EQ(split(lines[1], ',')[3], "1234567.5");
  EXPECT_TRUE(json::accept(summary));
  EXPECT_NE(summary.find("123.456789012345"), std::string::npos);
}

TEST(ResultsWriter, ExrRoundTripsWithContractOrientation) {
  const luxgrid::Results r = synthetic_results(false);
  luxgrid::test::TempDir td;
  const fs::path out = td.path() / "out";
  luxgrid::write_results(r, out.string());
  for (const ContractFace& d : contract_faces()) {
    const std::string name(luxgrid::face_name(d.face));
    const Image img = read_image(out / (name + ".exr"), true);
    const int nu = cells(d.a), nv = cells(d.b);
    ASSERT_EQ(img.width, nu) << name;
    ASSERT_EQ(img.height, nv) << name;
    ASSERT_EQ(img.channels, 1) << name;
    EXPECT_EQ(img.channel_names, std::vector<std::string>{"Y"}) << name;
    EXPECT_EQ(img.format, OIIO::TypeDesc::FLOAT) << name;
    for (int y = 0; y < nv; ++y)
      for (int x = 0; x < nu; ++x) {
        int iu = 0, iv = 0;
        expected_texel(d.face, nu, nv, x, y, iu, iv);
        const float want = direct_at(centre(d, iu, iv)) + indirect_of(d.face);
        const float got = img.f[static_cast<std::size_t>(y * nu + x)];
        EXPECT_EQ(std::memcmp(&got, &want, sizeof got), 0) << name << " pixel " << x << "," << y << ": " << got << " vs " << want;
      }
  }
  // The layout in words: the top-left pixel of...
  const auto top_left = [&](Face f) { return read_image(out / (std::string(luxgrid::face_name(f)) + ".exr"), true).f.at(0); };
  const auto at = [](Vec3 c, Face f) { return direct_at(c) + indirect_of(f); };
  // ...the floor (plan from above) is the texel at small x, large y;
  EXPECT_EQ(top_left(Face::floor), at({0.125, 0.875, 0.0}, Face::floor));
  EXPECT_EQ(top_left(Face::ceiling), at({0.125, 0.875, k_height}, Face::ceiling));
  EXPECT_EQ(top_left(Face::workplane), at({0.125, 0.875, k_workplane}, Face::workplane));
  // ...wall_y0 (seen from inside, looking -y: right = -x) is at the largest x and z;
  EXPECT_EQ(top_left(Face::wall_y0), at({1.875, 0.0, 0.625}, Face::wall_y0));
  // ...wall_y1 (looking +y: right = +x) at the smallest x, largest z;
  EXPECT_EQ(top_left(Face::wall_y1), at({0.125, k_width, 0.625}, Face::wall_y1));
  // ...wall_x0 (looking -x: right = +y) at the smallest y; wall_x1 (looking +x: right = -y) the largest.
  EXPECT_EQ(top_left(Face::wall_x0), at({0.0, 0.125, 0.625}, Face::wall_x0));
  EXPECT_EQ(top_left(Face::wall_x1), at({k_length, 0.875, 0.625}, Face::wall_x1));
}

TEST(ResultsWriter, PngShowsTheFaceOnTheSharedScaleWithAMonotonicLegend) {
  const luxgrid::Results r = synthetic_results(false);
  luxgrid::test::TempDir td;
  const fs::path out = td.path() / "out";
  luxgrid::write_results(r, out.string());
  const json j = json::parse(read_text(out / "summary.json"));
  double max_total = 0;
  for (const auto& f : r.faces) max_total = std::max(max_total, f.max_lux);
  const luxgrid::detail::ColorScale scale = luxgrid::detail::make_color_scale(max_total);
  ASSERT_EQ(j.at("color_scale").at("min_lux").get<double>(), 0.0);
  ASSERT_EQ(j.at("color_scale").at("max_lux").get<double>(), scale.max_lux);
  for (const ContractFace& d : contract_faces()) {
    const std::string name(luxgrid::face_name(d.face));
    const Image img = read_image(out / (name + ".png"), false);
    luxgrid::detail::FacePngLayout lay;
    const luxgrid::detail::Canvas canvas = luxgrid::detail::render_face_png(r.face(d.face), scale, &lay);
    ASSERT_EQ(img.channels, 3) << name;
    EXPECT_EQ(img.format, OIIO::TypeDesc::UINT8) << name;
    EXPECT_EQ(img.width, lay.canvas_width) << name;
    EXPECT_EQ(canvas.width(), lay.canvas_width) << name;
    EXPECT_EQ(img.height, lay.canvas_height) << name;
    EXPECT_GE(std::max(lay.image_width, lay.image_height), 400) << name;
    EXPECT_GT(lay.bar_x, lay.image_x + lay.image_width) << name << ": the legend sits right of the map";
    const int nu = cells(d.a), nv = cells(d.b);
    EXPECT_EQ(lay.image_width, nu * lay.pixel_scale);
    EXPECT_EQ(lay.image_height, nv * lay.pixel_scale);
    const auto px = [&](int x, int y) {
      const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * 3;
      return std::array<int, 3>{img.u8[i], img.u8[i + 1], img.u8[i + 2]};
    };
    // Every texel, at the centre of its magnified block, has the colour of its total on the
    // shared scale, in the contract's orientation.
    for (int y = 0; y < nv; ++y)
      for (int x = 0; x < nu; ++x) {
        int iu = 0, iv = 0;
        expected_texel(d.face, nu, nv, x, y, iu, iv);
        const double e = static_cast<double>(direct_at(centre(d, iu, iv))) + static_cast<double>(indirect_of(d.face));
        const auto want = luxgrid::detail::viridis(e / scale.max_lux);
        const auto got = px(lay.image_x + x * lay.pixel_scale + lay.pixel_scale / 2, lay.image_y + y * lay.pixel_scale + lay.pixel_scale / 2);
        EXPECT_EQ(got, (std::array<int, 3>{want.r, want.g, want.b})) << name << " pixel " << x << "," << y;
      }
    // The colour bar: luminance falls from the top (max) to the bottom (0).
    const int bx = lay.bar_x + lay.bar_width / 2;
    double prev = 2.0;
    for (int y = lay.bar_y; y < lay.bar_y + lay.bar_height; ++y) {
      const auto c = px(bx, y);
      const double lum = luminance(c[0], c[1], c[2]);
      EXPECT_LE(lum, prev + 1e-12) << name << " bar row " << y;
      prev = lum;
    }
    const auto top = px(bx, lay.bar_y), bottom = px(bx, lay.bar_y + lay.bar_height - 1);
    EXPECT_GT(luminance(top[0], top[1], top[2]), 10 * luminance(bottom[0], bottom[1], bottom[2])) << name;
    // Some dark text (labels) exists right of the bar and above the map.
    int ink_right = 0, ink_top = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const auto c = px(x, y);
        if (c[0] < 60 && c[1] < 60 && c[2] < 60) {
          if (x > lay.bar_x + lay.bar_width + 8) ++ink_right;
          if (y < lay.image_y - 30) ++ink_top;
        }
      }
    EXPECT_GT(ink_right, 100) << name << ": tick labels";
    EXPECT_GT(ink_top, 500) << name << ": title";
  }
}

TEST(ResultsWriter, ColourMapLuminanceRises) {
  double prev = -1, prev_coarse = -1;
  for (int i = 0; i <= 1024; ++i) {
    const auto c = luxgrid::detail::viridis(i / 1024.0);
    const double lum = luminance(c.r, c.g, c.b);
    EXPECT_GE(lum, prev) << "t = " << i / 1024.0;
    if (i % 32 == 0) {
      EXPECT_GT(lum, prev_coarse) << "t = " << i / 1024.0;
      prev_coarse = lum;
    }
    prev = lum;
  }
  const auto lo = luxgrid::detail::viridis(0.0), hi = luxgrid::detail::viridis(1.0);
  EXPECT_GT(luminance(hi.r, hi.g, hi.b), 40 * luminance(lo.r, lo.g, lo.b));
}

TEST(ResultsWriter, NiceScale) {
  const auto s = luxgrid::detail::make_color_scale(873.2);
  EXPECT_EQ(s.max_lux, 1000.0);
  EXPECT_EQ(s.tick_step, 200.0);
  const auto t = luxgrid::detail::make_color_scale(0.37);
  EXPECT_GE(t.max_lux, 0.37);
  EXPECT_LE(t.max_lux, 0.5);
  EXPECT_EQ(luxgrid::detail::format_fixed(t.ticks().back(), t.tick_decimals), "0.4");
  const auto z = luxgrid::detail::make_color_scale(0.0);
  EXPECT_EQ(z.max_lux, 1.0);
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(ResultsWriter, FailureThrowsAndLeavesNothingBehind) {
  const luxgrid::Results r = synthetic_results(true);
  luxgrid::test::TempDir td;
  td.write("blocker", "a regular file");
  // OUTDIR below a regular file.
  const fs::path out = td.path() / "blocker" / "out";
  try {
    luxgrid::write_results(r, out.string());
    FAIL() << "expected RuntimeError";
  } catch (const luxgrid::RuntimeError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cannot write results to '" + out.string() + "': ", 0), 0u) << e.what();
    EXPECT_EQ(e.exit_code(), 1);
  }
  // OUTDIR itself a regular file.
  EXPECT_THROW(luxgrid::write_results(r, (td.path() / "blocker").string()), luxgrid::RuntimeError);
  EXPECT_EQ(entries(td.path()), std::vector<std::string>{"blocker"});
  EXPECT_EQ(read_text(td.path() / "blocker"), "a regular file");
}

TEST(ResultsWriter, RewritingReplacesTheResultSet) {
  luxgrid::test::TempDir td;
  const fs::path out = td.path() / "out";
  luxgrid::write_results(synthetic_results(true), out.string());
  ASSERT_TRUE(fs::exists(out / "sensors.csv"));
  luxgrid::Results second = synthetic_results(false);
  second.scene_name = "second";
  second.faces[0].direct_lux[0] = 42.0f;
  luxgrid::write_results(second, out.string() + "/");  // a trailing slash names the same folder
  EXPECT_EQ(entries(td.path()), std::vector<std::string>{"out"}) << "no .tmp- or .old- folder left";
  EXPECT_FALSE(fs::exists(out / "sensors.csv")) << "a stale file of the old set";
  EXPECT_EQ(json::parse(read_text(out / "summary.json")).at("scene"), "second");
  EXPECT_EQ(split(lines_of(out / "floor.csv").at(1), ',').at(3), "42");
  EXPECT_EQ(entries(out).size(), 1u + 7u * 3u);

  // A folder that also holds the user's own files: those stay, the results are replaced.
  td.write("out/notes.txt", "mine");
  luxgrid::write_results(synthetic_results(true), out.string());
  EXPECT_EQ(read_text(out / "notes.txt"), "mine");
  EXPECT_TRUE(fs::exists(out / "sensors.csv"));
  EXPECT_EQ(json::parse(read_text(out / "summary.json")).at("scene"), "synthetic-2x1");
  luxgrid::write_results(second, out.string());
  EXPECT_FALSE(fs::exists(out / "sensors.csv"));
  EXPECT_EQ(read_text(out / "notes.txt"), "mine");
  EXPECT_EQ(entries(out).size(), 1u + 7u * 3u + 1u);
  EXPECT_EQ(entries(td.path()), std::vector<std::string>{"out"});
}

}  // namespace
