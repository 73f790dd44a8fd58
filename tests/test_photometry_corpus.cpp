// Every real file of shared/photometry/real: well-formed ones parse, match MANIFEST.tsv, and
// integrate to the flux that an independent brute-force quadrature (written here) gives and,
// where the file is self-consistent, to the file's own declared figures. Malformed ones are
// refused with the line where they go wrong.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "luxgrid/error.hpp"
#include "luxgrid/photometry.hpp"

namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

const fs::path kCorpus = LUXGRID_REAL_PHOTOMETRY_DIR;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Lines of a file split on LF, CRLF or CR (1-based line i is result[i - 1]).
std::vector<std::string> file_lines(const std::string& bytes) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const char c = bytes[i];
    if (c == '\n' || c == '\r') {
      out.push_back(cur);
      cur.clear();
      if (c == '\r' && i + 1 < bytes.size() && bytes[i + 1] == '\n') ++i;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool blank(const std::string& s) {
  for (char c : s) {
    if (static_cast<unsigned char>(c) > 0x20) return false;
  }
  return true;
}

int last_nonblank_line(const std::string& bytes) {
  const auto lines = file_lines(bytes);
  for (int i = static_cast<int>(lines.size()); i >= 1; --i) {
    if (!blank(lines[i - 1])) return i;
  }
  return 0;
}

int line_containing(const std::string& bytes, const std::string& needle) {
  const auto lines = file_lines(bytes);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find(needle) != std::string::npos) return static_cast<int>(i) + 1;
  }
  return 0;
}

using Row = std::map<std::string, std::string>;

std::vector<Row> read_manifest() {
  std::vector<Row> rows;
  std::ifstream in(kCorpus / "MANIFEST.tsv");
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
      if (c == '\t') {
        out.push_back(cur);
        cur.clear();
      } else if (c != '\r') {
        cur += c;
      }
    }
    out.push_back(cur);
    return out;
  };
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = split(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    Row row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

bool is_malformed(const Row& row) {
  const std::string& notes = row.at("notes");
  return notes.find("MALFORMED") != std::string::npos ||
         notes.find("does not parse completely") != std::string::npos;
}

/// The line at which each malformed file goes wrong, worked out from its content.
int expected_error_line(const std::string& name, const std::string& bytes) {
  // A stray text line right after TILT=NONE: the first number it should hold is on it.
  if (name == "MDL-SDK__test_file_format_error.ies") return line_containing(bytes, "file format error");
  // Declares 3 horizontal angles but holds data for 2: the data end on the last line.
  if (name == "IESViewer360__test_rev-c00313a.ies") return last_nonblank_line(bytes);
  // Cut off inside the parameter line "1 50000 1 5".
  if (name == "ies_rescale__Truncated_Profile_-_01.IES") return line_containing(bytes, "1 50000 1 5");
  return -1;
}

/// Brute-force flux of the model: midpoint rule, 0.25 deg in C and 0.1 deg in gamma, with the
/// sin(gamma) weight. It uses only intensity_cd, not the closed-form integral.
double brute_force_flux(const luxgrid::Photometry& p) {
  const int nc = 1440;
  const int ng = 1800;
  const double dc = 2.0 * kPi / nc;
  const double dg = kPi / ng;
  double sum = 0.0;
  for (int ic = 0; ic < nc; ++ic) {
    const double c_deg = (ic + 0.5) * 360.0 / nc;
    for (int ig = 0; ig < ng; ++ig) {
      const double g = (ig + 0.5) * dg;
      sum += p.intensity_cd(c_deg, g * 180.0 / kPi) * std::sin(g);
    }
  }
  return sum * dc * dg;
}

std::string expected_format(const std::string& manifest_format) {
  if (manifest_format == "ldt") return "EULUMDAT";
  // "ies-1995" -> "IES LM-63-1995"
  return "IES LM-63-" + manifest_format.substr(4);
}

std::string expected_symmetry(const Row& row) {
  const std::string& range = row.at("horizontal_range");
  if (row.at("format") == "ldt") {
    // "... Isym=N ...": the digit after the key.
    const std::size_t at = range.find("Isym=");
    const int isym = at == std::string::npos || at + 5 >= range.size() ? -1 : range[at + 5] - '0';
    if (isym < 0 || isym > 4) ADD_FAILURE() << "MANIFEST range without Isym=0..4: " << range;
    const char* names[] = {"none", "rotational", "c0-c180", "c90-c270", "quadrant"};
    return isym < 0 || isym > 4 ? "?" : names[isym];
  }
  const bool type_c = row.at("photometric_type").rfind("C", 0) == 0;
  if (!type_c) return range == "0..90" ? "c0-c180" : "none";  // lateral symmetry of type A/B
  if (range == "0..0") return "rotational";
  if (range == "0..90") return "quadrant";
  if (range == "0..180") return "c0-c180";
  if (range == "90..270") return "c90-c270";
  return "none";
}

int expected_n_c(const Row& row) {
  if (row.at("format") == "ldt") {
    // "... N of M C planes stored ...": the number before " of ".
    const std::string& range = row.at("horizontal_range");
    const std::size_t of = range.find(" of ");
    std::size_t begin = of;
    while (begin != std::string::npos && begin > 0 && std::isdigit(static_cast<unsigned char>(range[begin - 1]))) --begin;
    if (of == std::string::npos || begin == of || range.find("C planes stored", of) == std::string::npos) {
      ADD_FAILURE() << "MANIFEST range without 'N of M C planes stored': " << range;
      return -1;
    }
    return std::stoi(range.substr(begin, of - begin));
  }
  return std::stoi(row.at("n_horizontal"));
}

class Corpus : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::is_directory(kCorpus) || !fs::exists(kCorpus / "MANIFEST.tsv")) {
      GTEST_SKIP() << "real photometry corpus not found at " << kCorpus
                   << " (set LUXGRID_REAL_PHOTOMETRY_DIR)";
    }
  }
};

TEST_F(Corpus, ManifestListsEveryFile) {
  std::set<std::string> listed;
  for (const auto& row : read_manifest()) listed.insert(row.at("file"));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    const std::string name = entry.path().filename().string();
    if (name == "MANIFEST.tsv") continue;
    ++files;
    EXPECT_TRUE(listed.count(name)) << name << " is not in MANIFEST.tsv";
  }
  EXPECT_EQ(files, static_cast<int>(listed.size()));
}

TEST_F(Corpus, MalformedFilesAreRefusedWithTheirLine) {
  int malformed = 0;
  for (const auto& row : read_manifest()) {
    if (!is_malformed(row)) continue;
    ++malformed;
    const fs::path path = kCorpus / row.at("file");
    const std::string bytes = slurp(path);
    SCOPED_TRACE(row.at("file"));
    try {
      luxgrid::read_photometry_file(path.string());
      ADD_FAILURE() << "accepted a malformed file";
    } catch (const luxgrid::InputError& e) {
      const std::string message = e.what();
      const std::string prefix = path.string() + ":";
      ASSERT_EQ(message.rfind(prefix, 0), 0u) << message;
      const int line = std::stoi(message.substr(prefix.size()));
      const int expected = expected_error_line(row.at("file"), bytes);
      if (expected > 0) {
        EXPECT_EQ(line, expected) << message;
      } else {
        EXPECT_GT(line, 0) << message;
      }
    }
  }
  EXPECT_GE(malformed, 3);
}

TEST_F(Corpus, WellFormedFilesParseAndIntegrate) {
  int parsed = 0;
  for (const auto& row : read_manifest()) {
    if (is_malformed(row)) continue;
    const fs::path path = kCorpus / row.at("file");
    SCOPED_TRACE(row.at("file"));
    luxgrid::Photometry p;
    ASSERT_NO_THROW(p = luxgrid::read_photometry_file(path.string()));
    ++parsed;
    EXPECT_EQ(p.file, path.string());
    EXPECT_EQ(p.format, expected_format(row.at("format")));
    EXPECT_EQ(p.photometric_type, row.at("format") == "ldt" ? 'C' : row.at("photometric_type")[0]);
    EXPECT_EQ(p.n_gamma, std::stoi(row.at("n_vertical")));
    EXPECT_EQ(p.n_c, expected_n_c(row));
    EXPECT_EQ(p.symmetry, expected_symmetry(row));

    // The model's invariants.
    ASSERT_GE(p.c_deg.size(), 2u);
    EXPECT_EQ(p.c_deg.front(), 0.0);
    EXPECT_EQ(p.c_deg.back(), 360.0);
    EXPECT_EQ(p.gamma_deg.front(), 0.0);
    EXPECT_EQ(p.gamma_deg.back(), 180.0);
    EXPECT_EQ(p.candela.size(), p.c_deg.size() * p.gamma_deg.size());

    const double exact = luxgrid::integrate_flux(p).total_lm;
    const double brute = brute_force_flux(p);
    EXPECT_NEAR(exact, brute, 0.005 * brute) << "closed-form flux vs brute-force quadrature";

    // The JSON is valid UTF-8 and carries the same figure.
    const auto j = nlohmann::json::parse(luxgrid::photometry_to_json(p));
    EXPECT_NEAR(j.at("luminaire_lumens").get<double>(), exact, 1e-9 * exact);
  }
  EXPECT_GE(parsed, 40);
}

/// Declared figures of the files whose declarations agree with their own candela data.
TEST_F(Corpus, FluxAgreesWithTheFilesOwnDeclarations) {
  auto read = [](const std::string& name) {
    return luxgrid::read_photometry_file((kCorpus / name).string());
  };
  auto flux = [](const luxgrid::Photometry& p) { return luxgrid::integrate_flux(p).total_lm; };
  auto keyword = [](const luxgrid::Photometry& p, const std::string& key) {
    for (const auto& [k, v] : p.keywords) {
      if (k == key) return std::stod(v);
    }
    ADD_FAILURE() << "no keyword " << key;
    return 0.0;
  };
  // Relative photometry normalised to the lamp lumens (LOR 1): 1000 lm, 1 lamp.
  {
    const auto p = read("eulumdat-rs__S01.01.02.354_MAXWELL-8-T4_LUXEON_5050_Square_with_glass-MEASURED_IESNA.ies");
    ASSERT_TRUE(p.rated_lumens);
    EXPECT_DOUBLE_EQ(*p.rated_lumens, 1000.0);
    EXPECT_NEAR(flux(p), 1000.0, 5.0);
  }
  // 2 x 3430 lm, multiplier 6.86 = total klm: the data integrate to the rated 6860 lm.
  {
    const auto p = read("ILS20__BACnet.ies");
    ASSERT_TRUE(p.rated_lumens);
    EXPECT_DOUBLE_EQ(*p.rated_lumens, 6860.0);
    EXPECT_NEAR(flux(p), 6860.0, 0.005 * 6860.0);
  }
  // Multiplier = lumens / 1000 (candela per klm): integrates to the 2140 lm lamp.
  {
    const auto p = read("ILS20__el-d2022.ies");
    EXPECT_NEAR(flux(p), 2140.0, 0.005 * 2140.0);
  }
  // Converter output normalised to its 13172.61 lm lamp.
  {
    const auto p = read("unity-graphics__16.ies");
    EXPECT_NEAR(flux(p), 13172.61, 0.005 * 13172.61);
  }
  // Absolute photometry with the flux in [_ABSOLUTELUMENS] (9217, 5834, 532, 828 lm; and 9573 lm
  // for the type-B flood, which checks the type B -> C conversion against the maker's figure).
  for (const char* name : {"CU-calc-IES__1.IES", "CU-calc-IES__2.IES", "CU-calc-IES__7.IES", "CU-calc-IES__8.IES",
                           "ies_rescale__Type_B_-_04.ies"}) {
    SCOPED_TRACE(name);
    const auto p = read(name);
    EXPECT_FALSE(p.rated_lumens);
    EXPECT_FALSE(p.lumens_per_lamp);
    const double declared = keyword(p, "_ABSOLUTELUMENS");
    EXPECT_NEAR(flux(p), declared, 0.005 * declared);
  }
  // EULUMDAT: the LORL field (line 23, percent of the set-1 lamp flux on line 29).
  for (const auto& row : read_manifest()) {
    if (row.at("format") != "ldt") continue;
    SCOPED_TRACE(row.at("file"));
    const std::string bytes = slurp(kCorpus / row.at("file"));
    std::string text = bytes;
    if (text.rfind("\xEF\xBB\xBF", 0) == 0) text = text.substr(3);
    const auto lines = file_lines(text);
    const double lorl = std::stod(lines.at(22));
    const double set1_flux = std::stod(lines.at(28));
    const auto p = read(row.at("file"));
    EXPECT_NEAR(flux(p) / set1_flux, lorl / 100.0, 0.015);
  }
}

TEST_F(Corpus, WarningsNameWhatIsOdd) {
  auto warnings_of = [](const std::string& name) {
    return luxgrid::read_photometry_file((kCorpus / name).string()).warnings;
  };
  auto has = [](const std::vector<std::string>& w, const std::string& needle) {
    for (const auto& s : w) {
      if (s.find(needle) != std::string::npos) return true;
    }
    return false;
  };
  // Declared 1790 lm, data integrate to ~2832 lm.
  EXPECT_TRUE(has(warnings_of("ILS20__NDNN74022.ies"), "declared lumens disagree"));
  EXPECT_TRUE(has(warnings_of("eulumdat-rs__TILT_TEST_SYNTHETIC.ies"), "declared lumens disagree"));
  // 'END' after the candela data; a Ctrl-Z at the end of a DOS file.
  EXPECT_TRUE(has(warnings_of("unity-graphics__13.ies"), "trailing"));
  EXPECT_TRUE(has(warnings_of("cl-ies__test.ies"), "Ctrl-Z"));
  EXPECT_TRUE(has(warnings_of("eulumdat-rs__demo_two_lamp_sets.ldt"), "file has 2 lamp sets; using set 1"));
  EXPECT_TRUE(has(warnings_of("eulumdat-analysis__sample_03.ldt"), "file has 2 lamp sets; using set 1"));
  // Consistent files carry no flux warning.
  EXPECT_FALSE(has(warnings_of("ILS20__BACnet.ies"), "disagree"));
  EXPECT_FALSE(has(warnings_of("CU-calc-IES__1.IES"), "disagree"));
  EXPECT_FALSE(has(warnings_of("rtpal__TECTON_C_42927238_STD_LEO_.LDT"), "disagree"));
}

TEST_F(Corpus, SpecificFields) {
  auto read = [](const std::string& name) {
    return luxgrid::read_photometry_file((kCorpus / name).string());
  };
  {
    // Units feet: opening 1.24 ft square.
    const auto p = read("LuxCore__ASA_15M_R2.ies");
    EXPECT_NEAR(p.luminous_opening_m.width, 1.24 * 0.3048, 1e-12);
    EXPECT_NEAR(p.luminous_opening_m.length, 1.24 * 0.3048, 1e-12);
    EXPECT_EQ(p.c_range_deg[1], 180.0);
  }
  {
    const auto p = read("eulumdat-rs__TILT_TEST_SYNTHETIC.ies");
    EXPECT_EQ(p.tilt, "INCLUDE");
  }
  {
    // Horizontal angles 90..270: c90-c270 symmetry, I(C) = I(180 - C).
    const auto p = read("ies-light-simulator__02a7562c650498ebb301153dbbf59207.ies");
    EXPECT_EQ(p.c_range_deg[0], 90.0);
    for (double g : {10.0, 45.0, 80.0}) {
      EXPECT_DOUBLE_EQ(p.intensity_cd(0.0, g), p.intensity_cd(180.0, g));
      EXPECT_DOUBLE_EQ(p.intensity_cd(30.0, g), p.intensity_cd(150.0, g));
      EXPECT_DOUBLE_EQ(p.intensity_cd(300.0, g), p.intensity_cd(240.0, g));
    }
  }
  {
    // EULUMDAT Isym 3: the stored planes are C270 .. C0 .. C90 of its C0 .. C345 list.
    const auto p = read("rtpal__LINETIK-S_42184482.LDT");
    EXPECT_EQ(p.c_range_deg[0], 270.0);
    EXPECT_EQ(p.c_range_deg[1], 90.0);
    for (double g : {10.0, 45.0, 135.0}) {
      EXPECT_DOUBLE_EQ(p.intensity_cd(30.0, g), p.intensity_cd(150.0, g));
      EXPECT_DOUBLE_EQ(p.intensity_cd(300.0, g), p.intensity_cd(240.0, g));
    }
    // The raw blocks: after 42 header lines, 24 C angles and 37 gamma angles, block k (37 values
    // in cd/klm, times 7650 lm / 1000) is the plane C = 270 + 15 k (mod 360).
    const auto lines = file_lines(slurp(kCorpus / "rtpal__LINETIK-S_42184482.LDT"));
    const std::size_t data = 42 + 24 + 37;
    for (int k : {0, 3, 6, 9, 12}) {
      const double c = std::fmod(270.0 + 15.0 * k, 360.0);
      SCOPED_TRACE(c);
      for (int ig : {0, 10, 18, 30}) {
        const double raw = std::stod(lines.at(data + static_cast<std::size_t>(37 * k + ig)));
        EXPECT_NEAR(p.intensity_cd(c, 5.0 * ig), raw * 7.65, 1e-9 * (1.0 + raw));
      }
    }
  }
  {
    // EULUMDAT absolute photometry (lamp count -1), Ityp 1 / Isym 1.
    const auto p = read("eulumdat-analysis__sample_17.ldt");
    EXPECT_FALSE(p.rated_lumens);
    EXPECT_EQ(p.lamps, 1);
    EXPECT_EQ(p.symmetry, "rotational");
    const auto j = nlohmann::json::parse(luxgrid::photometry_to_json(p));
    EXPECT_TRUE(j.at("lor").is_null());
    EXPECT_TRUE(j.at("rated_lumens").is_null());
  }
  {
    // Non-UTF-8 bytes in keyword values are kept; the JSON stays valid UTF-8.
    const auto p = read("tbcarus-ies__Medium.ies");
    const auto j = nlohmann::json::parse(luxgrid::photometry_to_json(p));
    EXPECT_EQ(j.at("format"), "IES LM-63-1995");
  }
}

// The table of eulumdat-rs__TILT_TEST_SYNTHETIC.ies stops at 90 with 100 cd there. Its lumens are
// the integral of its own table (multiplier 1, tilt factor 1.00 at 0 degrees, one plane), and
// nothing above the horizontal: a ramp over one more 22.5 degree step used to add
// 2 pi * 100 (1 - cos h) / h = 121.8 lm of invented uplight (3348.6 lm, ulor 0.12).
TEST_F(Corpus, TiltTestLumensAreItsOwnTableOnly) {
  const auto p = luxgrid::read_photometry_file((kCorpus / "eulumdat-rs__TILT_TEST_SYNTHETIC.ies").string());
  // The file's vertical angles and candela values, as it lists them.
  const double g_deg[] = {0.0, 22.5, 45.0, 67.5, 90.0};
  const double cd[] = {1000.0, 900.0, 700.0, 400.0, 100.0};
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(p.intensity_cd(0.0, g_deg[i]), cd[i]);
  // Reference: a 2 million point midpoint rule of 2 pi * integral_0^{pi/2} I(g) sin g dg, with
  // I the piecewise linear interpolation of those five values written out here (not the
  // model's lookup). Its error is below 1e-9 relative; the exact bilinear integral must agree.
  const int n = 2000000;
  const double h = 0.5 * kPi / n;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double g = (k + 0.5) * h;
    const double deg = g * 180.0 / kPi;
    const int i = std::min(static_cast<int>(deg / 22.5), 3);
    const double t = (deg - g_deg[i]) / 22.5;
    sum += (cd[i] + (cd[i + 1] - cd[i]) * t) * std::sin(g);
  }
  const double reference = 2.0 * kPi * sum * h;
  EXPECT_NEAR(reference, 3226.85, 0.01);
  const auto flux = luxgrid::integrate_flux(p);
  EXPECT_NEAR(flux.total_lm, reference, 1e-7 * reference);
  EXPECT_EQ(flux.upward_lm, 0.0);
  EXPECT_EQ(p.intensity_cd(0.0, 90.5), 0.0);
  const auto j = nlohmann::json::parse(luxgrid::photometry_to_json(p));
  EXPECT_NEAR(j.at("luminaire_lumens").get<double>(), reference, 1e-7 * reference);
  EXPECT_EQ(j.at("ulor").get<double>(), 0.0);
  // Rated 1000 lm: dlor = lor = lumens / 1000.
  EXPECT_NEAR(j.at("dlor").get<double>(), reference / 1000.0, 1e-7 * reference / 1000.0);
  EXPECT_NEAR(j.at("lor").get<double>(), reference / 1000.0, 1e-7 * reference / 1000.0);
}

}  // namespace
