// Writing a result set (contract, "Results in OUTDIR"): summary.json, <face>.csv, sensors.csv,
// <face>.exr and <face>.png, all into a temporary sibling folder that is renamed into place.
#include "host/output/colormap.hpp"
#include "host/output/image_legend.hpp"

#include <luxgrid/error.hpp>
#include <luxgrid/io.hpp>
#include <luxgrid/results.hpp>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <system_error>

namespace luxgrid {

namespace {

namespace fs = std::filesystem;
using detail::ColorScale;

/// A failure inside the writer; write_results turns it into RuntimeError naming the folder.
struct WriteFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------
// Numbers, locale-independent (std::to_chars never looks at the locale).

/// Shortest text that reads back as exactly this float.
void append_float(std::string& out, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// Shortest text that reads back as exactly this double.
void append_double(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// 9 significant digits (coordinates: hides the last-bit noise of origin + (i + 0.5) d).
void append_coord(std::string& out, double v) {
  if (v == 0.0) v = 0.0;  // no "-0"
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  out.append(buf, r.ptr);
}

/// CSV field: quoted when it holds a comma, a quote or a line break (quotes doubled).
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + '"';
}

// ---------------------------------------------------------------------------------------------
// Files.

std::string errno_text(int e) { return std::error_code(e, std::generic_category()).message(); }

/// Buffered text file; flush() and close() throw WriteFailure naming the file.
class TextFile {
 public:
  explicit TextFile(const fs::path& p) : path_(p), out_(p, std::ios::binary | std::ios::trunc) {
    if (!out_) throw WriteFailure("cannot create '" + p.filename().string() + "': " + errno_text(errno));
  }
  std::string& buffer() { return buf_; }
  void maybe_flush() {
    if (buf_.size() > (1u << 20)) flush();
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
    if (!out_) throw WriteFailure("cannot write '" + path_.filename().string() + "': " + errno_text(errno));
  }
  void close() {
    flush();
    out_.close();
    if (!out_) throw WriteFailure("cannot write '" + path_.filename().string() + "': " + errno_text(errno));
  }

 private:
  fs::path path_;
  std::ofstream out_;
  std::string buf_;
};

void write_face_csv(const FaceResult& f, const fs::path& p) {
  TextFile file(p);
  std::string& b = file.buffer();
  b += "x,y,z,direct_lux,indirect_lux,lux\n";
  const FaceGrid& g = f.grid;
  for (int iv = 0; iv < g.nv; ++iv) {
    for (int iu = 0; iu < g.nu; ++iu) {
      const std::size_t i = static_cast<std::size_t>(iv) * static_cast<std::size_t>(g.nu) + static_cast<std::size_t>(iu);
      // Present cells only; a partial cell's row gives the centroid of its part (contract).
      if (!f.present(i)) continue;
      Vec3 c = g.texel_centre(iu, iv);
      if (!f.centroid_uv.empty()) {
        const Vec2& m = f.centroid_uv[i];
        for (std::size_t k = 0; k < 3; ++k) c[k] = g.origin[k] + m[0] * g.u_axis[k] + m[1] * g.v_axis[k];
      }
      append_coord(b, c[0]);
      b += ',';
      append_coord(b, c[1]);
      b += ',';
      append_coord(b, c[2]);
      b += ',';
      append_float(b, f.direct_lux[i]);
      b += ',';
      append_float(b, f.indirect_lux[i]);
      b += ',';
      append_float(b, f.total_lux(i));
      b += '\n';
    }
    file.maybe_flush();
  }
  file.close();
}

void write_sensors_csv(const std::vector<SensorResult>& sensors, const fs::path& p) {
  TextFile file(p);
  std::string& b = file.buffer();
  b += "name,x,y,z,nx,ny,nz,direct_lux,indirect_lux,lux\n";
  for (const SensorResult& s : sensors) {
    b += csv_field(s.sensor.name);
    for (double v : s.sensor.position) {
      b += ',';
      append_coord(b, v);
    }
    for (double v : s.sensor.normal) {
      b += ',';
      append_coord(b, v);
    }
    for (double v : {s.direct_lux, s.indirect_lux, s.lux()}) {
      b += ',';
      append_double(b, v);
    }
    b += '\n';
  }
  file.close();
}

void write_oiio(const fs::path& p, const OIIO::ImageSpec& spec, OIIO::TypeDesc type, const void* data) {
  const std::string name = p.string();
  auto out = OIIO::ImageOutput::create(name);
  if (!out) throw WriteFailure("cannot create '" + p.filename().string() + "': " + OIIO::geterror());
  if (!out->open(name, spec) || !out->write_image(type, data) || !out->close())
    throw WriteFailure("cannot write '" + p.filename().string() + "': " + out->geterror());
}

void write_face_exr(const FaceResult& f, const fs::path& p) {
  const detail::FaceImageLayout l = detail::face_image_layout(f.grid);
  std::vector<float> pixels(static_cast<std::size_t>(l.width) * static_cast<std::size_t>(l.height));
  for (int y = 0; y < l.height; ++y)
    for (int x = 0; x < l.width; ++x)
      pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(l.width) + static_cast<std::size_t>(x)] =
          f.present(l.texel_index(x, y)) ? f.total_lux(l.texel_index(x, y)) : std::numeric_limits<float>::quiet_NaN();
  OIIO::ImageSpec spec(l.width, l.height, 1, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Y"};
  spec.attribute("ImageDescription", "luxgrid " + f.grid.name + ": total illuminance in lx (maintained)" +
                                         (f.whole() ? "" : "; NaN where a cell lies off the face"));
  spec.attribute("luxgrid:face", f.grid.name);
  spec.attribute("luxgrid:unit", "lx");
  write_oiio(p, spec, OIIO::TypeDesc::FLOAT, pixels.data());
}

void write_face_png(const FaceResult& f, const ColorScale& scale, const fs::path& p) {
  const detail::Canvas canvas = detail::render_face_png(f, scale);
  OIIO::ImageSpec spec(canvas.width(), canvas.height(), 3, OIIO::TypeDesc::UINT8);
  write_oiio(p, spec, OIIO::TypeDesc::UINT8, canvas.pixels().data());
}

// ---------------------------------------------------------------------------------------------
// The result folder.

/// area_<name>.csv (contract): the area's points with E at its height and Ez at ez_height (an
/// empty Ez where that point lies inside an obstacle). `Ez` null: a surrounding's points.
void write_points_csv(const std::vector<Vec2>& xy, double z, const std::vector<double>& e, const std::vector<double>* ez,
                      const fs::path& p) {
  TextFile file(p);
  std::string& b = file.buffer();
  b += "x,y,z,E_lux,Ez_lux\n";
  for (std::size_t k = 0; k < xy.size(); ++k) {
    append_coord(b, xy[k][0]);
    b += ',';
    append_coord(b, xy[k][1]);
    b += ',';
    append_coord(b, z);
    b += ',';
    append_double(b, e[k]);
    b += ',';
    if (ez && std::isfinite((*ez)[k])) append_double(b, (*ez)[k]);
    b += '\n';
  }
  file.close();
}

/// Every name a result set in `dir` may hold; anything else in an existing OUTDIR belongs to
/// the user. A room of any shape names its faces (wall_3, desk-1.top) in its summary.json.
std::set<std::string> result_file_names(const fs::path& dir) {
  std::set<std::string> names = {"summary.json", "sensors.csv"};
  std::vector<std::string> faces;
  for (Face f : k_all_faces) faces.emplace_back(face_name(f));
  std::ifstream in(dir / "summary.json", std::ios::binary);
  if (in) {
    try {
      const nlohmann::json j = nlohmann::json::parse(in);
      const auto plain = [](const std::string& k) {
        return k.find('/') == std::string::npos && k.find('\\') == std::string::npos;
      };
      if (j.is_object() && j.contains("faces") && j["faces"].is_object())
        for (const auto& item : j["faces"].items())
          if (plain(item.key())) faces.push_back(item.key());
      if (j.is_object() && j.contains("areas") && j["areas"].is_object())
        for (const auto& item : j["areas"].items())
          if (plain(item.key())) {
            names.insert("area_" + item.key() + ".csv");
            names.insert("surrounding_" + item.key() + ".csv");
          }
    } catch (const nlohmann::json::exception&) {
      // not one of ours: only the fixed names count
    }
  }
  for (const std::string& f : faces)
    for (const char* ext : {".csv", ".exr", ".png"}) names.insert(f + ext);
  return names;
}

std::string random_suffix() {
  thread_local std::mt19937_64 rng{(static_cast<std::uint64_t>(std::random_device{}()) << 32) ^
                             static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count())};
  static const char* hex = "0123456789abcdef";
  std::string s;
  std::uint64_t v = rng();
  for (int i = 0; i < 8; ++i, v >>= 4) s += hex[v & 15];
  return s;
}

/// A fresh folder parent/(stem + suffix).
fs::path make_unique_folder(const fs::path& parent, const std::string& stem) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path p = parent / (stem + random_suffix());
    std::error_code ec;
    if (fs::create_directory(p, ec)) return p;
    if (ec) throw WriteFailure("cannot create a temporary folder in '" + parent.string() + "': " + ec.message());
  }
  throw WriteFailure("cannot create a temporary folder in '" + parent.string() + "'");
}

/// A path parent/(stem + suffix) that does not exist yet.
fs::path unused_name(const fs::path& parent, const std::string& stem) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path p = parent / (stem + random_suffix());
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(p, ec))) return p;
  }
  throw WriteFailure("cannot find an unused name in '" + parent.string() + "'");
}

/// Removes a folder tree unless released (the temporary folder on any failure).
class FolderGuard {
 public:
  explicit FolderGuard(fs::path p) : path_(std::move(p)) {}
  ~FolderGuard() {
    if (!path_.empty()) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }
  FolderGuard(const FolderGuard&) = delete;
  FolderGuard& operator=(const FolderGuard&) = delete;
  void release() { path_.clear(); }

 private:
  fs::path path_;
};

/// Puts `from` at `to` (which must not exist yet): a rename, or across file systems a copy.
void stage_file(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (!ec) return;
  if (ec != std::errc::cross_device_link) throw WriteFailure("cannot write '" + to.string() + "': " + ec.message());
  fs::copy_file(from, to, fs::copy_options::none, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(to, ignore);
    throw WriteFailure("cannot write '" + to.string() + "': " + ec.message());
  }
}

/// OUTDIR holds foreign entries, is a link or a mount point: replace our files one by one and
/// remove stale result files of ours that this set does not have, as one transaction.
///  1. Every new file is staged next to its final name, under a hidden temporary name. A
///     failure here removes the staged files and leaves the old set as it was.
///  2. Every old result file is renamed aside, then every staged file renamed into place
///     (renames within one folder). A failure here puts the old files back.
///  3. The old files are removed.
void install_file_by_file(const fs::path& tmp, const fs::path& target, const std::vector<std::string>& written) {
  const std::string suffix = random_suffix();
  std::vector<std::pair<fs::path, fs::path>> staged;  // (staged, final)
  const auto remove_staged = [&] {
    std::error_code ignore;
    for (const auto& [from, to] : staged) fs::remove(from, ignore);
  };
  try {
    for (const std::string& name : written) {
      const fs::path at = target / ("." + name + ".luxgrid-new-" + suffix);
      stage_file(tmp / name, at);
      staged.emplace_back(at, target / name);
    }
  } catch (...) {
    remove_staged();
    throw;
  }

  std::vector<std::pair<fs::path, fs::path>> aside;  // (final, old copy)
  std::vector<fs::path> installed;
  try {
    for (const std::string& name : result_file_names(target)) {
      const fs::path old = target / name;
      std::error_code ec;
      if (!fs::exists(fs::symlink_status(old, ec))) continue;
      const fs::path keep = target / ("." + name + ".luxgrid-old-" + suffix);
      fs::rename(old, keep, ec);
      if (ec) throw WriteFailure("cannot replace '" + old.string() + "': " + ec.message());
      aside.emplace_back(old, keep);
    }
    for (const auto& [from, to] : staged) {
      std::error_code ec;
      fs::rename(from, to, ec);
      if (ec) throw WriteFailure("cannot replace '" + to.string() + "': " + ec.message());
      installed.push_back(to);
    }
  } catch (...) {
    std::error_code ignore;
    for (const fs::path& p : installed) fs::remove(p, ignore);
    for (const auto& [old, keep] : aside) fs::rename(keep, old, ignore);
    remove_staged();
    throw;
  }
  for (const auto& [old, keep] : aside) {
    std::error_code ignore;
    fs::remove(keep, ignore);  // the new set is in place; a leftover old file is only untidy
  }
}

bool holds_only_results(const fs::path& dir) {
  const std::set<std::string> ours = result_file_names(dir);
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!ours.count(it->path().filename().string()) || !it->is_regular_file()) return false;
  }
  return !ec;
}

void install(const fs::path& tmp, const fs::path& target, const std::vector<std::string>& written) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!fs::exists(st)) {
    fs::rename(tmp, target, ec);
    if (ec) throw WriteFailure("cannot rename the temporary folder into place: " + ec.message());
    return;
  }
  if (fs::is_symlink(st) || !holds_only_results(target)) {
    // Never move or delete what the user keeps there (think `-o .`).
    install_file_by_file(tmp, target, written);
    return;
  }
  // An old result set: swap the whole folder.
  const fs::path old = unused_name(target.parent_path(), target.filename().string() + ".old-");
  fs::rename(target, old, ec);
  if (ec) {  // e.g. OUTDIR is a mount point
    install_file_by_file(tmp, target, written);
    return;
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignore;
    fs::rename(old, target, ignore);
    throw WriteFailure("cannot rename the temporary folder into place: " + ec.message());
  }
  fs::remove_all(old, ec);  // the new set is in place; a leftover old folder is only untidy
}

}  // namespace

void write_results(const Results& results, const std::string& outdir) {
  const auto fail = [&](const std::string& why) -> RuntimeError {
    return RuntimeError("cannot write results to '" + outdir + "': " + why);
  };
  if (outdir.empty()) throw fail("empty folder name");
  try {
    fs::path target = fs::absolute(fs::path(outdir)).lexically_normal();
    if (!target.has_filename()) target = target.parent_path();  // "out/" -> "out"
    if (!target.has_filename() || target == target.root_path()) throw WriteFailure("not a folder for results");
    const fs::path parent = target.parent_path();

    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) throw WriteFailure("cannot create '" + parent.string() + "': " + ec.message());
    if (!fs::is_directory(parent, ec)) throw WriteFailure("'" + parent.string() + "' is not a folder");
    const fs::file_status st = fs::status(target, ec);
    if (fs::exists(st) && !fs::is_directory(st)) throw WriteFailure("it exists and is not a folder");

    const fs::path tmp = make_unique_folder(parent, target.filename().string() + ".tmp-");
    FolderGuard guard(tmp);
    std::vector<std::string> written;
    const auto add = [&](const std::string& name) {
      written.push_back(name);
      return tmp / name;
    };

    const ColorScale scale = make_color_scale(results);
    {
      TextFile summary(add("summary.json"));
      summary.buffer() = results_summary_json(results);
      summary.close();
    }
    for (const FaceResult& fr : results.faces) {
      const std::size_t n = fr.grid.texel_count();
      const std::string& name = fr.grid.name;
      if (fr.direct_lux.size() != n || fr.indirect_lux.size() != n || (!fr.whole() && fr.cell_area_m2.size() != n))
        throw WriteFailure("internal error: " + name + " holds " + std::to_string(fr.direct_lux.size()) + " values for " +
                           std::to_string(n) + " texels");
      write_face_csv(fr, add(name + ".csv"));
      write_face_exr(fr, add(name + ".exr"));
      write_face_png(fr, scale, add(name + ".png"));
    }
    if (!results.sensors.empty()) write_sensors_csv(results.sensors, add("sensors.csv"));
    for (const AreaResult& a : results.areas) {
      write_points_csv(a.points, a.height, a.E_lux, &a.Ez_lux, add("area_" + a.name + ".csv"));
      if (a.surrounding.present)
        write_points_csv(a.surrounding.points, a.height, a.surrounding.E_lux, nullptr, add("surrounding_" + a.name + ".csv"));
    }

    const fs::file_status st2 = fs::status(target, ec);
    if (fs::exists(st2) && !fs::is_directory(st2)) throw WriteFailure("it exists and is not a folder");
    install(tmp, target, written);
    if (!fs::exists(tmp)) guard.release();  // renamed into place; otherwise the guard removes it
  } catch (const WriteFailure& e) {
    throw fail(e.what());
  } catch (const fs::filesystem_error& e) {
    throw fail(e.code().message());
  } catch (const std::bad_alloc&) {
    throw fail("out of memory");
  }
}

}  // namespace luxgrid
