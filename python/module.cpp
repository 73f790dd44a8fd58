// The Python module luxgrid._luxgrid: a thin nanobind layer over the C++ library (no second
// implementation). Face arrays are views of the Results' own float32 vectors, kept alive by a
// capsule; the engine releases the GIL while it builds kernels and computes.
#include <luxgrid/luxgrid.hpp>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using Array2 = nb::ndarray<nb::numpy, float, nb::ndim<2>>;

PyObject* g_error = nullptr;         // luxgrid.Error
PyObject* g_input_error = nullptr;   // luxgrid.InputError(Error, ValueError)
PyObject* g_device_error = nullptr;  // luxgrid.DeviceError(Error)

nb::object json_loads(const std::string& text) { return nb::module_::import_("json").attr("loads")(text); }
std::string json_dumps(nb::handle obj) { return nb::cast<std::string>(nb::module_::import_("json").attr("dumps")(obj)); }

luxgrid::Vec3 vec3(const std::vector<double>& v, const char* what) {
  if (v.size() != 3) throw luxgrid::InputError(std::string(what) + ": expected 3 numbers, got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

// A float32 (nv, nu) array that views `data` and keeps `owner` alive.
template <class Owner>
Array2 view(const float* data, std::size_t nv, std::size_t nu, std::shared_ptr<Owner> owner) {
  auto* keep = new std::shared_ptr<Owner>(std::move(owner));
  nb::capsule cap(keep, [](void* p) noexcept { delete static_cast<std::shared_ptr<Owner>*>(p); });
  return Array2(const_cast<float*>(data), {nv, nu}, cap);
}

// A new float32 (nv, nu) array owning `values`.
Array2 owned(std::vector<float> values, std::size_t nv, std::size_t nu) {
  auto* keep = new std::vector<float>(std::move(values));
  nb::capsule cap(keep, [](void* p) noexcept { delete static_cast<std::vector<float>*>(p); });
  return Array2(keep->data(), {nv, nu}, cap);
}

struct PyResults {
  std::shared_ptr<const luxgrid::Results> r;
};

struct PyFace {
  std::shared_ptr<const luxgrid::Results> r;
  std::size_t index = 0;
  const luxgrid::FaceResult& face() const { return r->faces[index]; }
  std::size_t nv() const { return static_cast<std::size_t>(face().grid.nv); }
  std::size_t nu() const { return static_cast<std::size_t>(face().grid.nu); }
  Array2 coordinate(int axis) const {
    const luxgrid::FaceGrid& g = face().grid;
    std::vector<float> out(g.texel_count());
    for (int iv = 0; iv < g.nv; ++iv)
      for (int iu = 0; iu < g.nu; ++iu)
        out[static_cast<std::size_t>(iv * g.nu + iu)] = static_cast<float>(g.texel_centre(iu, iv)[static_cast<std::size_t>(axis)]);
    return owned(std::move(out), nv(), nu());
  }
};

luxgrid::Scene scene_from_dict(nb::handle d, const std::string& base_dir, const std::string& file_name,
                               luxgrid::PhotometryCache* cache) {
  return luxgrid::parse_scene(json_dumps(d), file_name, base_dir, cache);
}

}  // namespace

NB_MODULE(_luxgrid, m) {
  m.doc() = "luxgrid: GPU lighting calculation (direct illuminance on OpenCL, CIE Basic Method, radiosity)";
  m.attr("__version__") = luxgrid::k_version_string;

  g_error = PyErr_NewException("luxgrid.Error", PyExc_Exception, nullptr);
  nb::object bases = nb::make_tuple(nb::handle(g_error), nb::handle(PyExc_ValueError));
  g_input_error = PyErr_NewException("luxgrid.InputError", bases.ptr(), nullptr);
  g_device_error = PyErr_NewException("luxgrid.DeviceError", g_error, nullptr);
  m.attr("Error") = nb::handle(g_error);
  m.attr("InputError") = nb::handle(g_input_error);
  m.attr("DeviceError") = nb::handle(g_device_error);
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const luxgrid::InputError& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const luxgrid::DeviceError& e) {
      PyErr_SetString(g_device_error, e.what());
    } catch (const luxgrid::Error& e) {  // RuntimeError: no device, an unwritable folder
      PyErr_SetString(g_error, e.what());
    }
  });

  nb::class_<luxgrid::PhotometryCache>(m, "PhotometryCache",
                                       "Photometric files already read: pass one to several Scene.from_dict calls "
                                       "(a sweep's variants) and each file is read once.")
      .def(nb::init<>())
      .def("__len__", [](const luxgrid::PhotometryCache& c) { return c.by_path.size(); });

  nb::class_<luxgrid::Scene>(m, "Scene", "A luxgrid-scene/1 scene, validated, with its photometry loaded.")
      .def_static("from_dict", &scene_from_dict, "d"_a, "base_dir"_a = ".", "file_name"_a = "<dict>",
                  "cache"_a = nb::none(),
                  "The scene of a dict in the scene-file format; photometry paths relative to base_dir, "
                  "file_name in messages; files already in `cache` (a PhotometryCache) are not read again.")
      .def("to_dict", [](const luxgrid::Scene& s) { return json_loads(luxgrid::scene_to_json(s)); })
      .def_prop_ro("name", [](const luxgrid::Scene& s) { return s.name; })
      .def_prop_ro("luminaire_count", [](const luxgrid::Scene& s) { return s.luminaires.size(); })
      .def("geometry_key", &luxgrid::scene_geometry_key,
           "Equal keys: the scenes differ at most in luminaire poses and fluxes (one Engine serves both).");

  m.def("load_scene", &luxgrid::load_scene, "path"_a, "Loads and validates a scene file and its photometry.");

  nb::class_<PyFace>(m, "Face", "One face's texels: float32 arrays of shape (nv, nu), v-major, NaN for absent cells.")
      .def_prop_ro("name", [](const PyFace& f) { return std::string(f.face().grid.name); })
      .def_prop_ro("direct", [](const PyFace& f) { return view(f.face().direct_lux.data(), f.nv(), f.nu(), f.r); }, nb::rv_policy::reference)
      .def_prop_ro("indirect", [](const PyFace& f) { return view(f.face().indirect_lux.data(), f.nv(), f.nu(), f.r); }, nb::rv_policy::reference)
      .def_prop_ro("lux",
                   [](const PyFace& f) {
                     std::vector<float> v(f.face().direct_lux.size());
                     for (std::size_t i = 0; i < v.size(); ++i) v[i] = f.face().total_lux(i);
                     return owned(std::move(v), f.nv(), f.nu());
                   },
                   nb::rv_policy::move)
      .def_prop_ro("x", [](const PyFace& f) { return f.coordinate(0); }, nb::rv_policy::move)
      .def_prop_ro("y", [](const PyFace& f) { return f.coordinate(1); }, nb::rv_policy::move)
      .def_prop_ro("z", [](const PyFace& f) { return f.coordinate(2); }, nb::rv_policy::move);

  nb::class_<PyResults>(m, "Results", "What one Engine.compute() produced; independent of the engine.")
      .def_prop_ro("summary", [](const PyResults& r) { return json_loads(luxgrid::results_summary_json(*r.r)); },
                   nb::rv_policy::move, "The summary.json object as a dict.")
      .def("face",
           [](const PyResults& r, const std::string& name) {
             for (std::size_t i = 0; i < r.r->faces.size(); ++i)
               if (r.r->faces[i].grid.name == name) return PyFace{r.r, i};
             throw luxgrid::InputError("no face named '" + name + "'");
           },
           "name"_a)
      .def_prop_ro("faces", [](const PyResults& r) {
        std::vector<std::string> names;
        for (const auto& f : r.r->faces) names.emplace_back(f.grid.name);
        return names;
      });

  nb::class_<luxgrid::Engine>(m, "Engine", "Computes one scene on one OpenCL device. One engine per thread.")
      .def(
          "__init__",
          [](luxgrid::Engine* self, const luxgrid::Scene& scene, std::optional<std::string> device,
             std::optional<std::string> indirect, const std::string& exchange) {
            luxgrid::EngineOptions o;
            o.device = device.value_or("");
            if (exchange == "dense") o.exchange = luxgrid::RadiosityExchange::dense;
            else if (exchange == "hierarchical") o.exchange = luxgrid::RadiosityExchange::hierarchical;
            else if (exchange != "auto")
              throw luxgrid::InputError("exchange: expected 'auto', 'dense' or 'hierarchical', got '" + exchange + "'");
            if (indirect) {
              if (*indirect == "basic") o.indirect = luxgrid::IndirectMode::basic;
              else if (*indirect == "radiosity") o.indirect = luxgrid::IndirectMode::radiosity;
              else if (*indirect == "none") o.direct_only = true;
              else throw luxgrid::InputError("indirect: expected 'basic', 'radiosity' or 'none', got '" + *indirect + "'");
            }
            luxgrid::Scene copy = scene;
            nb::gil_scoped_release release;
            new (self) luxgrid::Engine(std::move(copy), o);
          },
          "scene"_a, "device"_a = nb::none(), "indirect"_a = nb::none(), "exchange"_a = "auto",
          "exchange: the radiosity exchange, 'auto' (dense up to 8192 patches), 'dense' or 'hierarchical'.")
      .def(
          "compute",
          [](luxgrid::Engine& e) {
            luxgrid::Results r;
            {
              nb::gil_scoped_release release;
              r = e.compute();
            }
            return PyResults{std::make_shared<const luxgrid::Results>(std::move(r))};
          },
          "One full update; the GIL is released meanwhile.")
      .def(
          "set_luminaire_pose",
          [](luxgrid::Engine& e, std::size_t i, const std::vector<double>& position, const std::vector<double>& rotation_deg) {
            e.set_luminaire_pose(i, vec3(position, "position"), vec3(rotation_deg, "rotation_deg"));
          },
          "index"_a, "position"_a, "rotation_deg"_a = std::vector<double>{0.0, 0.0, 0.0})
      .def(
          "set_luminaire_flux",
          [](luxgrid::Engine& e, std::size_t i, std::optional<double> flux_lm, double multiplier) {
            e.set_luminaire_flux(i, flux_lm, multiplier);
          },
          "index"_a, "flux_lm"_a = nb::none(), "multiplier"_a = 1.0)
      .def(
          "update_from",
          &luxgrid::Engine::set_luminaires_from,
          "Takes the luminaire poses and fluxes of a scene of the same geometry (a sweep's variant).",
          "scene"_a)
      .def_prop_ro("device_name", &luxgrid::Engine::device_name)
      .def_prop_ro("indirect_mode", &luxgrid::Engine::indirect_mode)
      .def_prop_ro("scene", [](const luxgrid::Engine& e) { return e.scene(); }, nb::rv_policy::copy);

  m.def(
      "read_photometry",
      [](const std::string& path) {
        const luxgrid::Photometry p = luxgrid::read_photometry_file(path);
        nb::dict d = nb::cast<nb::dict>(json_loads(luxgrid::photometry_to_json(p)));
        d["c_deg"] = p.c_deg;
        d["gamma_deg"] = p.gamma_deg;
        std::vector<float> cd(p.candela.begin(), p.candela.end());
        d["candela"] = owned(std::move(cd), p.c_deg.size(), p.gamma_deg.size());
        return d;
      },
      "path"_a, "The file's model: the photometry --json fields, the expanded angle lists and candela[c, gamma].");
}
