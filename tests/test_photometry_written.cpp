// Distributions written by the tests themselves, in every format, symmetry and photometric type,
// checked against closed-form flux; and hostile input, checked for the line of the error.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "luxgrid/error.hpp"
#include "luxgrid/photometry.hpp"
#include "support/temp_dir.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::vector<double> range(double first, double last, double step) {
  std::vector<double> out;
  const int n = static_cast<int>(std::lround((last - first) / step));
  for (int i = 0; i <= n; ++i) out.push_back(first + i * step);
  return out;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

/// An IES LM-63 file written from a function I(h, v) (for type C: I(C, gamma)).
struct Ies {
  std::string version = "IESNA:LM-63-2002";  // "" = LM-63-1986 (free text header)
  std::vector<std::string> header = {"[TEST] written by test_photometry_written", "[MANUFAC] luxgrid"};
  std::string tilt = "TILT=NONE";
  std::string tilt_data;
  std::string lamps = "1";
  std::string lumens = "2000";
  std::string multiplier = "1";
  int type = 1;
  int units = 2;
  double width = 0.5, length = 0.25, height = 0.0;
  std::string ballast = "1", ballast_lamp = "1";
  std::vector<double> v = range(0, 180, 5);
  std::vector<double> h = {0};
  std::function<double(double, double)> cd = [](double, double) { return 100.0; };
  std::string sep = " ";
  std::string eol = "\n";
  std::string tail;

  std::string text() const {
    std::string s;
    if (!version.empty()) s += version + eol;
    for (const auto& line : header) s += line + eol;
    s += tilt + eol;
    if (!tilt_data.empty()) s += tilt_data + eol;
    s += lamps + sep + lumens + sep + multiplier + sep + std::to_string(v.size()) + sep +
         std::to_string(h.size()) + sep + std::to_string(type) + sep + std::to_string(units) + sep +
         num(width) + sep + num(length) + sep + num(height) + eol;
    s += ballast + sep + ballast_lamp + sep + "50" + eol;
    for (std::size_t i = 0; i < v.size(); ++i) s += num(v[i]) + (i + 1 < v.size() ? sep : eol);
    for (std::size_t i = 0; i < h.size(); ++i) s += num(h[i]) + (i + 1 < h.size() ? sep : eol);
    for (double hh : h) {
      for (std::size_t i = 0; i < v.size(); ++i) s += num(cd(hh, v[i])) + (i + 1 < v.size() ? sep : eol);
    }
    return s + tail;
  }
};

/// An EULUMDAT file written from I(C, gamma) in cd/klm.
struct Ldt {
  int isym = 0;
  int mc = 24;
  std::vector<double> g = range(0, 180, 5);
  int n_sets = 1;
  std::string lamps = "1";
  double flux = 2000.0;
  double conversion = 1.0;
  double lorl = 100.0;
  std::function<double(double, double)> cd_per_klm = [](double, double) { return 100.0; };
  bool equidistant_g = true;
  // Fields 16-21: luminous length or diameter (along C90), width b1 (along C0; 0 = circular),
  // heights at C0, C90, C180, C270, in mm.
  std::string luminous = "500\n250\n0\n0\n0\n0\n";

  std::string text() const {
    std::ostringstream s;
    s << "luxgrid test\n1\n" << isym << "\n" << mc << "\n" << num(360.0 / mc) << "\n" << g.size() << "\n"
      << (equidistant_g ? num(g[1] - g[0]) : "0") << "\nreport\nluminaire\nnumber\nfile.ldt\ndate\n"
      << "600\n300\n50\n" << luminous << "100\n" << num(lorl) << "\n" << num(conversion) << "\n0\n"
      << n_sets << "\n";
    for (int i = 0; i < n_sets; ++i) {
      s << (i == 0 ? lamps : "2") << "\nLED\n" << num(i == 0 ? flux : 3000.0) << "\n3000\n1B\n20\n";
    }
    for (int i = 0; i < 10; ++i) s << "0.5\n";
    std::vector<double> c;
    for (int i = 0; i < mc; ++i) c.push_back(i * 360.0 / mc);
    for (double x : c) s << num(x) << "\n";
    for (double x : g) s << num(x) << "\n";
    // Isym 3 stores the planes Mc1 = 3 Mc/4 + 1 .. Mc1 + Mc/2 (1-based, modulo Mc): C270
    // through C0 to C90.
    std::size_t first = 0;
    std::size_t count = c.size();
    if (isym == 1) count = 1;
    if (isym == 2) count = mc / 2 + 1;
    if (isym == 3) first = 3 * mc / 4, count = mc / 2 + 1;
    if (isym == 4) count = mc / 4 + 1;
    for (std::size_t k = first; k < first + count; ++k) {
      const std::size_t i = k % c.size();
      for (double gg : g) s << num(cd_per_klm(c[i], gg)) << "\n";
    }
    return s.str();
  }
};

luxgrid::Photometry ies(const Ies& spec) { return luxgrid::parse_ies(spec.text(), "t.ies", "."); }
double flux(const luxgrid::Photometry& p) { return luxgrid::integrate_flux(p).total_lm; }

/// The message of the InputError that `f` throws ("" if none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const luxgrid::InputError& e) {
    return e.what();
  }
  return "";
}

// ---- Isotropic: the bilinear integral of a constant is exact, so 4 pi I to rounding ----

TEST(WrittenIes, IsotropicEveryVersionAndSymmetry) {
  const std::vector<std::pair<std::string, std::string>> versions = {
      {"", "IES LM-63-1986"},
      {"IESNA91", "IES LM-63-1991"},
      {"IESNA:LM-63-1995", "IES LM-63-1995"},
      {"IESNA:LM-63-2002", "IES LM-63-2002"},
      {"IES:LM-63-2019", "IES LM-63-2019"},
      {"IESNA:  LM-63-1995", "IES LM-63-1995"}};
  const std::vector<std::pair<std::vector<double>, std::string>> layouts = {
      {{0}, "rotational"},
      {range(0, 90, 15), "quadrant"},
      {range(0, 180, 22.5), "c0-c180"},
      {range(90, 270, 10), "c90-c270"},
      {range(0, 360, 30), "none"},
      {range(0, 350, 10), "none"},
      {{0, 2.5, 5, 10, 20, 45, 90}, "quadrant"}};  // irregular
  for (const auto& [line, format] : versions) {
    for (const auto& [h, symmetry] : layouts) {
      Ies spec;
      spec.version = line;
      if (line.empty()) spec.header = {"ACME lamp co.", "free text line"};
      spec.h = h;
      const auto p = ies(spec);
      SCOPED_TRACE(format + " " + symmetry);
      EXPECT_EQ(p.format, format);
      EXPECT_EQ(p.symmetry, symmetry);
      EXPECT_EQ(p.n_c, static_cast<int>(h.size()));
      EXPECT_EQ(p.n_gamma, 37);
      EXPECT_NEAR(flux(p), 4.0 * kPi * 100.0, 1e-9 * 4.0 * kPi * 100.0);
      EXPECT_DOUBLE_EQ(p.intensity_cd(123.4, 56.7), 100.0);
    }
  }
}

TEST(WrittenIes, FactorsMultiply) {
  Ies spec;
  spec.version = "IESNA:LM-63-2002";
  spec.multiplier = "2.5";
  spec.ballast = "0.9";
  spec.ballast_lamp = "0.8";
  const auto p = ies(spec);
  EXPECT_NEAR(p.max_cd(), 100.0 * 2.5 * 0.9 * 0.8, 1e-9);
  // LM-63-2019: the second ballast-line number is the file generation type, not a factor.
  spec.version = "IES:LM-63-2019";
  spec.ballast_lamp = "1.10000";
  EXPECT_NEAR(ies(spec).max_cd(), 100.0 * 2.5 * 0.9, 1e-9);
}

// ---- Outside the measured gamma range: 0 cd, with no ramp ----

TEST(WrittenIes, UnmeasuredGammaRangeIsDark) {
  // 100 cd from 0 to 90 on a 5 degree grid, nothing measured above. By hand:
  // 2 pi * 100 * integral_0^{pi/2} sin g dg = 2 pi * 100 * (cos 0 - cos 90) = 200 pi
  // = 628.3185307 lm, all of it below the horizontal.
  Ies spec;
  spec.v = range(0, 90, 5);
  const auto p = ies(spec);
  const double expected = 628.3185307179587;
  EXPECT_NEAR(flux(p), expected, 1e-12 * expected);
  const auto split = luxgrid::integrate_flux(p);
  EXPECT_NEAR(split.downward_lm, expected, 1e-12 * expected);
  EXPECT_EQ(split.upward_lm, 0.0);
  EXPECT_EQ(p.measured_gamma_deg[0], 0.0);
  EXPECT_EQ(p.measured_gamma_deg[1], 90.0);
  // The last measured angle is lit; right after it, and one old "ramp step" on, nothing.
  EXPECT_DOUBLE_EQ(p.intensity_cd(0, 90), 100.0);
  EXPECT_EQ(p.intensity_cd(0, 90.0 + 1e-9), 0.0);
  EXPECT_EQ(p.intensity_cd(0, 92.5), 0.0);
  EXPECT_EQ(p.intensity_cd(200, 150), 0.0);
  // Rated 2000 lm: dlor = 628.3185 / 2000 = 0.3141593 (= pi / 10), ulor 0, lor = dlor.
  const auto j = nlohmann::json::parse(luxgrid::photometry_to_json(p));
  EXPECT_NEAR(j.at("dlor").get<double>(), kPi / 10.0, 1e-12);
  EXPECT_EQ(j.at("ulor").get<double>(), 0.0);
  EXPECT_NEAR(j.at("lor").get<double>(), kPi / 10.0, 1e-12);
  EXPECT_NEAR(j.at("luminaire_lumens").get<double>(), expected, 1e-9);

  // Upward only (90..180): the mirror case, 200 pi lm above the horizontal, none below.
  spec.v = range(90, 180, 5);
  const auto up = ies(spec);
  EXPECT_NEAR(flux(up), expected, 1e-12 * expected);
  EXPECT_EQ(luxgrid::integrate_flux(up).downward_lm, 0.0);
  EXPECT_DOUBLE_EQ(up.intensity_cd(0, 90), 100.0);
  EXPECT_EQ(up.intensity_cd(0, 90.0 - 1e-9), 0.0);
  EXPECT_EQ(up.intensity_cd(0, 87.5), 0.0);
  const auto ju = nlohmann::json::parse(luxgrid::photometry_to_json(up));
  EXPECT_EQ(ju.at("dlor").get<double>(), 0.0);
  EXPECT_NEAR(ju.at("ulor").get<double>(), kPi / 10.0, 1e-12);
}

TEST(WrittenIes, TableInsideTheSphereIntegratesOverItsOwnRangeOnly) {
  // 100 cd from 30 to 120 (both ends inside the sphere): 2 pi * 100 * (cos 30 - cos 120)
  // = 200 pi (0.8660254 + 0.5) = 858.2991 lm; below the horizontal 200 pi cos 30 = 544.1398 lm,
  // above 200 pi * 0.5 = 314.1593 lm.
  Ies spec;
  spec.v = range(30, 120, 7.5);
  const auto p = ies(spec);
  const auto split = luxgrid::integrate_flux(p);
  EXPECT_NEAR(split.total_lm, 200.0 * kPi * (std::sqrt(3.0) / 2.0 + 0.5), 1e-9);
  EXPECT_NEAR(split.downward_lm, 200.0 * kPi * std::sqrt(3.0) / 2.0, 1e-9);
  EXPECT_NEAR(split.upward_lm, 100.0 * kPi, 1e-9);
  EXPECT_EQ(p.intensity_cd(10, 29.99), 0.0);
  EXPECT_DOUBLE_EQ(p.intensity_cd(10, 30), 100.0);
  EXPECT_DOUBLE_EQ(p.intensity_cd(10, 120), 100.0);
  EXPECT_EQ(p.intensity_cd(10, 120.01), 0.0);

  // A slope that the old ramp would have carried on: I = 100 + g (g in degrees) from 0 to 90,
  // exact under linear interpolation. By hand, with g in radians and 180/pi per radian:
  // 2 pi [100 * integral_0^{pi/2} sin g dg + (180/pi) integral_0^{pi/2} g sin g dg]
  // = 2 pi [100 + (180/pi) * (sin g - g cos g)|_0^{pi/2}] = 2 pi (100 + 180/pi) = 200 pi + 360
  // = 988.3185 lm.
  spec.v = range(0, 90, 15);
  spec.cd = [](double, double g) { return 100.0 + g; };
  const auto slope = ies(spec);
  EXPECT_NEAR(flux(slope), 200.0 * kPi + 360.0, 1e-9);
  EXPECT_DOUBLE_EQ(slope.intensity_cd(45, 90), 190.0);
  EXPECT_EQ(slope.intensity_cd(45, 90.001), 0.0);
}

TEST(WrittenIes, CosineLobeGivesPiI0) {
  // I = I0 cos(gamma) below the horizon, 0 above, on a 0.5 deg grid. Linear interpolation of
  // cos errs by at most h^2/8 * I0, so the flux errs by at most 2 pi * h^2/8 * I0, i.e. a
  // relative h^2/4 of pi I0.
  const double step = 0.5;
  const double i0 = 1000.0;
  Ies spec;
  spec.v = range(0, 90, step);
  spec.h = range(0, 90, 30);
  spec.cd = [i0](double, double g) { return i0 * std::cos(g * kDeg); };
  const auto p = ies(spec);
  const double h = step * kDeg;
  EXPECT_NEAR(flux(p), kPi * i0, kPi * i0 * h * h / 4.0);
  EXPECT_GT(flux(p), kPi * i0 * (1.0 - h * h / 4.0));
}

TEST(WrittenIes, AbsolutePhotometryAndJson) {
  Ies spec;
  spec.lumens = "-1";
  spec.lamps = "3";
  const auto p = ies(spec);
  EXPECT_FALSE(p.rated_lumens);
  EXPECT_FALSE(p.lumens_per_lamp);
  EXPECT_EQ(p.lamps, 3);
  const auto j = nlohmann::json::parse(luxgrid::photometry_to_json(p));
  const std::set<std::string> keys = {"file", "format", "photometric_type", "n_c", "n_gamma", "symmetry",
                                      "c_range_deg", "gamma_range_deg", "lamps", "lumens_per_lamp",
                                      "rated_lumens", "luminaire_lumens", "lor", "dlor", "ulor", "max_cd",
                                      "multiplier", "tilt", "luminous_opening_m", "warnings"};
  std::set<std::string> got;
  for (auto it = j.begin(); it != j.end(); ++it) got.insert(it.key());
  EXPECT_EQ(got, keys);
  EXPECT_TRUE(j["lumens_per_lamp"].is_null());
  EXPECT_TRUE(j["rated_lumens"].is_null());
  EXPECT_TRUE(j["lor"].is_null());
  EXPECT_NEAR(j["dlor"].get<double>(), 0.5, 1e-12);  // fractions of the luminaire lumens
  EXPECT_NEAR(j["ulor"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(j["photometric_type"], "C");
  EXPECT_EQ(j["tilt"], "NONE");
  EXPECT_TRUE(j["warnings"].is_array());
  EXPECT_NE(luxgrid::photometry_to_text(p).find("absolute"), std::string::npos);

  spec.lumens = "2000";
  spec.lamps = "2";
  const auto r = nlohmann::json::parse(luxgrid::photometry_to_json(ies(spec)));
  EXPECT_EQ(r["rated_lumens"].get<double>(), 4000.0);
  EXPECT_EQ(r["lumens_per_lamp"].get<double>(), 2000.0);
  EXPECT_NEAR(r["lor"].get<double>(), 4.0 * kPi * 100.0 / 4000.0, 1e-12);
  EXPECT_NEAR(r["dlor"].get<double>(), 2.0 * kPi * 100.0 / 4000.0, 1e-12);
}

TEST(WrittenIes, OpeningFeetAndMetres) {
  Ies spec;
  spec.units = 1;
  spec.width = 2.0;
  spec.length = -1.0;
  spec.height = 0.5;
  auto p = ies(spec);
  EXPECT_DOUBLE_EQ(p.luminous_opening_m.width, 2.0 * 0.3048);
  EXPECT_DOUBLE_EQ(p.luminous_opening_m.length, -0.3048);
  EXPECT_DOUBLE_EQ(p.luminous_opening_m.height, 0.5 * 0.3048);
  spec.units = 2;
  p = ies(spec);
  EXPECT_DOUBLE_EQ(p.luminous_opening_m.width, 2.0);
}

// The opening as a shape (contract, "Luminaires of real size"): IES length along C0 and width
// along C90, negative for round; EULUMDAT length along C90 and width b1 along C0, b1 = 0 round.
TEST(WrittenIes, OpeningShapes) {
  const auto shape = [](double width, double length, double height) {
    Ies spec;
    spec.width = width;
    spec.length = length;
    spec.height = height;
    return luxgrid::luminous_opening_shape(ies(spec));
  };
  auto s = shape(0.15, 1.2, 0.0);
  EXPECT_EQ(s.shape, "rectangle");
  EXPECT_DOUBLE_EQ(s.length, 1.2);  // along the luminaire's x = C0
  EXPECT_DOUBLE_EQ(s.width, 0.15);
  s = shape(0.15, 1.2, 0.05);
  EXPECT_EQ(s.shape, "box");
  EXPECT_DOUBLE_EQ(s.height, 0.05);
  s = shape(-0.3, -0.3, 0.0);
  EXPECT_EQ(s.shape, "disk");
  EXPECT_DOUBLE_EQ(s.length, 0.3);
  EXPECT_DOUBLE_EQ(s.width, 0.3);
  s = shape(-0.2, -0.2, 0.4);
  EXPECT_EQ(s.shape, "cylinder");
  EXPECT_DOUBLE_EQ(s.height, 0.4);
  EXPECT_EQ(shape(0.0, 0.0, 0.0).shape, "point");
}

TEST(WrittenLdt, OpeningShapes) {
  Ldt spec;  // 500 mm along C90, b1 250 mm along C0
  auto s = luxgrid::luminous_opening_shape(luxgrid::parse_ldt(spec.text(), "t.ldt"));
  EXPECT_EQ(s.shape, "rectangle");
  EXPECT_DOUBLE_EQ(s.length, 0.25);  // along the luminaire's x = C0: b1
  EXPECT_DOUBLE_EQ(s.width, 0.5);
  spec.luminous = "300\n0\n0\n0\n0\n0\n";
  s = luxgrid::luminous_opening_shape(luxgrid::parse_ldt(spec.text(), "t.ldt"));
  EXPECT_EQ(s.shape, "disk");
  EXPECT_DOUBLE_EQ(s.length, 0.3);
  EXPECT_DOUBLE_EQ(s.width, 0.3);
  spec.luminous = "300\n0\n40\n40\n40\n40\n";
  s = luxgrid::luminous_opening_shape(luxgrid::parse_ldt(spec.text(), "t.ldt"));
  EXPECT_EQ(s.shape, "cylinder");
  EXPECT_DOUBLE_EQ(s.height, 0.04);
  // A box whose four luminous sides differ (fields 18-21: C0, C90, C180, C270): as tall as the
  // tallest, each side keeping its own height.
  spec.luminous = "500\n250\n30\n60\n0\n45\n";
  s = luxgrid::luminous_opening_shape(luxgrid::parse_ldt(spec.text(), "t.ldt"));
  EXPECT_EQ(s.shape, "box");
  EXPECT_DOUBLE_EQ(s.height, 0.06);
  EXPECT_DOUBLE_EQ(s.side_heights[0], 0.03);
  EXPECT_DOUBLE_EQ(s.side_heights[1], 0.06);
  EXPECT_DOUBLE_EQ(s.side_heights[2], 0.0);
  EXPECT_DOUBLE_EQ(s.side_heights[3], 0.045);
  spec.luminous = "0\n0\n0\n0\n0\n0\n";
  EXPECT_EQ(luxgrid::luminous_opening_shape(luxgrid::parse_ldt(spec.text(), "t.ldt")).shape, "point");
}

// ---- Layout quirks ----

TEST(WrittenIes, SeparatorsLineEndingsBomCtrlZ) {
  for (const std::string eol : {"\n", "\r\n", "\r"}) {
    for (const std::string sep : {" ", ",", "\n", " ,\t"}) {
      Ies spec;
      spec.eol = eol;
      spec.sep = sep == "\n" ? eol : sep;
      spec.h = range(0, 90, 45);
      const std::string text = "\xEF\xBB\xBF" + spec.text() + "\x1a";
      const auto p = luxgrid::parse_ies(text, "t.ies", ".");
      EXPECT_EQ(p.format, "IES LM-63-2002");
      EXPECT_NEAR(flux(p), 4.0 * kPi * 100.0, 1e-9 * 1300.0);
      EXPECT_EQ(p.warnings.size(), 1u);  // the Ctrl-Z
    }
  }
}

TEST(WrittenIes, KeywordsMoreAndStrayHeaderLines) {
  Ies spec;
  spec.header = {"[TEST] T1", "[OTHER] first part", "[MORE] second part", "GEOM=x.mgf",
                 "[LUMINAIRE] caf\xE9 \x81\x40"};
  const auto p = ies(spec);
  ASSERT_EQ(p.keywords.size(), 3u);
  EXPECT_EQ(p.keywords[1].first, "OTHER");
  EXPECT_EQ(p.keywords[1].second, "first part second part");
  EXPECT_EQ(p.keywords[2].second, "caf\xE9 \x81\x40");  // bytes kept as they are
}

TEST(WrittenIes, JsonIsValidUtf8ForLatin1Names) {
  Ies spec;
  auto p = luxgrid::parse_ies(spec.text(), "lamp\xE9.ies", ".");
  const auto j = nlohmann::json::parse(luxgrid::photometry_to_json(p));
  EXPECT_EQ(j["file"].get<std::string>(), "lamp\xC3\xA9.ies");
}

TEST(WrittenIes, NegativeCandelaIsClampedWithAWarning) {
  Ies spec;
  spec.cd = [](double, double g) { return g > 100 ? -1.0 : 100.0; };
  const auto p = ies(spec);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].find("negative"), std::string::npos);
  EXPECT_EQ(p.intensity_cd(0, 150), 0.0);
}

TEST(WrittenIes, DeclaredLumensDisagree) {
  Ies spec;
  spec.lumens = "500";  // 4 pi 100 = 1257 lm from a 500 lm lamp
  const auto p = ies(spec);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].find("declared lumens disagree"), std::string::npos);
}

// ---- Tilt ----

TEST(WrittenIes, TiltIncludeAppliesTheFactorAtZero) {
  Ies spec;
  spec.tilt = "TILT=INCLUDE";
  spec.tilt_data = "1\n3\n0 45 90\n0.8 0.9 1.0";
  auto p = ies(spec);
  EXPECT_EQ(p.tilt, "INCLUDE");
  EXPECT_NEAR(p.max_cd(), 80.0, 1e-12);
  // A table that brackets 0 is interpolated there.
  spec.tilt_data = "2\n2\n-10 10\n0.6 1.0";
  p = ies(spec);
  EXPECT_NEAR(p.max_cd(), 80.0, 1e-12);
}

TEST(WrittenIes, TiltFileRelativeToTheIesFile) {
  luxgrid::test::TempDir dir;
  dir.write("lamp.tlt", "1\n2\n0 90\n0.5 1\n");
  Ies spec;
  spec.tilt = "TILT=lamp.tlt";
  const auto path = dir.write("x.ies", spec.text());
  const auto p = luxgrid::read_photometry_file(path.string());
  EXPECT_EQ(p.tilt, "lamp.tlt");
  EXPECT_NEAR(p.max_cd(), 50.0, 1e-12);
  EXPECT_EQ(nlohmann::json::parse(luxgrid::photometry_to_json(p))["tilt"], "lamp.tlt");

  spec.tilt = "TILT=missing.tlt";
  const auto bad = dir.write("y.ies", spec.text());
  const std::string e = error_of([&] { luxgrid::read_photometry_file(bad.string()); });
  EXPECT_EQ(e.rfind(bad.string() + ":4: TILT file 'missing.tlt' not found", 0), 0u) << e;  // line 4: TILT=
}

// ---- Types A and B ----

struct TypeCase {
  int type;
  std::vector<double> h;
};

TEST(WrittenIes, TypesAAndBIsotropicAndCosineLobe) {
  // Lateral (H 0..90) and full (H -90..90) tables, V -90..90: the front hemisphere.
  for (const TypeCase& tc : {TypeCase{2, range(0, 90, 2.5)}, TypeCase{2, range(-90, 90, 2.5)},
                             TypeCase{3, range(0, 90, 2.5)}, TypeCase{3, range(-90, 90, 5)}}) {
    SCOPED_TRACE(tc.type);
    Ies spec;
    spec.type = tc.type;
    spec.h = tc.h;
    spec.v = range(-90, 90, 2.5);
    auto p = ies(spec);
    EXPECT_EQ(p.photometric_type, tc.type == 2 ? 'B' : 'A');
    EXPECT_EQ(p.symmetry, tc.h.front() == 0.0 ? "c0-c180" : "none");
    EXPECT_NEAR(flux(p), 2.0 * kPi * 100.0, 5e-4 * 2.0 * kPi * 100.0);
    // The beam axis H = V = 0 is gamma = 0.
    EXPECT_NEAR(p.intensity_cd(0, 0), 100.0, 1e-9);
    EXPECT_NEAR(p.intensity_cd(0, 120), 0.0, 1e-9);

    // I0 cos(angle from the beam axis) = I0 cos H cos V gives pi I0. Bilinear interpolation of
    // cos H cos V on a 1-deg table errs by about (h^2/8) per axis; 0.05 % covers it.
    spec.h = tc.h.front() == 0.0 ? range(0, 90, 1) : range(-90, 90, 1);
    spec.v = range(-90, 90, 1);
    spec.cd = [](double h, double v) { return 1000.0 * std::cos(h * kDeg) * std::cos(v * kDeg); };
    p = ies(spec);
    EXPECT_NEAR(flux(p), kPi * 1000.0, 5e-4 * kPi * 1000.0);
  }
}

TEST(WrittenIes, TypeBAxes) {
  // A narrow beam at V = +30 (H = 0) points to C = 0, gamma = 30; one at H = +30 to C = 90.
  Ies spec;
  spec.type = 2;
  spec.h = range(-90, 90, 2.5);
  spec.v = range(-90, 90, 2.5);
  spec.cd = [](double h, double v) { return (h == 0 && v == 30) ? 1000.0 : 0.0; };
  auto p = ies(spec);
  EXPECT_NEAR(p.intensity_cd(0, 30), 1000.0, 1e-6);
  EXPECT_NEAR(p.intensity_cd(180, 30), 0.0, 1e-6);
  spec.cd = [](double h, double v) { return (h == 30 && v == 0) ? 1000.0 : 0.0; };
  p = ies(spec);
  EXPECT_NEAR(p.intensity_cd(90, 30), 1000.0, 1e-6);
  // Type A is type B turned 90 deg counter-clockwise about z: H = +30 points to C = 180.
  spec.type = 3;
  p = ies(spec);
  EXPECT_NEAR(p.intensity_cd(180, 30), 1000.0, 1e-6);
}

// ---- EULUMDAT ----

TEST(WrittenLdt, IsotropicEveryIsym) {
  const char* names[] = {"none", "rotational", "c0-c180", "c90-c270", "quadrant"};
  const int stored[] = {24, 1, 13, 13, 7};
  for (int isym = 0; isym <= 4; ++isym) {
    SCOPED_TRACE(isym);
    Ldt spec;
    spec.isym = isym;
    spec.conversion = 1.5;
    const auto p = luxgrid::parse_ldt(spec.text(), "t.ldt");
    EXPECT_EQ(p.format, "EULUMDAT");
    EXPECT_EQ(p.symmetry, names[isym]);
    EXPECT_EQ(p.n_c, stored[isym]);
    EXPECT_EQ(p.n_gamma, 37);
    // 100 cd/klm x 1.5 x 2000 lm / 1000 = 300 cd everywhere.
    EXPECT_NEAR(p.max_cd(), 300.0, 1e-9);
    EXPECT_NEAR(flux(p), 4.0 * kPi * 300.0, 1e-9 * 4.0 * kPi * 300.0);
    ASSERT_TRUE(p.rated_lumens);
    EXPECT_EQ(*p.rated_lumens, 2000.0);
  }
}

TEST(WrittenLdt, AsymmetricPlanesExpandCorrectly) {
  // I depends on C: 100 + C/10 cd/klm. Mirror rules: Isym 2 I(C) = I(360 - C); Isym 3
  // I(C) = I(180 - C); Isym 4 both.
  Ldt spec;
  spec.flux = 1000.0;
  spec.mc = 24;
  spec.cd_per_klm = [](double c, double) { return 100.0 + c / 10.0; };
  spec.isym = 2;
  auto p = luxgrid::parse_ldt(spec.text(), "t.ldt");
  EXPECT_DOUBLE_EQ(p.intensity_cd(300, 40), p.intensity_cd(60, 40));
  EXPECT_DOUBLE_EQ(p.intensity_cd(60, 40), 106.0);
  // Isym 3 stores C270 .. C345, C0 .. C90 (the C0 side): C150 shows the stored C30, 103 cd, and
  // C210 the stored C330, 133 cd.
  spec.isym = 3;
  p = luxgrid::parse_ldt(spec.text(), "t.ldt");
  EXPECT_DOUBLE_EQ(p.intensity_cd(30, 40), p.intensity_cd(150, 40));
  EXPECT_DOUBLE_EQ(p.intensity_cd(330, 40), p.intensity_cd(210, 40));
  EXPECT_DOUBLE_EQ(p.intensity_cd(150, 40), 103.0);
  EXPECT_DOUBLE_EQ(p.intensity_cd(210, 40), 133.0);
  EXPECT_DOUBLE_EQ(p.intensity_cd(270, 40), 127.0);
  EXPECT_DOUBLE_EQ(p.intensity_cd(90, 40), 109.0);
  EXPECT_EQ(p.c_range_deg[0], 270.0);
  EXPECT_EQ(p.c_range_deg[1], 90.0);
  spec.isym = 4;
  p = luxgrid::parse_ldt(spec.text(), "t.ldt");
  EXPECT_DOUBLE_EQ(p.intensity_cd(120, 40), p.intensity_cd(60, 40));
  EXPECT_DOUBLE_EQ(p.intensity_cd(240, 40), p.intensity_cd(60, 40));
  EXPECT_DOUBLE_EQ(p.intensity_cd(300, 40), p.intensity_cd(60, 40));
}

TEST(WrittenLdt, Isym3KeepsTheSidesOfAnAsymmetricLuminaire) {
  // Isym 3 is symmetric to the C90-C270 plane, I(C) = I(180 - C), so C0 and C180 always carry
  // the same light; what an Isym 3 file can make asymmetric is +y (C90) against -y (C270).
  // Here the stored planes C270 .. C0 are dark and C15 .. C90 carry 100 cd/klm (x 1000 lm /
  // 1000 = 100 cd): all light goes to C in (0, 180), the +y side of the luminaire.
  Ldt spec;
  spec.isym = 3;
  spec.mc = 24;
  spec.flux = 1000.0;
  spec.g = {0, 180};
  spec.lorl = 57.6;  // 576 lm / 1000 lm, see the flux below
  spec.cd_per_klm = [](double c, double) { return c > 0.0 && c <= 90.0 ? 100.0 : 0.0; };
  const auto p = luxgrid::parse_ldt(spec.text(), "t.ldt");
  EXPECT_EQ(p.symmetry, "c90-c270");
  EXPECT_EQ(p.n_c, 13);
  EXPECT_EQ(p.c_range_deg[0], 270.0);
  EXPECT_EQ(p.c_range_deg[1], 90.0);
  for (double g : {0.0, 40.0, 90.0, 150.0}) {
    SCOPED_TRACE(g);
    EXPECT_DOUBLE_EQ(p.intensity_cd(90, g), 100.0);  // +y lit
    EXPECT_EQ(p.intensity_cd(270, g), 0.0);          // -y dark
    EXPECT_DOUBLE_EQ(p.intensity_cd(45, g), 100.0);
    EXPECT_DOUBLE_EQ(p.intensity_cd(135, g), 100.0);  // mirror of C45
    EXPECT_EQ(p.intensity_cd(0, g), 0.0);
    EXPECT_EQ(p.intensity_cd(180, g), 0.0);
    EXPECT_EQ(p.intensity_cd(225, g), 0.0);
    EXPECT_EQ(p.intensity_cd(315, g), 0.0);
    EXPECT_DOUBLE_EQ(p.intensity_cd(7.5, g), 50.0);  // half way up the C0 -> C15 edge
  }
  // By hand: integral of I over C is 100 cd * (150 deg of plateau C15..C165 + 2 ramps of 15 deg
  // at half height) = 100 * 165 deg = 100 * 2.8797933 rad; times integral_0^pi sin g dg = 2:
  // 100 * 165 * pi / 90 = 575.9587 lm.
  EXPECT_NEAR(flux(p), 100.0 * 165.0 * kPi / 90.0, 1e-9);
  EXPECT_TRUE(p.warnings.empty());
  const auto j = nlohmann::json::parse(luxgrid::photometry_to_json(p));
  EXPECT_EQ(j.at("c_range_deg"), nlohmann::json::array({270.0, 90.0}));
}

TEST(WrittenLdt, Isym3StoredAnglesMustRunFrom270To90) {
  // The C list of a file is C0 .. C345 as usual; the stored planes are read from index 3 Mc/4.
  // A file whose list does not reach 270 there is refused on the line of that angle.
  Ldt spec;
  spec.isym = 3;
  spec.mc = 24;
  std::string text = spec.text();
  // Lines 27 + 6 + 10 = 43 onwards hold the C angles (C0 on line 43): C270 is line 43 + 18.
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.at(42), "0");
  ASSERT_EQ(lines.at(60), "270");
  lines.at(60) = "260";
  std::string bad;
  for (const auto& l : lines) bad += l + "\n";
  const std::string e = error_of([&] { luxgrid::parse_ldt(bad, "t.ldt"); });
  EXPECT_EQ(e.rfind("t.ldt:61: ", 0), 0u) << e;
  EXPECT_NE(e.find("270..90"), std::string::npos) << e;
}

TEST(WrittenLdt, AbsoluteNonEquidistantPartialGammaAndLampSets) {
  Ldt spec;
  spec.isym = 1;
  spec.lamps = "-1";
  spec.n_sets = 2;
  spec.equidistant_g = false;
  spec.g = {0, 10, 20, 40, 60, 90, 120, 140};  // stops at 140 like demo_two_lamp_sets.ldt
  const auto p = luxgrid::parse_ldt(spec.text(), "t.ldt");
  EXPECT_FALSE(p.rated_lumens);
  EXPECT_EQ(p.lamps, 1);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_EQ(p.warnings[0], "file has 2 lamp sets; using set 1");
  // 200 cd over gamma 0..140 and nothing measured beyond: 2 pi I (1 - cos 140)
  // = 400 pi * 1.7660444 = 2219.2769 lm.
  const double expected = 2.0 * kPi * 200.0 * (1.0 - std::cos(140 * kDeg));
  EXPECT_NEAR(flux(p), expected, 1e-9 * expected);
  EXPECT_NEAR(expected, 2219.2769, 1e-4);
  EXPECT_DOUBLE_EQ(p.intensity_cd(0, 140), 200.0);
  EXPECT_EQ(p.intensity_cd(0, 141), 0.0);
}

// ---- photometry_from_table and the interpolation ----

TEST(Model, BilinearIsExactAtNodesOfAnIrregularGrid) {
  const std::vector<double> c = {0, 5, 7.5, 20, 90};
  const std::vector<double> g = {0, 1, 2.5, 10, 45, 90, 180};
  std::vector<double> cd;
  for (double cc : c) {
    for (double gg : g) cd.push_back(1.0 + cc * 3.0 + gg * gg);
  }
  const auto p = luxgrid::photometry_from_table(c, g, cd);
  EXPECT_EQ(p.symmetry, "quadrant");
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (std::size_t j = 0; j < g.size(); ++j) {
      EXPECT_EQ(p.intensity_cd(c[i], g[j]), cd[i * g.size() + j]);
    }
  }
  // Halfway in both: the mean of the four corners.
  const double mid = 0.25 * (cd[1 * 7 + 2] + cd[1 * 7 + 3] + cd[2 * 7 + 2] + cd[2 * 7 + 3]);
  EXPECT_NEAR(p.intensity_cd(6.25, 6.25), mid, 1e-12);
  // C modulo 360, gamma clamped.
  EXPECT_DOUBLE_EQ(p.intensity_cd(-355, 10), p.intensity_cd(5, 10));
  EXPECT_DOUBLE_EQ(p.intensity_cd(725, 10), p.intensity_cd(5, 10));
  EXPECT_DOUBLE_EQ(p.intensity_cd(5, 200), p.intensity_cd(5, 180));
  EXPECT_DOUBLE_EQ(p.intensity_cd(5, -3), p.intensity_cd(5, 0));
  // Symmetry: I(180 - C) = I(C).
  EXPECT_DOUBLE_EQ(p.intensity_cd(175, 10), p.intensity_cd(5, 10));
}

TEST(Model, TableErrorsAndScale) {
  EXPECT_NE(error_of([] { luxgrid::photometry_from_table({0}, {0, 90}, {1.0}); }), "");
  EXPECT_NE(error_of([] { luxgrid::photometry_from_table({0}, {90, 0}, {1.0, 1.0}); }), "");
  EXPECT_NE(error_of([] { luxgrid::photometry_from_table({0}, {0, 90}, {1.0, NAN}); }), "");
  EXPECT_NE(error_of([] { luxgrid::photometry_from_table({0, 45}, {0, 90}, {1, 1, 1, 1}); }), "");
  auto p = luxgrid::photometry_from_table({0}, {0, 180}, {10.0, 10.0});
  EXPECT_EQ(p.symmetry, "rotational");
  EXPECT_EQ(p.c_deg, (std::vector<double>{0, 360}));
  luxgrid::scale_candela(p, 2.0);
  EXPECT_NEAR(flux(p), 4.0 * kPi * 20.0, 1e-9);
  EXPECT_NE(error_of([&] { luxgrid::scale_candela(p, -1.0); }), "");
}

// ---- Hostile input: each error names the line of the offending token ----

/// The line number of an error "t.ies:N: ..." (0 when there is none).
int error_line(const std::string& message) {
  const auto colon = message.find(':');
  if (colon == std::string::npos) return 0;
  return std::atoi(message.c_str() + colon + 1);
}

TEST(Hostile, AbsurdCountsAreRefusedAtOnceAtTheirLine) {
  // Line 1 version, 2-3 keywords, 4 TILT, 5 the parameter line.
  Ies spec;
  std::string text = spec.text();
  const auto at = text.find("1 2000 1 37 1");
  ASSERT_NE(at, std::string::npos);
  const auto start = std::chrono::steady_clock::now();
  const std::string huge = text.substr(0, at) + "1 2000 1 2000000000 1" + text.substr(at + 13);
  std::string e = error_of([&] { luxgrid::parse_ies(huge, "t.ies", "."); });
  EXPECT_EQ(error_line(e), 5) << e;
  EXPECT_NE(e.find("2000000000"), std::string::npos);
  const std::string product = text.substr(0, at) + "1 2000 1 90000 90000" + text.substr(at + 13);
  e = error_of([&] { luxgrid::parse_ies(product, "t.ies", "."); });
  EXPECT_EQ(error_line(e), 5) << e;
  // Within the limits but far more than the file holds: refused before allocating, at the
  // line where the data end (the last line).
  const std::string more = text.substr(0, at) + "1 2000 1 90000 100" + text.substr(at + 13);
  e = error_of([&] { luxgrid::parse_ies(more, "t.ies", "."); });
  EXPECT_NE(e.find("expected 90000 vertical angles"), std::string::npos) << e;
  EXPECT_EQ(error_line(e), 9) << e;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(Hostile, TruncatedNanNonMonotonic) {
  Ies spec;  // line 5 parameters, 6 ballast, 7 vertical angles, 8 horizontal, 9 candela
  std::string text = spec.text();
  const std::string truncated = text.substr(0, text.size() - 20);
  std::string e = error_of([&] { luxgrid::parse_ies(truncated, "t.ies", "."); });
  EXPECT_EQ(error_line(e), 9) << e;
  EXPECT_NE(e.find("expected 37 candela values (1 x 37), found 32"), std::string::npos) << e;

  spec.cd = [](double, double g) { return g == 45 ? NAN : 1.0; };
  e = error_of([&] { ies(spec); });
  EXPECT_EQ(error_line(e), 9) << e;
  EXPECT_NE(e.find("not a finite number"), std::string::npos) << e;

  Ies mono;
  mono.v = {0, 10, 20, 15, 90};
  e = error_of([&] { ies(mono); });
  EXPECT_EQ(error_line(e), 7) << e;
  EXPECT_NE(e.find("not strictly ascending"), std::string::npos) << e;

  Ies layout;
  layout.h = {0, 45};
  e = error_of([&] { ies(layout); });
  EXPECT_EQ(error_line(e), 8) << e;

  Ies no_tilt;
  no_tilt.tilt = "NOTILT";
  e = error_of([&] { ies(no_tilt); });
  EXPECT_NE(e.find("no TILT= line"), std::string::npos) << e;

  Ies bad_type;
  bad_type.type = 4;
  e = error_of([&] { ies(bad_type); });
  EXPECT_EQ(error_line(e), 5) << e;
}

TEST(Hostile, LdtErrorsNameTheirLine) {
  Ldt spec;
  std::string text = spec.text();
  // Isym is line 3.
  std::string bad = text;
  bad.replace(bad.find("\n0\n24\n"), 6, "\n7\n24\n");
  std::string e = error_of([&] { luxgrid::parse_ldt(bad, "t.ldt"); });
  EXPECT_EQ(e.rfind("t.ldt:3: ", 0), 0u) << e;
  // Truncated intensities: the data end on the last line.
  const std::string truncated = text.substr(0, text.size() - 12);
  e = error_of([&] { luxgrid::parse_ldt(truncated, "t.ldt"); });
  int lines = 0;
  for (char c : truncated) lines += c == '\n';
  EXPECT_EQ(error_line(e), lines) << e;
  EXPECT_NE(e.find("intensities"), std::string::npos) << e;
  // Too short to be EULUMDAT.
  e = error_of([] { luxgrid::parse_ldt("x\n1\n", "t.ldt"); });
  EXPECT_NE(e, "");
}

TEST(Hostile, GarbageNeverCrashes) {
  const std::vector<std::string> inputs = {"", "\xEF\xBB\xBF", "TILT=NONE", "TILT=INCLUDE\n1 99999999",
                                           "IESNA91\nTILT=NONE\n1 1 1 2 1 1 2 0 0 0 1 1 0 0 0 0 0 0",
                                           std::string(1000, '\r'), "TILT=NONE\n" + std::string(100, ',')};
  for (const auto& in : inputs) {
    EXPECT_NE(error_of([&] { luxgrid::parse_ies(in, "t.ies", "."); }), "") << in;
    EXPECT_NE(error_of([&] { luxgrid::parse_ldt(in, "t.ldt"); }), "") << in;
  }
}

}  // namespace
