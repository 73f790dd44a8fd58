// `luxgrid sweep`: variants of one scene by JSON-pointer overrides. Variants that differ only in
// luminaire poses and fluxes reuse one Engine (only the luminaire table is re-uploaded); any
// other change (geometry, grids, reflectances, photometry, the implied luminaire plane) builds
// a new one, with the photometric files read once for the whole sweep. With --jobs N, N worker
// processes, each with its own OpenCL context, take every N-th variant; the parent writes the
// lines in variant order.
#include "app/sweep_command.hpp"

#include <luxgrid/luxgrid.hpp>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace luxgrid::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Axis {
  std::string pointer;  // as given
  json::json_pointer at;
  std::vector<json> values;
};

// "POINTER=V1,V2,..." -> the pointer and the JSON array [V1,V2,...]; InputError (exit 2) when
// the sweep itself is wrong.
Axis parse_axis(const std::string& text, const json& scene) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set " + text + ": expected POINTER=V1,V2,...");
  Axis a;
  a.pointer = text.substr(0, eq);
  try {
    a.at = json::json_pointer(a.pointer);
  } catch (const json::exception& e) {
    throw InputError("--set " + a.pointer + ": not a JSON pointer (" + e.what() + ")");
  }
  if (a.at.empty()) throw InputError("--set " + a.pointer + ": the pointer must name a key inside the scene");
  // The pointer may add an optional key, but its parent must exist (a typo in the path is caught).
  if (!scene.contains(a.at.parent_pointer()))
    throw InputError("--set " + a.pointer + ": " + a.at.parent_pointer().to_string() + " is not in the scene");
  json values;
  try {
    values = json::parse("[" + text.substr(eq + 1) + "]");
  } catch (const json::exception&) {
    throw InputError("--set " + a.pointer + ": the values '" + text.substr(eq + 1) + "' are not a JSON list");
  }
  if (values.empty()) throw InputError("--set " + a.pointer + ": no values");
  for (auto& v : values) a.values.push_back(v);
  return a;
}

class VariantRunner {
 public:
  VariantRunner(const SweepOptions& o, std::string base_dir) : options_(o), base_dir_(std::move(base_dir)) {}

  // One variant's line (without the newline).
  std::string run(std::size_t index, const json& doc, const json& set) {
    json line = {{"variant", index}, {"set", set}};
    try {
      Scene scene = parse_scene(doc.dump(), options_.scene_file, base_dir_, &photometry_);
      if (!engine_ || scene_geometry_key(scene) != engine_->geometry_key()) {
        engine_.reset();
        EngineOptions eo;
        eo.device = options_.device;
        engine_ = std::make_unique<Engine>(std::move(scene), eo);
      } else {
        engine_->set_luminaires_from(scene);
      }
      line["summary"] = json::parse(results_summary_json(engine_->compute()));
    } catch (const InputError& e) {
      line["error"] = e.what();
    }
    return line.dump();
  }

 private:
  const SweepOptions& options_;
  std::string base_dir_;
  PhotometryCache photometry_;
  std::unique_ptr<Engine> engine_;
};

// The variant's document and its "set" object; the first axis varies slowest.
void variant(const json& base, const std::vector<Axis>& axes, std::size_t index, json& doc, json& set) {
  doc = base;
  set = json::object();
  std::size_t rest = index;
  std::vector<std::size_t> pick(axes.size());
  for (std::size_t k = axes.size(); k-- > 0;) {
    pick[k] = rest % axes[k].values.size();
    rest /= axes[k].values.size();
  }
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const json& v = axes[k].values[pick[k]];
    set[axes[k].pointer] = v;
    try {
      doc[axes[k].at] = v;
    } catch (const json::exception& e) {  // e.g. an index past the end of an array
      throw InputError(axes[k].pointer + ": " + e.what());
    }
  }
}

void progress(bool show, std::size_t done, std::size_t total) {
  if (!show) return;
  std::fprintf(stderr, "\rluxgrid: sweep %zu/%zu", done, total);
  if (done == total) std::fprintf(stderr, "\r%40s\r", "");
  std::fflush(stderr);
}

void write_all(int fd, const std::string& text) {
  std::size_t at = 0;
  while (at < text.size()) {
    const ssize_t n = ::write(fd, text.data() + at, text.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent is gone; nothing left to tell
    at += static_cast<std::size_t>(n);
  }
}

}  // namespace

void register_sweep_command(CLI::App& app, SweepOptions& o) {
  auto* sweep = app.add_subcommand("sweep", "Compute the cartesian product of scene variants, one JSON line each");
  sweep->add_option("SCENE", o.scene_file, "Scene file (luxgrid-scene/1 JSON)")->required();
  sweep->add_option("--set", o.sets, "POINTER=V1,V2,... (a JSON pointer into the scene and its values; repeat)")
      ->required();
  sweep->add_option("-o,--output", o.output, "Write the JSON lines to this file (default: stdout)");
  sweep->add_option("--jobs", o.jobs, "Worker processes, each with its own OpenCL context (default 1)")
      ->check(CLI::Range(1, 256));
  sweep->add_option("--device", o.device, "OpenCL device: index, cpu, gpu or part of the name");
  sweep->add_flag("-q,--quiet", o.quiet, "No progress on stderr");
}

int run_sweep_command(const SweepOptions& o) {
  std::ifstream in(o.scene_file, std::ios::binary);
  if (!in) throw InputError(o.scene_file + ": cannot open the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  json base;
  try {
    base = json::parse(text.str());
  } catch (const json::exception& e) {
    throw InputError(o.scene_file + ": invalid JSON: " + e.what());
  }
  if (!base.is_object()) throw InputError(o.scene_file + ": the scene must be a JSON object");
  std::vector<Axis> axes;
  std::size_t total = 1;
  for (const std::string& s : o.sets) {
    axes.push_back(parse_axis(s, base));
    if (total > 10000000 / axes.back().values.size()) throw InputError("--set: more than 10 000 000 variants");
    total *= axes.back().values.size();
  }
  const std::string base_dir = fs::path(o.scene_file).parent_path().string();

  // Output: a temporary file renamed into place at the end, so a failed sweep leaves no
  // half-written FILE.jsonl.
  std::FILE* out = stdout;
  std::string tmp_path;
  if (!o.output.empty()) {
    tmp_path = o.output + ".tmp-" + std::to_string(::getpid());
    out = std::fopen(tmp_path.c_str(), "wb");
    if (!out) throw RuntimeError("cannot write '" + o.output + "': " + std::strerror(errno));
  }
  const bool show = !o.quiet && isatty(STDERR_FILENO);
  const auto line_of = [&](VariantRunner& runner, std::size_t i) {
    json doc, set;
    try {
      variant(base, axes, i, doc, set);
    } catch (const InputError& e) {
      return json{{"variant", i}, {"set", set}, {"error", e.what()}}.dump();
    }
    return runner.run(i, doc, set);
  };

  const auto jobs = static_cast<std::size_t>(std::min<long long>(o.jobs, static_cast<long long>(total)));
  if (jobs <= 1) {
    VariantRunner runner(o, base_dir);
    for (std::size_t i = 0; i < total; ++i) {
      std::fprintf(out, "%s\n", line_of(runner, i).c_str());
      progress(show, i + 1, total);
    }
  } else {
    // Workers are forked before any OpenCL context exists in this process.
    std::vector<pid_t> pids;
    std::vector<int> fds;
    for (std::size_t w = 0; w < jobs; ++w) {
      int p[2];
      if (::pipe(p) != 0) throw RuntimeError(std::string("cannot create a pipe: ") + std::strerror(errno));
      const pid_t pid = ::fork();
      if (pid < 0) throw RuntimeError(std::string("cannot start a worker: ") + std::strerror(errno));
      if (pid == 0) {
        ::close(p[0]);
        int status = 0;
        try {
          VariantRunner runner(o, base_dir);
          for (std::size_t i = w; i < total; i += jobs) write_all(p[1], line_of(runner, i) + "\n");
        } catch (const std::exception& e) {
          std::fprintf(stderr, "luxgrid: error: sweep worker %zu: %s\n", w, e.what());
          status = 1;
        }
        ::close(p[1]);
        ::_exit(status);
      }
      ::close(p[1]);
      pids.push_back(pid);
      fds.push_back(p[0]);
    }
    // Lines arrive per worker in its own order (w, w + jobs, ...); write them in variant order.
    std::vector<std::string> pending(jobs);
    std::map<std::size_t, std::string> ready;
    std::size_t next = 0, open = jobs;
    std::vector<std::size_t> worker_next(jobs);
    for (std::size_t w = 0; w < jobs; ++w) worker_next[w] = w;
    while (open > 0) {
      std::vector<pollfd> pfd;
      std::vector<std::size_t> who;
      for (std::size_t w = 0; w < jobs; ++w)
        if (fds[w] >= 0) {
          pfd.push_back({fds[w], POLLIN, 0});
          who.push_back(w);
        }
      if (::poll(pfd.data(), pfd.size(), -1) < 0 && errno != EINTR) break;
      for (std::size_t k = 0; k < pfd.size(); ++k) {
        if (!(pfd[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        const std::size_t w = who[k];
        char buf[65536];
        const ssize_t n = ::read(fds[w], buf, sizeof buf);
        if (n > 0) {
          pending[w].append(buf, static_cast<std::size_t>(n));
          std::size_t nl;
          while ((nl = pending[w].find('\n')) != std::string::npos) {
            ready[worker_next[w]] = pending[w].substr(0, nl);
            worker_next[w] += jobs;
            pending[w].erase(0, nl + 1);
          }
        } else if (n == 0 || errno != EINTR) {
          ::close(fds[w]);
          fds[w] = -1;
          --open;
        }
      }
      for (auto it = ready.find(next); it != ready.end(); it = ready.find(next)) {
        std::fprintf(out, "%s\n", it->second.c_str());
        ready.erase(it);
        progress(show, ++next, total);
      }
    }
    bool failed = false;
    for (pid_t pid : pids) {
      int status = 0;
      ::waitpid(pid, &status, 0);
      failed = failed || !WIFEXITED(status) || WEXITSTATUS(status) != 0;
    }
    if (failed || next != total) {
      if (out != stdout) {
        std::fclose(out);
        std::remove(tmp_path.c_str());
      }
      throw RuntimeError("a sweep worker failed; " + std::to_string(next) + " of " + std::to_string(total) +
                         " variants were computed");
    }
  }
  if (out != stdout) {
    const bool ok = std::fflush(out) == 0 && std::ferror(out) == 0;
    std::fclose(out);
    if (!ok || std::rename(tmp_path.c_str(), o.output.c_str()) != 0) {
      std::remove(tmp_path.c_str());
      throw RuntimeError("cannot write '" + o.output + "': " + std::strerror(errno));
    }
  }
  return 0;
}

}  // namespace luxgrid::cli
