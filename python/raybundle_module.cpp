// `import raybundle`: the renderer from Python (pybind11). Every parameter
// goes through the same method table, specs and checks as the CLI's flags,
// with Python keywords as its origin, so a bad value raises ValueError with
// the CLI's message spelled the Python way ("gather_radius: ...").
#include "rb/core/error.h"
#include "rb/image/image_io.h"
#include "rb/render/budget.h"
#include "rb/scene/loader.h"
#include "rb/transport/methods.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>

namespace py = pybind11;
using namespace rb;

namespace {

static_assert(sizeof(Rgb) == 3 * sizeof(float), "a Film is a packed float RGB array");

// A float32 (H, W, 3) array over the Film's own pixels: the Film moves into
// the capsule that owns the memory, so nothing is copied.
py::array_t<float> toArray(Film film) {
    auto* owned = new Film(std::move(film));
    py::capsule owner(owned, [](void* p) { delete static_cast<Film*>(p); });
    const py::ssize_t w = owned->width(), h = owned->height();
    return py::array_t<float>({h, w, py::ssize_t(3)},
                              {w * py::ssize_t(sizeof(Rgb)), py::ssize_t(sizeof(Rgb)), py::ssize_t(sizeof(float))},
                              &owned->pixels().data()->r, owner);
}

Film toFilm(const py::array_t<float, py::array::c_style | py::array::forcecast>& a, const char* what) {
    if (a.ndim() != 3 || a.shape(2) != 3)
        throw py::value_error(std::string(what) + ": expected an array of shape (height, width, 3)");
    Film f(int(a.shape(1)), int(a.shape(0)));
    std::memcpy(&f.pixels().data()->r, a.data(), size_t(a.size()) * sizeof(float));
    return f;
}

// Keyword arguments as parameters of Python origin; names use '_' for the CLI's '-'.
void addKeywords(ParameterSet& set, const py::kwargs& kwargs) {
    for (const auto& item : kwargs) {
        std::string name = py::str(item.first);
        for (char& c : name)
            if (c == '_') c = '-';
        const py::handle v = item.second;
        const ParameterOrigin origin = ParameterOrigin::keyword();
        if (py::isinstance<py::bool_>(v)) set.set(name, v.cast<bool>(), origin);   // before int: bool is an int
        else if (py::isinstance<py::int_>(v)) set.set(name, v.cast<int64_t>(), origin);
        else if (py::isinstance<py::float_>(v)) set.set(name, v.cast<double>(), origin);
        else if (py::isinstance<py::str>(v)) set.set(name, v.cast<std::string>(), origin);
        else
            throw InputError(origin.field(name) + ": expected a number, a string or True/False, got " +
                             std::string(py::str(v.get_type().attr("__name__"))));
    }
}

LoadOptions loadOptions(const Method& method, std::optional<std::pair<int, int>> resolution, int patches) {
    LoadOptions o;
    if (patches < 0) throw InputError("patches: must be >= 0, got " + std::to_string(patches));
    o.targetPatches = patches;
    if (resolution) {
        const auto [w, h] = *resolution;
        if (w < 1 || h < 1 || w > 16384 || h > 16384)
            throw InputError("resolution: (" + std::to_string(w) + ", " + std::to_string(h) +
                             ") is not (width, height) with 1 <= width, height <= 16384");
        o.width = w;
        o.height = h;
    }
    if (method.prepareScene) method.prepareScene(o, /*edgeFractionGiven=*/false);
    return o;
}

// One render in progress: what raybundle.render runs to its end and
// raybundle.Render hands out step by step.
class Render {
public:
    Render(const std::string& scene, const std::string& method, std::optional<int64_t> iterations,
           std::optional<double> time, std::optional<int64_t> seed, std::optional<int> threads,
           std::optional<std::pair<int, int>> resolution, int patches, const py::kwargs& parameters) {
        ParameterSet given;
        const ParameterOrigin k = ParameterOrigin::keyword();
        given.set("method", method, k);
        if (iterations) given.set("iterations", *iterations, k);
        if (time) given.set("time", *time, k);
        if (seed) given.set("seed", *seed, k);
        if (threads) given.set("threads", int64_t(*threads), k);
        addKeywords(given, parameters);
        m_run = resolveRun(std::move(given), /*quiet=*/true, scene);
        completeBudget(m_run);
        const Method& m = findMethod(m_run.settings.method);
        if (m_run.settings.threads > 0)
            m_threads.emplace(tbb::global_control::max_allowed_parallelism, size_t(m_run.settings.threads));
        LoadOptions o = loadOptions(m, resolution, patches);
        limitMemory(o, m, m_run);
        m_scene = loadScene(scene, o);
        m_warnings = m_scene->warnings();
        m_integrator = createIntegrator(*m_scene, m_run.settings, m_run.parameters);
    }

    /// Runs up to `count` iterations, fewer where the budget ends; false once
    /// it has ended. The GIL is released; Ctrl-C raises KeyboardInterrupt
    /// between iterations.
    bool step(int64_t count) {
        if (finished()) return false;
        const double before = m_elapsed;
        const auto start = std::chrono::steady_clock::now();
        auto lastCheck = start;
        bool interrupted = false;
        {
            py::gil_scoped_release release;
            for (int64_t i = 0; i < count && !finished(); ++i) {
                m_integrator->iterate(m_done++);
                const auto now = std::chrono::steady_clock::now();
                m_elapsed = before + std::chrono::duration<double>(now - start).count();
                if (now - lastCheck > std::chrono::milliseconds(50)) {
                    lastCheck = now;
                    py::gil_scoped_acquire gil;
                    if (PyErr_CheckSignals() != 0) {
                        interrupted = true;
                        break;
                    }
                }
            }
        }
        if (interrupted) throw py::error_already_set();
        return true;
    }

    bool finished() const { return m_done > 0 && budgetReached(m_run.settings, m_done, m_elapsed); }
    py::array_t<float> image() const { return toArray(m_integrator->image()); }
    int64_t iterations() const { return m_done; }
    int64_t estimates() const { return m_integrator->estimateCount(); }
    double elapsed() const { return m_elapsed; }
    const std::vector<std::string>& warnings() const { return m_warnings; }
    std::string describe() const { return m_integrator->describe(); }

private:
    RunParameters m_run;
    std::optional<tbb::global_control> m_threads;
    std::unique_ptr<Scene> m_scene;
    std::unique_ptr<Integrator> m_integrator;
    std::vector<std::string> m_warnings;
    int64_t m_done = 0;
    double m_elapsed = 0;

public:
    int64_t every = 1;   ///< iterations per step of the Python iterator
};

py::dict errorsDict(const Film& a, const Film& b) {
    const ImageErrors e = compareImages(a, b);
    py::dict d;
    d["relative_l1"] = e.relativeL1;
    d["rmse"] = e.rmse;
    d["rel_mse"] = e.relMse;
    return d;
}

Film filmOf(const py::object& o, const char* what) {
    if (py::isinstance<py::str>(o)) return readImage(o.cast<std::string>());
    return toFilm(o.cast<py::array_t<float, py::array::c_style | py::array::forcecast>>(), what);
}

}  // namespace

PYBIND11_MODULE(raybundle, m) {
    m.doc() = "Physically based global illumination by stochastic iteration (Szirmay-Kalos 1998)";
    // The CLI's one-line messages, as ValueError.
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });

    py::class_<Render>(m, "Render", R"(A render in progress: iterate it for the image after each step.

    r = raybundle.Render("cornell", iterations=200, every=50)
    for image in r:   # numpy float32 (height, width, 3), after 50, 100, 150, 200
        print(r.iterations, r.estimates, r.elapsed))")
        .def(py::init([](const std::string& scene, const std::string& method, std::optional<int64_t> iterations,
                         std::optional<double> time, std::optional<int64_t> seed, std::optional<int> threads,
                         std::optional<std::pair<int, int>> resolution, int patches, int64_t every,
                         const py::kwargs& kwargs) {
                 if (every < 1) throw InputError("every: must be >= 1, got " + std::to_string(every));
                 auto r = std::make_unique<Render>(scene, method, iterations, time, seed, threads, resolution,
                                                   patches, kwargs);
                 r->every = every;
                 return r;
             }),
             py::arg("scene"), py::arg("method") = "bundle", py::arg("iterations") = py::none(),
             py::arg("time") = py::none(), py::arg("seed") = py::none(), py::arg("threads") = py::none(),
             py::arg("resolution") = py::none(), py::arg("patches") = 0, py::arg("every") = 1)
        .def("step", &Render::step, py::arg("count") = 1,
             "Run up to `count` iterations; False once the budget has ended.")
        .def("image", &Render::image, "The current estimate, float32 (height, width, 3).")
        .def_property_readonly("iterations", &Render::iterations)
        .def_property_readonly("estimates", &Render::estimates, "Estimates averaged into the image.")
        .def_property_readonly("elapsed", &Render::elapsed, "Seconds spent iterating.")
        .def_property_readonly("finished", &Render::finished)
        .def_property_readonly("warnings", &Render::warnings, "The scene reader's warnings.")
        .def("describe", &Render::describe)
        .def("__iter__", [](py::object self) { return self; })
        .def("__next__", [](py::object self) {
            Render& r = self.cast<Render&>();
            if (!r.step(r.every)) throw py::stop_iteration();
            return r.image();
        });

    m.def(
        "render",
        [](const std::string& scene, const std::string& method, std::optional<int64_t> iterations,
           std::optional<double> time, std::optional<int64_t> seed, std::optional<int> threads,
           std::optional<std::pair<int, int>> resolution, int patches, const py::kwargs& kwargs) {
            Render r(scene, method, iterations, time, seed, threads, resolution, patches, kwargs);
            while (r.step(std::numeric_limits<int64_t>::max())) {
            }
            return r.image();
        },
        R"(Render `scene` (a built-in name or a scene file) to a float32 (height, width, 3) array.

Keywords are the CLI's parameters with '_' for '-': gather_radius=1, direct="bundle", ...)",
        py::arg("scene"), py::arg("method") = "bundle", py::arg("iterations") = py::none(),
        py::arg("time") = py::none(), py::arg("seed") = py::none(), py::arg("threads") = py::none(),
        py::arg("resolution") = py::none(), py::arg("patches") = 0);

    m.def(
        "load_scene",
        [](const std::string& scene) {
            auto s = loadScene(scene);
            py::dict d;
            d["name"] = s->name();
            d["patches"] = s->patches().size();
            d["width"] = s->camera().width();
            d["height"] = s->camera().height();
            const Rgb p = s->emittedPower();
            d["emitted_power"] = py::make_tuple(p.r, p.g, p.b);
            d["warnings"] = s->warnings();
            return d;
        },
        "A scene as modelled: its name, patch count, resolution, emitted power and the reader's warnings.",
        py::arg("scene"));
    m.def("compare", [](const py::object& a, const py::object& b) { return errorsDict(filmOf(a, "a"), filmOf(b, "b")); },
          "relative_l1, rmse and rel_mse of image `a` against reference `b` (arrays or image files).", py::arg("a"),
          py::arg("b"));
    m.def("read_image", [](const std::string& path) { return toArray(readImage(path)); },
          "An EXR or PFM image as a float32 (height, width, 3) array.", py::arg("path"));
    m.def("write_exr", [](const std::string& path, const py::object& image) { writeExr(path, filmOf(image, "image")); },
          "Write a (height, width, 3) array as a linear float EXR, atomically.", py::arg("path"), py::arg("image"));
    m.attr("methods") = methodNames();
    m.attr("builtin_scenes") = builtinSceneNames();
}
