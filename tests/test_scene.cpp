// Scene loading and validation (contract: interfaces.md, "Scene file (JSON)").
// Every refused scene must be an InputError (exit 2) whose one-line message starts with
// "<file>: <JSON pointer>: ". Photometry comes from small IES files the tests write.
#include <luxgrid/error.hpp>
#include <luxgrid/scene.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>

#include "support/temp_dir.hpp"

namespace {

using luxgrid::InputError;
using luxgrid::Scene;
using nlohmann::json;
namespace fs = std::filesystem;

// Isotropic 79.577 cd = 1000 lm over the sphere; `lumens` -1 makes it absolute photometry.
std::string isotropic_ies(const std::string& lumens = "1000", double cd = 79.577) {
  const std::string c = std::to_string(cd);
  return "IESNA:LM-63-2002\n[TEST] isotropic test source\nTILT=NONE\n"
         "1 " + lumens + " 1 3 1 1 2 0 0 0\n1 1 0\n0 90 180\n0\n" + c + " " + c + " " + c + "\n";
}

class SceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir.write("lum/iso.ies", isotropic_ies());
    dir.write("lum/other.ies", isotropic_ies("2000", 159.155));
    dir.write("lum/absolute.ies", isotropic_ies("-1"));
    base = json::parse(R"({
      "room": {"length": 6.0, "width": 4.0, "height": 3.0},
      "reflectance": {"ceiling": 0.8, "walls": 0.5, "workplane": 0.2},
      "luminaires": [
        {"photometry": "lum/iso.ies", "position": [1.5, 1.0, 2.6]},
        {"photometry": "lum/iso.ies", "position": [4.5, 3.0, 2.6]}
      ],
      "sensors": [{"name": "desk", "position": [2.0, 1.5, 0.85], "normal": [0, 0, 1]}]
    })");
  }

  Scene parse(const json& j, const std::string& file = "office.json") const {
    return luxgrid::parse_scene(j.dump(), file, dir.path().string());
  }
  Scene parse_text(const std::string& text) const {
    return luxgrid::parse_scene(text, "office.json", dir.path().string());
  }

  /// The message of the InputError that parsing `text` throws ("" when none is thrown).
  std::string error_of_text(const std::string& text) const {
    try {
      parse_text(text);
    } catch (const InputError& e) {
      EXPECT_EQ(e.exit_code(), 2);
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      return m;
    }
    return "";
  }
  std::string error_of(const json& j) const { return error_of_text(j.dump()); }

  /// Asserts that `j` is refused with a message "office.json: POINTER: ..." and returns the reason.
  std::string expect_refused(const json& j, const std::string& pointer) const {
    const std::string m = error_of(j);
    const std::string prefix = "office.json: " + pointer + ": ";
    EXPECT_EQ(m.rfind(prefix, 0), 0u) << "expected prefix '" << prefix << "', message: '" << m << "'";
    return m.size() >= prefix.size() ? m.substr(prefix.size()) : m;
  }

  luxgrid::test::TempDir dir;
  json base;
};

// ---- The contract's example and the defaults --------------------------------------------------

TEST_F(SceneTest, ContractExampleLoadsWithDocumentedValues) {
  dir.write("luminaires/downlight.ies", isotropic_ies());
  const auto path = dir.write("office.json", R"({
  "format": "luxgrid-scene/1",
  "name": "office-6x4",
  "room": {"length": 6.0, "width": 4.0, "height": 3.0},
  "workplane_height": 0.85,
  "luminaire_plane_height": 2.6,
  "reflectance": {"ceiling": 0.8, "frieze": 0.55, "walls": 0.55, "workplane": 0.4},
  "maintenance_factor": 1.0,
  "texel_size": 0.05,
  "luminaires": [
    {"photometry": "luminaires/downlight.ies", "position": [1.5, 1.0, 2.6],
     "rotation_deg": [0, 0, 0], "flux_lm": null, "multiplier": 1.0}
  ],
  "sensors": [
    {"name": "desk", "position": [2.0, 1.5, 0.85], "normal": [0, 0, 1]}
  ]
})");
  const Scene s = luxgrid::load_scene(path.string());
  EXPECT_EQ(s.format, "luxgrid-scene/1");
  EXPECT_EQ(s.name, "office-6x4");
  EXPECT_EQ(s.source_file, path.string());
  EXPECT_DOUBLE_EQ(s.room.length, 6.0);
  EXPECT_DOUBLE_EQ(s.room.width, 4.0);
  EXPECT_DOUBLE_EQ(s.room.height, 3.0);
  EXPECT_DOUBLE_EQ(s.workplane_height, 0.85);
  ASSERT_TRUE(s.luminaire_plane_height);
  EXPECT_DOUBLE_EQ(*s.luminaire_plane_height, 2.6);
  EXPECT_DOUBLE_EQ(s.effective_luminaire_plane_height(), 2.6);
  EXPECT_DOUBLE_EQ(s.reflectance.ceiling, 0.8);
  EXPECT_EQ(s.reflectance.frieze, 0.55);
  EXPECT_DOUBLE_EQ(s.reflectance.walls, 0.55);
  EXPECT_EQ(s.reflectance.workplane, 0.4);
  EXPECT_FALSE(s.reflectance.floor);
  EXPECT_DOUBLE_EQ(s.maintenance_factor, 1.0);
  EXPECT_DOUBLE_EQ(s.texel_size, 0.05);
  EXPECT_EQ(s.indirect, luxgrid::IndirectMode::basic);
  EXPECT_DOUBLE_EQ(s.patch_size, 0.25);
  ASSERT_EQ(s.luminaires.size(), 1u);
  const auto& l = s.luminaires[0];
  EXPECT_EQ(l.photometry_path, "luminaires/downlight.ies");
  ASSERT_TRUE(l.photometry);
  ASSERT_TRUE(l.photometry->rated_lumens);
  EXPECT_DOUBLE_EQ(*l.photometry->rated_lumens, 1000.0);
  EXPECT_EQ(l.position, (luxgrid::Vec3{1.5, 1.0, 2.6}));
  EXPECT_EQ(l.rotation_deg, (luxgrid::Vec3{0, 0, 0}));
  EXPECT_FALSE(l.flux_lm);
  EXPECT_DOUBLE_EQ(l.multiplier, 1.0);
  EXPECT_DOUBLE_EQ(luxgrid::luminaire_candela_scale(l), 1.0);
  ASSERT_EQ(s.sensors.size(), 1u);
  EXPECT_EQ(s.sensors[0].name, "desk");
  EXPECT_EQ(s.sensors[0].position, (luxgrid::Vec3{2.0, 1.5, 0.85}));
  EXPECT_EQ(s.sensors[0].normal, (luxgrid::Vec3{0, 0, 1}));
  EXPECT_EQ(luxgrid::requested_texel_count(s.room, s.texel_size), 3 * 120 * 80 + 2 * 120 * 60 + 2 * 80 * 60);
}

TEST_F(SceneTest, DefaultsFollowTheContract) {
  json j = base;
  j.erase("sensors");
  j["luminaires"][1]["position"][2] = 2.4;
  const Scene s = parse(j, "some/dir/my-room.json");
  EXPECT_EQ(s.format, "luxgrid-scene/1");
  EXPECT_EQ(s.name, "my-room");  // the file stem
  EXPECT_DOUBLE_EQ(s.workplane_height, 0.85);
  EXPECT_FALSE(s.luminaire_plane_height);
  EXPECT_DOUBLE_EQ(s.effective_luminaire_plane_height(), 2.5);  // mean luminaire z
  EXPECT_DOUBLE_EQ(s.maintenance_factor, 1.0);
  EXPECT_DOUBLE_EQ(s.texel_size, 0.05);
  EXPECT_EQ(s.indirect, luxgrid::IndirectMode::basic);
  EXPECT_DOUBLE_EQ(s.patch_size, 0.25);
  EXPECT_EQ(s.luminaires[0].rotation_deg, (luxgrid::Vec3{0, 0, 0}));
  EXPECT_FALSE(s.luminaires[0].flux_lm);
  EXPECT_DOUBLE_EQ(s.luminaires[0].multiplier, 1.0);
  EXPECT_TRUE(s.sensors.empty());
}

TEST_F(SceneTest, FriezeDefaultsToWalls) {
  const Scene s = parse(base);
  EXPECT_FALSE(s.reflectance.frieze);  // absent: the walls value applies
  EXPECT_DOUBLE_EQ(s.reflectance.frieze.value_or(s.reflectance.walls), 0.5);
  json j = base;
  j["reflectance"]["frieze"] = nullptr;  // null is the same as absent
  EXPECT_FALSE(parse(j).reflectance.frieze);
  j["reflectance"]["frieze"] = 0.7;
  EXPECT_EQ(parse(j).reflectance.frieze, 0.7);
}

TEST_F(SceneTest, FloorOrWorkplaneReflectanceSuffices) {
  json j = base;
  j["reflectance"].erase("workplane");
  j["reflectance"]["floor"] = 0.2;
  const Scene s = parse(j);
  EXPECT_FALSE(s.reflectance.workplane);
  EXPECT_EQ(s.reflectance.floor, 0.2);
  j["reflectance"].erase("floor");
  EXPECT_EQ(expect_refused(j, "/reflectance"), "needs workplane or floor (at least one of them)");
}

TEST_F(SceneTest, SensorNormalIsNormalised) {
  json j = base;
  j["sensors"][0]["normal"] = {0, 3, 4};
  const Scene s = parse(j);
  EXPECT_NEAR(s.sensors[0].normal[0], 0.0, 1e-15);
  EXPECT_NEAR(s.sensors[0].normal[1], 0.6, 1e-15);
  EXPECT_NEAR(s.sensors[0].normal[2], 0.8, 1e-15);
  j["sensors"][0]["normal"] = {1e-300, 0, 0};
  EXPECT_EQ(parse(j).sensors[0].normal, (luxgrid::Vec3{1, 0, 0}));
  j["sensors"][0].erase("normal");
  EXPECT_EQ(parse(j).sensors[0].normal, (luxgrid::Vec3{0, 0, 1}));
}

TEST_F(SceneTest, IndirectModes) {
  EXPECT_EQ(luxgrid::indirect_mode_name(luxgrid::IndirectMode::basic), "basic");
  EXPECT_EQ(luxgrid::indirect_mode_name(luxgrid::IndirectMode::radiosity), "radiosity");
  json j = base;
  j["indirect"] = "radiosity";
  j["patch_size"] = 0.5;
  const Scene s = parse(j);
  EXPECT_EQ(s.indirect, luxgrid::IndirectMode::radiosity);
  EXPECT_DOUBLE_EQ(s.patch_size, 0.5);
  j["indirect"] = "Radiosity";
  EXPECT_EQ(expect_refused(j, "/indirect"), "must be \"basic\" or \"radiosity\" (got \"Radiosity\")");
}

// ---- Round trip -------------------------------------------------------------------------------

TEST_F(SceneTest, ScenetoJsonRoundTrips) {
  json j = base;
  j["name"] = "round trip";
  j["workplane_height"] = 0.75;
  j["luminaire_plane_height"] = 2.7;
  j["reflectance"] = {{"ceiling", 0.7}, {"frieze", 0.6}, {"walls", 0.5}, {"floor", 0.1}};
  j["maintenance_factor"] = 0.8;
  j["texel_size"] = 0.1;
  j["indirect"] = "radiosity";
  j["patch_size"] = 0.3;
  j["luminaires"][0]["rotation_deg"] = {10, -20, 33.3};
  j["luminaires"][0]["flux_lm"] = 1234.5;
  j["luminaires"][0]["multiplier"] = 0.9;
  j["luminaires"][1]["photometry"] = "lum/other.ies";
  j["sensors"][0]["normal"] = {0, 1, 0};
  j["sensors"].push_back({{"name", "wall"}, {"position", {0.0, 2.0, 1.2}}, {"normal", {1, 0, 0}}});
  const Scene a = parse(j);
  const std::string text = luxgrid::scene_to_json(a);
  const Scene b = parse_text(text);
  EXPECT_EQ(luxgrid::scene_to_json(b), text);
  EXPECT_EQ(b.format, a.format);
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.room.length, a.room.length);
  EXPECT_EQ(b.room.width, a.room.width);
  EXPECT_EQ(b.room.height, a.room.height);
  EXPECT_EQ(b.workplane_height, a.workplane_height);
  EXPECT_EQ(b.luminaire_plane_height, a.luminaire_plane_height);
  EXPECT_EQ(b.reflectance.ceiling, a.reflectance.ceiling);
  EXPECT_EQ(b.reflectance.frieze, a.reflectance.frieze);
  EXPECT_EQ(b.reflectance.walls, a.reflectance.walls);
  EXPECT_EQ(b.reflectance.workplane, a.reflectance.workplane);
  EXPECT_EQ(b.reflectance.floor, a.reflectance.floor);
  EXPECT_EQ(b.maintenance_factor, a.maintenance_factor);
  EXPECT_EQ(b.texel_size, a.texel_size);
  EXPECT_EQ(b.indirect, a.indirect);
  EXPECT_EQ(b.patch_size, a.patch_size);
  ASSERT_EQ(b.luminaires.size(), a.luminaires.size());
  for (std::size_t i = 0; i < a.luminaires.size(); ++i) {
    EXPECT_EQ(b.luminaires[i].photometry_path, a.luminaires[i].photometry_path);
    EXPECT_EQ(b.luminaires[i].position, a.luminaires[i].position);
    EXPECT_EQ(b.luminaires[i].rotation_deg, a.luminaires[i].rotation_deg);
    EXPECT_EQ(b.luminaires[i].flux_lm, a.luminaires[i].flux_lm);
    EXPECT_EQ(b.luminaires[i].multiplier, a.luminaires[i].multiplier);
  }
  ASSERT_EQ(b.sensors.size(), a.sensors.size());
  for (std::size_t i = 0; i < a.sensors.size(); ++i) {
    EXPECT_EQ(b.sensors[i].name, a.sensors[i].name);
    EXPECT_EQ(b.sensors[i].position, a.sensors[i].position);
    EXPECT_EQ(b.sensors[i].normal, a.sensors[i].normal);
  }
  // Every key is written, in a stable order, defaults included.
  const auto written = json::parse(text);
  std::vector<std::string> keys;
  for (auto it = written.begin(); it != written.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(written["luminaires"][1]["flux_lm"], nullptr);
  EXPECT_EQ(written["luminaires"][1]["multiplier"], 1.0);
  EXPECT_EQ(written["reflectance"]["workplane"], nullptr);
  const auto ordered = nlohmann::ordered_json::parse(text);
  std::vector<std::string> order;
  for (auto it = ordered.begin(); it != ordered.end(); ++it) order.push_back(it.key());
  EXPECT_EQ(order, (std::vector<std::string>{"format", "name", "room", "workplane_height", "luminaire_plane_height",
                                             "reflectance", "maintenance_factor", "texel_size", "indirect",
                                             "patch_size", "radiosity_tolerance", "luminaires", "sensors"}));
}

TEST_F(SceneTest, RoundTripKeepsAbsentOptionals) {
  const Scene a = parse(base);
  const Scene b = parse_text(luxgrid::scene_to_json(a));
  EXPECT_FALSE(b.luminaire_plane_height);
  EXPECT_FALSE(b.reflectance.frieze);
  EXPECT_FALSE(b.reflectance.floor);
  EXPECT_EQ(b.name, "office");
}

// ---- Photometry ---------------------------------------------------------------------------------

TEST_F(SceneTest, IdenticalPhotometryPathsShareOneModel) {
  json j = base;
  j["luminaires"].push_back({{"photometry", "lum/./iso.ies"}, {"position", {3.0, 2.0, 2.6}}});
  j["luminaires"].push_back({{"photometry", "lum/other.ies"}, {"position", {3.0, 1.0, 2.6}}});
  const Scene s = parse(j);
  ASSERT_EQ(s.luminaires.size(), 4u);
  EXPECT_EQ(s.luminaires[0].photometry, s.luminaires[1].photometry);
  EXPECT_EQ(s.luminaires[0].photometry, s.luminaires[2].photometry);
  EXPECT_NE(s.luminaires[0].photometry, s.luminaires[3].photometry);
  EXPECT_EQ(s.luminaires[2].photometry_path, "lum/./iso.ies");  // kept as written
}

TEST_F(SceneTest, PhotometryResolvesRelativeToTheSceneFile) {
  dir.write("rooms/lum/iso.ies", isotropic_ies());
  const auto path = dir.write("rooms/office.json", base.dump());
  const Scene s = luxgrid::load_scene(path.string());
  EXPECT_EQ(s.name, "office");
  ASSERT_TRUE(s.luminaires[0].photometry);
}

TEST_F(SceneTest, MissingPhotometryFile) {
  json j = base;
  j["luminaires"][1]["photometry"] = "lum/x.ies";
  const std::string abs = fs::absolute(dir.path() / "lum/x.ies").lexically_normal().string();
  EXPECT_EQ(expect_refused(j, "/luminaires/1/photometry"), "cannot open 'lum/x.ies' (resolved to " + abs + ")");
  j["luminaires"][1]["photometry"] = "lum";
  EXPECT_NE(expect_refused(j, "/luminaires/1/photometry").find("cannot open 'lum'"), std::string::npos);
}

TEST_F(SceneTest, PhotometryParseErrorIsPrefixedByThePointer) {
  dir.write("lum/bad.ies", "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 0\n0 90\n");
  json j = base;
  j["luminaires"][0]["photometry"] = "lum/bad.ies";
  const std::string reason = expect_refused(j, "/luminaires/0/photometry");
  EXPECT_NE(reason.find("bad.ies:"), std::string::npos) << reason;
}

TEST_F(SceneTest, CandelaScale) {
  json j = base;
  j["luminaires"][0]["flux_lm"] = 2000.0;
  j["luminaires"][0]["multiplier"] = 1.5;
  j["luminaires"][1]["photometry"] = "lum/absolute.ies";
  j["luminaires"][1]["flux_lm"] = 500.0;
  const Scene s = parse(j);
  EXPECT_DOUBLE_EQ(luxgrid::luminaire_candela_scale(s.luminaires[0]), 1.5 * 2000.0 / 1000.0);
  EXPECT_FALSE(s.luminaires[1].photometry->rated_lumens);
  const double total = luxgrid::integrate_flux(*s.luminaires[1].photometry).total_lm;
  EXPECT_NEAR(total, 1000.0, 1.0);
  EXPECT_DOUBLE_EQ(luxgrid::luminaire_candela_scale(s.luminaires[1]), 500.0 / total);
  luxgrid::LuminaireSpec plain;
  plain.multiplier = 0.7;
  EXPECT_DOUBLE_EQ(luxgrid::luminaire_candela_scale(plain), 0.7);
}

// ---- Syntax, unknown keys, types, required keys ----------------------------------------------------

TEST_F(SceneTest, InvalidJsonNamesTheLine) {
  const std::string m = error_of_text("{\n  \"room\": {\"length\": 6,\n    \"width\" 4}\n}\n");
  EXPECT_EQ(m.rfind("office.json:3: invalid JSON: ", 0), 0u) << m;
  const std::string eof = error_of_text("{\n  \"room\": {\"length\": 6\n");
  EXPECT_EQ(eof.rfind("office.json:2: invalid JSON: ", 0), 0u) << eof;
  const std::string empty = error_of_text("");
  EXPECT_EQ(empty.rfind("office.json:1: invalid JSON: ", 0), 0u) << empty;
  const std::string overflow = error_of_text("{\n\"texel_size\": 1e400}");
  EXPECT_EQ(overflow.rfind("office.json:2: invalid JSON: ", 0), 0u) << overflow;
  const std::string bad_utf8 = error_of_text("{\"name\": \"\xff\"}");
  EXPECT_EQ(bad_utf8.rfind("office.json:1: invalid JSON: ", 0), 0u) << bad_utf8;
  for (char c : bad_utf8) EXPECT_LT(static_cast<unsigned char>(c), 0x80u);
}

TEST_F(SceneTest, TopLevelMustBeAnObject) {
  EXPECT_EQ(error_of_text("[1, 2]"), "office.json: expected a JSON object at the top level, got array");
}

TEST_F(SceneTest, DuplicateKeys) {
  const std::string m = error_of_text(
      R"({"room": {"length": 6, "width": 4, "height": 3, "width": 5}, "reflectance": {}, "luminaires": []})");
  EXPECT_EQ(m, "office.json: /room/width: duplicate key");
  const std::string in_array = error_of_text(
      R"({"luminaires": [{"photometry": "a"}, {"position": [1, 1, 1], "position": [2, 2, 2]}]})");
  EXPECT_EQ(in_array, "office.json: /luminaires/1/position: duplicate key");
}

TEST_F(SceneTest, UnknownKeysAtEveryLevel) {
  json j = base;
  j["room"]["hieght"] = 3.0;
  EXPECT_EQ(expect_refused(j, "/room/hieght"), "unknown key (expected one of length, width, height, outline)");
  j = base;
  j["texel_sise"] = 0.05;
  EXPECT_EQ(expect_refused(j, "/texel_sise").rfind("unknown key (expected one of format, name, room,", 0), 0u);
  j = base;
  j["reflectance"]["wall"] = 0.5;
  expect_refused(j, "/reflectance/wall");
  j = base;
  j["luminaires"][1]["postion"] = {1, 1, 1};
  EXPECT_EQ(expect_refused(j, "/luminaires/1/postion"),
            "unknown key (expected one of photometry, position, rotation_deg, flux_lm, multiplier, point_source)");
  j = base;
  j["sensors"][0]["nrmal"] = {0, 0, 1};
  expect_refused(j, "/sensors/0/nrmal");
  j = base;
  j["a/b~c"] = 1;  // RFC 6901 escaping
  expect_refused(j, "/a~1b~0c");
  j = base;
  j["line\nbreak"] = 1;  // the message stays on one line
  EXPECT_EQ(error_of(j).find('\n'), std::string::npos);
}

TEST_F(SceneTest, WrongTypes) {
  json j = base;
  j["texel_size"] = "0.05";
  EXPECT_EQ(expect_refused(j, "/texel_size"), "expected a number, got string");
  j = base;
  j["workplane_height"] = true;
  EXPECT_EQ(expect_refused(j, "/workplane_height"), "expected a number, got boolean");
  j = base;
  j["workplane_height"] = nullptr;
  expect_refused(j, "/workplane_height");
  j = base;
  j["room"] = json::array({6, 4, 3});
  EXPECT_EQ(expect_refused(j, "/room"), "expected an object, got array");
  j = base;
  j["room"]["length"] = "6";
  expect_refused(j, "/room/length");
  j = base;
  j["reflectance"]["ceiling"] = "high";
  expect_refused(j, "/reflectance/ceiling");
  j = base;
  j["reflectance"]["frieze"] = "0.5";
  EXPECT_EQ(expect_refused(j, "/reflectance/frieze"), "expected a number or null, got string");
  j = base;
  j["luminaires"] = base["luminaires"][0];
  EXPECT_EQ(expect_refused(j, "/luminaires"), "expected an array, got object");
  j = base;
  j["luminaires"][0] = "lum/iso.ies";
  expect_refused(j, "/luminaires/0");
  j = base;
  j["luminaires"][0]["photometry"] = 7;
  EXPECT_EQ(expect_refused(j, "/luminaires/0/photometry"), "expected a string, got number");
  j = base;
  j["luminaires"][1]["position"][1] = "1";
  EXPECT_EQ(expect_refused(j, "/luminaires/1/position/1"), "expected a number, got string");
  j = base;
  j["luminaires"][1]["position"] = {1, 1};
  EXPECT_EQ(expect_refused(j, "/luminaires/1/position"), "expected an array of 3 numbers, got an array of 2");
  j = base;
  j["luminaires"][1]["rotation_deg"] = 90;
  EXPECT_EQ(expect_refused(j, "/luminaires/1/rotation_deg"), "expected an array of 3 numbers, got number");
  j = base;
  j["luminaires"][0]["flux_lm"] = "1000";
  expect_refused(j, "/luminaires/0/flux_lm");
  j = base;
  j["luminaires"][0]["multiplier"] = nullptr;
  expect_refused(j, "/luminaires/0/multiplier");
  j = base;
  j["sensors"][0]["name"] = 1;
  expect_refused(j, "/sensors/0/name");
  j = base;
  j["sensors"][0]["normal"] = {0, 0, "up"};
  expect_refused(j, "/sensors/0/normal/2");
  j = base;
  j["sensors"] = "none";
  expect_refused(j, "/sensors");
  j = base;
  j["name"] = 3;
  expect_refused(j, "/name");
  j = base;
  j["format"] = 1;
  expect_refused(j, "/format");
  j = base;
  j["indirect"] = 1;
  expect_refused(j, "/indirect");
}

TEST_F(SceneTest, RequiredKeys) {
  for (const char* key : {"room", "reflectance", "luminaires"}) {
    json j = base;
    j.erase(key);
    EXPECT_EQ(expect_refused(j, std::string("/") + key), "required key is missing");
  }
  for (const char* key : {"length", "width", "height"}) {
    json j = base;
    j["room"].erase(key);
    expect_refused(j, std::string("/room/") + key);
  }
  for (const char* key : {"ceiling", "walls"}) {
    json j = base;
    j["reflectance"].erase(key);
    expect_refused(j, std::string("/reflectance/") + key);
  }
  for (const char* key : {"photometry", "position"}) {
    json j = base;
    j["luminaires"][1].erase(key);
    expect_refused(j, std::string("/luminaires/1/") + key);
  }
  for (const char* key : {"name", "position"}) {
    json j = base;
    j["sensors"][0].erase(key);
    expect_refused(j, std::string("/sensors/0/") + key);
  }
  json j = base;
  j["luminaires"] = json::array();
  EXPECT_EQ(expect_refused(j, "/luminaires"), "must hold at least one luminaire");
}

TEST_F(SceneTest, ArraySizesAreCheckedBeforeIterating) {
  json j = base;
  j["luminaires"] = json::array();
  for (int i = 0; i < 100001; ++i) j["luminaires"].push_back(json::object());  // each would be invalid
  EXPECT_EQ(expect_refused(j, "/luminaires"), "100001 luminaires (limit 100000)");
  j = base;
  j["sensors"] = json::array();
  for (int i = 0; i < 100001; ++i) j["sensors"].push_back(nullptr);
  EXPECT_EQ(expect_refused(j, "/sensors"), "100001 sensors (limit 100000)");
  // The limit itself is allowed, and the luminaires share one photometry.
  j = base;
  j["luminaires"] = json::array();
  for (int i = 0; i < 100000; ++i) j["luminaires"].push_back(base["luminaires"][i % 2]);
  const Scene s = parse(j);
  ASSERT_EQ(s.luminaires.size(), 100000u);
  EXPECT_EQ(s.luminaires.front().photometry, s.luminaires.back().photometry);
}

// ---- Ranges ------------------------------------------------------------------------------------

TEST_F(SceneTest, FormatMustBeVersionOne) {
  json j = base;
  j["format"] = "luxgrid-scene/2";
  EXPECT_EQ(expect_refused(j, "/format"), "unsupported format \"luxgrid-scene/2\" (expected \"luxgrid-scene/1\")");
  j["format"] = "luxgrid-scene/1";
  EXPECT_NO_THROW(parse(j));
}

TEST_F(SceneTest, NameMustBeUsableAsAFolder) {
  for (const char* bad : {"", "..", "a/b", "a\\b"}) {
    json j = base;
    j["name"] = bad;
    expect_refused(j, "/name");
  }
  json j = base;
  j["name"] = "Büro 2.OG";
  EXPECT_EQ(parse(j).name, "Büro 2.OG");
}

TEST_F(SceneTest, RoomDimensionsArePositive) {
  for (const char* key : {"length", "width", "height"}) {
    for (double v : {0.0, -2.0}) {
      json j = base;
      j["room"][key] = v;
      EXPECT_EQ(expect_refused(j, std::string("/room/") + key), "must be > 0 (got " + (v == 0 ? std::string("0.0") : "-2.0") + ")");
    }
  }
}

TEST_F(SceneTest, ReflectancesInHalfOpenUnitInterval) {
  for (const char* key : {"ceiling", "frieze", "walls", "workplane", "floor"}) {
    for (double v : {1.0, -0.1, 1.5}) {
      json j = base;
      j["reflectance"][key] = v;
      const std::string reason = expect_refused(j, std::string("/reflectance/") + key);
      EXPECT_EQ(reason.rfind("must be in [0, 1)", 0), 0u) << reason;
    }
    json j = base;
    j["reflectance"][key] = 0.0;
    EXPECT_NO_THROW(parse(j));
    j["reflectance"][key] = 0.999;
    EXPECT_NO_THROW(parse(j));
  }
  json j = base;
  j["reflectance"]["walls"] = 1.0;
  EXPECT_EQ(expect_refused(j, "/reflectance/walls"), "must be in [0, 1) (got 1.0)");
}

TEST_F(SceneTest, TexelSizeMustBePositive) {
  for (double v : {0.0, -0.05}) {
    json j = base;
    j["texel_size"] = v;
    EXPECT_EQ(expect_refused(j, "/texel_size").rfind("must be > 0", 0), 0u);
  }
}

TEST_F(SceneTest, PatchSizeRange) {
  for (double v : {0.0, 0.005, 2.5, -1.0}) {
    json j = base;
    j["patch_size"] = v;
    EXPECT_EQ(expect_refused(j, "/patch_size").rfind("must be in [0.01, 2] m", 0), 0u);
  }
  for (double v : {0.01, 2.0}) {
    json j = base;
    j["patch_size"] = v;
    EXPECT_NO_THROW(parse(j));
  }
}

TEST_F(SceneTest, MaintenanceFactorRange) {
  for (double v : {0.0, -0.5, 1.01}) {
    json j = base;
    j["maintenance_factor"] = v;
    EXPECT_EQ(expect_refused(j, "/maintenance_factor").rfind("must be in (0, 1]", 0), 0u);
  }
  json j = base;
  j["maintenance_factor"] = 1.0;
  EXPECT_NO_THROW(parse(j));
}

TEST_F(SceneTest, HeightOrder) {
  json j = base;
  j["workplane_height"] = -0.1;
  expect_refused(j, "/workplane_height");
  j["workplane_height"] = 3.0;
  expect_refused(j, "/workplane_height");
  j["workplane_height"] = 0.0;  // the floor
  EXPECT_NO_THROW(parse(j));

  j = base;
  j["luminaire_plane_height"] = 3.2;
  EXPECT_EQ(expect_refused(j, "/luminaire_plane_height"), "must be <= the room height 3.0 (got 3.2)");
  j["luminaire_plane_height"] = 3.0;  // at the ceiling: no frieze
  EXPECT_NO_THROW(parse(j));
  j["luminaire_plane_height"] = 0.85;
  const std::string reason = expect_refused(j, "/luminaire_plane_height");
  EXPECT_EQ(reason, "must be above /workplane_height (0.85 <= 0.85)");
  j["luminaire_plane_height"] = 0.5;
  expect_refused(j, "/luminaire_plane_height");
  j["luminaire_plane_height"] = nullptr;  // the mean of the luminaires
  EXPECT_DOUBLE_EQ(parse(j).effective_luminaire_plane_height(), 2.6);
}

TEST_F(SceneTest, LuminaireStrictlyInsideTheRoom) {
  json j = base;
  j["luminaires"][1]["position"] = {4.5, 3.0, 3.4};
  EXPECT_EQ(error_of(j), "office.json: /luminaires/1/position: outside the room (z = 3.4 > height 3.0)");
  j["luminaires"][1]["position"] = {6.5, 3.0, 2.6};
  EXPECT_EQ(expect_refused(j, "/luminaires/1/position"), "outside the room (x = 6.5 > length 6.0)");
  j["luminaires"][1]["position"] = {4.5, -0.25, 2.6};
  EXPECT_EQ(expect_refused(j, "/luminaires/1/position"), "outside the room (y = -0.25 < 0)");
  j["luminaires"][1]["position"] = {4.5, 4.0, 2.6};
  EXPECT_NE(expect_refused(j, "/luminaires/1/position").find("y = 4.0 >= width 4.0"), std::string::npos);
  j["luminaires"][1]["position"] = {0.0, 3.0, 2.6};
  EXPECT_NE(expect_refused(j, "/luminaires/1/position").find("x = 0.0 <= 0"), std::string::npos);
  j["luminaires"][1]["position"] = {4.5, 3.0, 3.0};
  EXPECT_NE(expect_refused(j, "/luminaires/1/position").find("z = 3.0 >= height 3.0"), std::string::npos);
}

TEST_F(SceneTest, LuminaireAboveTheWorkingPlane) {
  json j = base;
  j["luminaires"][0]["position"] = {1.5, 1.0, 0.5};
  EXPECT_EQ(expect_refused(j, "/luminaires/0/position"), "not above the working plane (z = 0.5 <= workplane_height 0.85)");
  j["luminaires"][0]["position"] = {1.5, 1.0, 0.85};
  expect_refused(j, "/luminaires/0/position");
}

TEST_F(SceneTest, LuminaireScalars) {
  for (double v : {0.0, -100.0}) {
    json j = base;
    j["luminaires"][1]["flux_lm"] = v;
    EXPECT_EQ(expect_refused(j, "/luminaires/1/flux_lm").rfind("must be > 0 or null", 0), 0u);
    j = base;
    j["luminaires"][1]["multiplier"] = v;
    EXPECT_EQ(expect_refused(j, "/luminaires/1/multiplier").rfind("must be > 0", 0), 0u);
  }
  json j = base;
  j["luminaires"][1]["flux_lm"] = nullptr;
  EXPECT_NO_THROW(parse(j));
}

TEST_F(SceneTest, SensorsInsideOrOnTheRoom) {
  json j = base;
  j["sensors"][0]["position"] = {0.0, 4.0, 3.0};  // a corner is on the box
  EXPECT_NO_THROW(parse(j));
  j["sensors"][0]["position"] = {2.0, 1.5, 3.01};
  EXPECT_EQ(expect_refused(j, "/sensors/0/position"), "outside the room (z = 3.01 > height 3.0)");
  j["sensors"][0]["position"] = {-0.1, 1.5, 1.0};
  expect_refused(j, "/sensors/0/position");
  j["sensors"][0]["position"] = {2.0, 1.5, 1.0};
  j["sensors"][0]["normal"] = {0, 0, 0};
  EXPECT_EQ(expect_refused(j, "/sensors/0/normal"), "must not be the zero vector");
}

// ---- Texel budget --------------------------------------------------------------------------------

TEST_F(SceneTest, RequestedTexelCountFollowsTheGridRule) {
  const luxgrid::Room room{6.0, 4.0, 3.0};
  EXPECT_EQ(luxgrid::requested_texel_count(room, 0.05), 52800);
  EXPECT_EQ(luxgrid::requested_texel_count(room, 0.5), 3 * 12 * 8 + 2 * 12 * 6 + 2 * 8 * 6);
  EXPECT_EQ(luxgrid::requested_texel_count(room, 100.0), 7);  // at least one cell per face
  // 6 / 0.05 stays 120 cells despite rounding; 6.0001 / 0.05 needs 121.
  EXPECT_EQ(luxgrid::requested_texel_count({6.0001, 4.0, 3.0}, 0.05), 3 * 121 * 80 + 2 * 121 * 60 + 2 * 80 * 60);
  const long long max = std::numeric_limits<long long>::max();
  EXPECT_EQ(luxgrid::requested_texel_count(room, 1e-9), max);  // 1.32e20 saturates
  EXPECT_EQ(luxgrid::requested_texel_count(room, 1e-300), max);
  EXPECT_EQ(luxgrid::requested_texel_count(room, 5e-324), max);
  EXPECT_EQ(luxgrid::requested_texel_count(room, 0.0), max);
  EXPECT_EQ(luxgrid::requested_texel_count(room, -1.0), max);
  EXPECT_EQ(luxgrid::requested_texel_count({1e300, 1e300, 1e300}, 1.0), max);
  EXPECT_EQ(luxgrid::requested_texel_count(room, 1e-4), 3LL * 60000 * 40000 + 2LL * 60000 * 30000 + 2LL * 40000 * 30000);
}

TEST_F(SceneTest, TexelBudgetRefusesAndSuggestsASizeThatFits) {
  const luxgrid::Room room{6.0, 4.0, 3.0};
  for (double t : {1e-4, 1e-5, 1e-9, 1e-300, 5e-324, 0.00123}) {
    json j = base;
    j["texel_size"] = t;
    const std::string reason = expect_refused(j, "/texel_size");
    SCOPED_TRACE(reason);
    EXPECT_NE(reason.find("texels (limit 16777216); use texel_size >= "), std::string::npos);
    const std::string suggested_text = reason.substr(reason.rfind(' ') + 1);
    const double suggested = std::strtod(suggested_text.c_str(), nullptr);
    EXPECT_LE(luxgrid::requested_texel_count(room, suggested), luxgrid::k_max_texels);
    EXPECT_GT(luxgrid::requested_texel_count(room, 0.99 * suggested), luxgrid::k_max_texels);
    // Three significant digits at most.
    std::string digits;
    for (char c : suggested_text) if (c >= '0' && c <= '9') digits += c;
    digits.erase(0, digits.find_first_not_of('0'));
    EXPECT_LE(digits.size(), 3u) << suggested_text;
    // The suggestion is accepted.
    j["texel_size"] = suggested;
    EXPECT_NO_THROW(parse(j));
  }
  json j = base;
  j["texel_size"] = 1e-4;
  EXPECT_EQ(expect_refused(j, "/texel_size").rfind("0.0001 m asks for 1.3e10 texels (limit 16777216); use texel_size >= ", 0), 0u);
}

TEST_F(SceneTest, TexelBudgetComesBeforePhotometryLoading) {
  json j = base;
  j["texel_size"] = 1e-5;
  j["luminaires"][0]["photometry"] = "lum/missing.ies";
  expect_refused(j, "/texel_size");
}

// ---- Scenes built in code ------------------------------------------------------------------------

TEST_F(SceneTest, ValidateSceneBuiltInCode) {
  Scene s = parse(base);
  s.source_file.clear();
  s.name.clear();
  EXPECT_NO_THROW(luxgrid::validate_scene(s));
  s.name = "lab";
  s.luminaires[1].position[0] = 7.0;
  try {
    luxgrid::validate_scene(s);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "lab: /luminaires/1/position: outside the room (x = 7.0 > length 6.0)");
    EXPECT_EQ(e.exit_code(), 2);
  }
  s.name.clear();
  s.luminaires[1].position[0] = 2.0;
  const auto refused = [&](const std::string& pointer) {
    try {
      luxgrid::validate_scene(s);
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("scene: " + pointer + ": ", 0), 0u) << e.what();
      return;
    }
    ADD_FAILURE() << "no error for " << pointer;
  };
  s.luminaires[0].photometry.reset();
  refused("/luminaires/0/photometry");
  s = parse(base);
  s.name.clear();
  s.sensors[0].normal = {0, 0, 2};
  refused("/sensors/0/normal");
  s = parse(base);
  s.name.clear();
  s.texel_size = 1e-6;
  refused("/texel_size");
  s = parse(base);
  s.name.clear();
  s.room.height = std::nan("");
  refused("/room/height");
  s = parse(base);
  s.name.clear();
  s.reflectance.frieze = 1.0;
  refused("/reflectance/frieze");
  s = parse(base);
  s.name.clear();
  s.luminaires[1].rotation_deg[2] = INFINITY;
  refused("/luminaires/1/rotation_deg");
  s = parse(base);
  s.name.clear();
  s.luminaires.clear();
  refused("/luminaires");
}

TEST_F(SceneTest, LoadSceneMessagesUseThePathAsGiven) {
  const std::string missing = (dir.path() / "nope.json").string();
  try {
    luxgrid::load_scene(missing);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(missing + ": cannot open", 0), 0u) << e.what();
  }
  json j = base;
  j["maintenance_factor"] = 0;
  const auto path = dir.write("mf.json", j.dump());
  try {
    luxgrid::load_scene(path.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path.string() + ": /maintenance_factor: ", 0), 0u) << e.what();
  }
}


// ---- Rooms of any shape, and obstacles (contract: "Rooms of any shape, and obstacles") -------

json l_room(const json& base) {
  json j = base;
  j["room"] = json::parse(R"({"outline": [[0, 0], [8, 0], [8, 4], [4, 4], [4, 7], [0, 7]], "height": 3.0})");
  j["luminaires"] = json::parse(R"([{"photometry": "lum/iso.ies", "position": [2.0, 2.0, 2.6]},
                                    {"photometry": "lum/iso.ies", "position": [2.0, 5.5, 2.6]}])");
  j["obstacles"] = json::parse(R"([
    {"name": "desk-1", "position": [2.0, 1.5, 0.0], "size": [1.6, 0.8, 0.75], "rotation_z_deg": 0, "reflectance": 0.45},
    {"name": "baffle", "position": [5.0, 2.0, 2.2], "size": [2.0, 0.05, 0.4],
     "reflectance": {"top": 0.7, "bottom": 0.6, "sides": 0.5}}])");
  j["sensors"] = json::parse(R"([{"name": "on-desk", "position": [2.0, 1.5, 0.75]}])");
  return j;
}

TEST_F(SceneTest, ContractOutlineAndObstaclesLoad) {
  const Scene s = parse(l_room(base));
  ASSERT_EQ(s.room.outline.size(), 6u);
  EXPECT_DOUBLE_EQ(s.room.outline[4][1], 7.0);
  EXPECT_DOUBLE_EQ(s.room.height, 3.0);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].name, "desk-1");
  EXPECT_DOUBLE_EQ(s.obstacles[0].reflectance.top, 0.45);
  EXPECT_DOUBLE_EQ(s.obstacles[0].reflectance.sides, 0.45);
  EXPECT_DOUBLE_EQ(s.obstacles[1].reflectance.bottom, 0.6);
  EXPECT_DOUBLE_EQ(s.obstacles[1].rotation_z_deg, 0.0);
  EXPECT_FALSE(s.is_empty_box());
  // Without "indirect", such a room is computed in radiosity mode.
  EXPECT_EQ(s.indirect, luxgrid::IndirectMode::radiosity);
  // A box room with an obstacle is not the Basic Method's empty box either.
  json j = base;
  j["obstacles"] = json::parse(R"([{"name": "d", "position": [3, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3}])");
  EXPECT_EQ(parse(j).indirect, luxgrid::IndirectMode::radiosity);
  // Round trip through the viewer's writer.
  const Scene back = luxgrid::parse_scene(luxgrid::scene_to_json(s), "back.json", dir.path().string());
  EXPECT_EQ(back.room.outline, s.room.outline);
  ASSERT_EQ(back.obstacles.size(), 2u);
  EXPECT_EQ(back.obstacles[1].name, "baffle");
  EXPECT_DOUBLE_EQ(back.obstacles[1].reflectance.top, 0.7);
  EXPECT_EQ(luxgrid::scene_geometry_key(back), luxgrid::scene_geometry_key(s));
}

TEST_F(SceneTest, BasicMethodIsRefusedForRoomsThatAreNotTheEmptyBox) {
  json j = l_room(base);
  j["indirect"] = "basic";
  EXPECT_NE(expect_refused(j, "/indirect").find("empty rectangular room"), std::string::npos);
  j = base;
  j["indirect"] = "basic";
  j["obstacles"] = json::parse(R"([{"name": "d", "position": [3, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3}])");
  expect_refused(j, "/indirect");
}

TEST_F(SceneTest, OutlineRulesNameTheirPointer) {
  json j = l_room(base);
  j["room"]["length"] = 8;
  expect_refused(j, "/room/length");
  j = l_room(base);
  j["room"]["outline"] = json::parse("[[0, 0], [1, 0]]");
  EXPECT_NE(expect_refused(j, "/room/outline").find("3 to 64 vertices"), std::string::npos);
  j["room"]["outline"] = json::parse("[[0, 0], [1, 0, 2], [1, 1]]");
  expect_refused(j, "/room/outline/1");
  j["room"]["outline"] = json::parse(R"([[0, 0], ["1", 0], [1, 1]])");
  expect_refused(j, "/room/outline/1/0");
  // A bow tie crosses itself.
  j["room"]["outline"] = json::parse("[[0, 0], [8, 0], [0, 7], [8, 7]]");
  EXPECT_NE(expect_refused(j, "/room/outline").find("not a simple polygon"), std::string::npos);
  // An edge of 5 mm, from vertex 1 to vertex 2.
  j["room"]["outline"] = json::parse("[[0, 0], [8, 0], [8, 0.005], [8, 7], [0, 7]]");
  expect_refused(j, "/room/outline/1");
  json many = json::array();
  for (int k = 0; k < 65; ++k) many.push_back({10 * std::cos(k * 0.0966), 10 * std::sin(k * 0.0966)});
  j["room"]["outline"] = many;
  EXPECT_NE(expect_refused(j, "/room/outline").find("65 vertices (limit 64)"), std::string::npos);
}

TEST_F(SceneTest, ObstacleRulesNameTheirPointer) {
  const auto with = [&](const char* obstacles) {
    json j = l_room(base);
    j["obstacles"] = json::parse(obstacles);
    return j;
  };
  // In the L's notch (x > 4 and y > 4): outside the room.
  expect_refused(with(R"([{"name": "d", "position": [6, 6, 0], "size": [1, 1, 0.7], "reflectance": 0.3}])"),
                 "/obstacles/0/position");
  // Through wall_1 (x = 8) by 10 cm.
  EXPECT_NE(expect_refused(with(R"([{"name": "d", "position": [7.7, 2, 0], "size": [0.8, 1, 0.7], "reflectance": 0.3}])"),
                           "/obstacles/0/position")
                .find("not inside the room"),
            std::string::npos);
  // 0.5 mm through it counts as touching.
  EXPECT_NO_THROW(parse(with(R"([{"name": "d", "position": [7.6005, 2, 0], "size": [0.8, 1, 0.7], "reflectance": 0.3}])")));
  // Across the inner corner (4, 4), inside the bounding box but not the outline.
  expect_refused(with(R"([{"name": "d", "position": [4, 4, 0], "size": [1, 1, 0.7], "reflectance": 0.3}])"),
                 "/obstacles/0/position");
  expect_refused(with(R"([{"name": "d", "position": [2, 2, 2.5], "size": [1, 1, 0.7], "reflectance": 0.3}])"),
                 "/obstacles/0/size");
  expect_refused(with(R"([{"name": "d", "position": [2, 2, -0.1], "size": [1, 1, 0.7], "reflectance": 0.3}])"),
                 "/obstacles/0/position");
  expect_refused(with(R"([{"name": "d", "position": [2, 2, 0], "size": [1, 1, 0.005], "reflectance": 0.3}])"),
                 "/obstacles/0/size/2");
  expect_refused(with(R"([{"name": "d", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": 1.0}])"),
                 "/obstacles/0/reflectance/top");
  expect_refused(with(R"([{"name": "d", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": {"top": 0.5, "bottom": 0.5}}])"),
                 "/obstacles/0/reflectance/sides");
  expect_refused(with(R"([{"name": "d", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": "white"}])"),
                 "/obstacles/0/reflectance");
  expect_refused(with(R"([{"name": "d", "position": [2, 2, 0], "size": [1, 1, 0.7]}])"), "/obstacles/0/reflectance");
  expect_refused(with(R"([{"name": "a/b", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3}])"),
                 "/obstacles/0/name");
  expect_refused(with(R"([{"name": "d", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3, "colour": 1}])"),
                 "/obstacles/0/colour");
  // Two desks 2 cm into each other; touching desks are fine; a duplicate name is refused.
  EXPECT_NE(expect_refused(with(R"([{"name": "a", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3},
                                    {"name": "b", "position": [2.98, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3}])"),
                           "/obstacles/1")
                .find("overlaps \"a\" (/obstacles/0) by 20 mm"),
            std::string::npos);
  EXPECT_NO_THROW(parse(with(R"([{"name": "a", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3},
                                 {"name": "b", "position": [3.0005, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3}])")));
  // Turned 45 degrees at x = 0.3, a unit box's corner reaches x = 0.3 - sqrt(2)/2 < 0: through
  // the wall. At x = 1 its corner reaches 1 + sqrt(2)/2 = 1.7071, 47.1 mm into a box whose face
  // is at x = 2.16 - 0.5 = 1.66 (the separating axes' smallest overlap is along x).
  EXPECT_NE(expect_refused(with(R"([{"name": "a", "position": [0.3, 2, 0], "size": [1, 1, 0.7], "rotation_z_deg": 45, "reflectance": 0.3},
                                    {"name": "b", "position": [2.46, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3}])"),
                           "/obstacles/0/position")
                .find("not inside the room"),
            std::string::npos);
  EXPECT_NE(expect_refused(with(R"([{"name": "a", "position": [1.0, 2, 0], "size": [1, 1, 0.7], "rotation_z_deg": 45, "reflectance": 0.3},
                                    {"name": "b", "position": [2.16, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3}])"),
                           "/obstacles/1")
                .find("by 47.1 mm"),
            std::string::npos);
  // Stacked boxes touch; one in the other's volume does not.
  EXPECT_NO_THROW(parse(with(R"([{"name": "a", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3},
                                 {"name": "b", "position": [2, 2, 0.7], "size": [0.5, 0.5, 0.5], "reflectance": 0.3}])")));
  expect_refused(with(R"([{"name": "a", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3},
                          {"name": "b", "position": [2, 2, 0.6], "size": [0.5, 0.5, 0.5], "reflectance": 0.3}])"),
                 "/obstacles/1");
  EXPECT_NE(expect_refused(with(R"([{"name": "a", "position": [2, 2, 0], "size": [1, 1, 0.7], "reflectance": 0.3},
                                    {"name": "a", "position": [2, 5, 0], "size": [1, 1, 0.7], "reflectance": 0.3}])"),
                           "/obstacles/1/name")
                .find("already the name of /obstacles/0"),
            std::string::npos);
  json many = json::array();
  for (int k = 0; k < 4097; ++k) many.push_back({{"name", "o" + std::to_string(k)}});
  json j = l_room(base);
  j["obstacles"] = many;
  EXPECT_NE(expect_refused(j, "/obstacles").find("4097 obstacles (limit 4096)"), std::string::npos);
}

TEST_F(SceneTest, LuminairesAndSensorsKeepOutOfObstaclesAndInsideTheOutline) {
  json j = l_room(base);
  j["luminaires"][1]["position"] = json::array({6.0, 6.0, 2.6});  // the notch
  EXPECT_NE(expect_refused(j, "/luminaires/1/position").find("outside the room's outline"), std::string::npos);
  j = l_room(base);
  j["luminaires"][1]["position"] = json::array({5.0, 2.0, 2.4});  // inside the baffle
  EXPECT_NE(expect_refused(j, "/luminaires/1/position").find("inside obstacle \"baffle\" (/obstacles/1)"),
            std::string::npos);
  j = l_room(base);
  j["luminaires"][1]["position"] = json::array({5.0, 2.0, 2.1998});  // 0.2 mm under it
  EXPECT_NE(expect_refused(j, "/luminaires/1/position").find("0.2 mm from the obstacle \"baffle\""), std::string::npos);
  j = l_room(base);
  j["luminaires"][1]["position"] = json::array({4.0, 5.5, 2.6});  // on wall_3
  expect_refused(j, "/luminaires/1/position");
  j = l_room(base);
  j["luminaires"][1]["position"] = json::array({3.9997, 5.5, 2.6});  // 0.3 mm from wall_3
  EXPECT_NE(expect_refused(j, "/luminaires/1/position").find("mm from the nearest wall"), std::string::npos);
  j = l_room(base);
  j["sensors"][0]["position"] = json::array({2.0, 1.5, 0.5});  // in the desk
  EXPECT_NE(expect_refused(j, "/sensors/0/position").find("inside obstacle \"desk-1\""), std::string::npos);
  j = l_room(base);
  j["sensors"][0]["position"] = json::array({4.0, 5.0, 1.0});  // on wall_3: allowed
  EXPECT_NO_THROW(parse(j));
  j["sensors"][0]["position"] = json::array({5.0, 5.0, 1.0});
  EXPECT_NE(expect_refused(j, "/sensors/0/position").find("outside the room's outline"), std::string::npos);
}

TEST_F(SceneTest, TexelBudgetCountsObstacleFaces) {
  // 20 x 20 x 3 m at 1 cm: the room alone has 3 * 2000^2 + 4 * 2000 * 300 = 14.4 M texels (fits
  // the 16.78 M budget); a 14 x 14 x 1 m platform adds its top, 1400^2 = 1.96 M, and four sides
  // of 1400 x 100: 0.56 M, so 16.92 M texels do not fit.
  json j = base;
  j["room"] = json::parse(R"({"length": 20, "width": 20, "height": 3})");
  j["texel_size"] = 0.01;
  j["indirect"] = "radiosity";
  j["patch_size"] = 2.0;
  EXPECT_NO_THROW(parse(j));
  j["obstacles"] = json::parse(R"([{"name": "p", "position": [10, 10, 0], "size": [14, 14, 1], "reflectance": 0.3}])");
  const std::string reason = expect_refused(j, "/texel_size");
  EXPECT_NE(reason.find("asks for 1.7e7 texels"), std::string::npos) << reason;
}

}  // namespace
