// The `inkplay` Python module: the ink model for pipeline scripts (docs/plugins.md).
// A thin layer over app::Shot (the simulation, its paper, its stamps and checkpoints) and the
// CLI's own FrameSource / FrameSink (files in and out, colour-managed), so a shot
// driven from Python gives the CLI's frames bit for bit.

#include "art/direction.h"
#include "app/frame_sink.h"
#include "image/pixels.h"
#include "app/frame_source.h"
#include "app/shot.h"
#include "app/shot_checkpoint.h"
#include "color/color_pipeline.h"
#include "common/error.h"
#include "config/param_set.h"
#include "io/checkpoint.h"
#include "sim/render.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <OpenImageIO/filesystem.h>

#include <dlfcn.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace inkplay;

namespace {

/// The shipped OCIO config: beside the module in the build tree (build/ocio), or
/// installed under share/inkplay (the module in lib/python3/dist-packages).
std::string shipped_colorconfig()
{
    Dl_info info{};
    std::string dir;
    if (dladdr(reinterpret_cast<void*>(&shipped_colorconfig), &info) && info.dli_fname)
        dir = OIIO::Filesystem::parent_path(info.dli_fname);
    for (const char* rel : {"/../../ocio/config.ocio", "/../ocio/config.ocio", "/../share/inkplay/ocio/config.ocio",
                            "/../../../share/inkplay/ocio/config.ocio"})
        if (OIIO::Filesystem::exists(dir + rel))
            return dir + rel;
    return INKPLAY_SOURCE_OCIO;
}

/// Keyword arguments as `key=value` overrides, written as a config file would.
std::vector<std::string> assignments(const py::kwargs& kwargs)
{
    std::vector<std::string> out;
    for (const auto& [key, value] : kwargs) {
        std::string text;
        if (py::isinstance<py::bool_>(value)) {
            text = value.cast<bool>() ? "true" : "false";
        } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
            for (const auto& v : value) {
                if (!text.empty())
                    text += ',';
                text += py::str(v).cast<std::string>();
            }
        } else {
            text = py::str(value).cast<std::string>();
        }
        out.push_back(key.cast<std::string>() + "=" + text);
    }
    return out;
}

/// A (height, width, 2) array of x and y per site (`what`, `units` for the message).
std::array<sim::Plane, 2> planes_from_array(const py::array& input, int width, int height, const char* what,
                                            const char* units)
{
    if (input.ndim() != 3 || input.shape(0) != height || input.shape(1) != width || input.shape(2) != 2)
        throw Error(ErrorKind::usage, std::string("deposit: ") + what + " must be an array of shape (" +
                                          std::to_string(height) + ", " + std::to_string(width) + ", 2): x and y " +
                                          units + ", y down");
    const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(input);
    const auto v = a.unchecked<3>();
    std::array<sim::Plane, 2> out{sim::Plane(width, height), sim::Plane(width, height)};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int k = 0; k < 2; ++k)
                out[k].at(x, y) = v(y, x, k);
    return out;
}

/// deposit's maps: {parameter: (height, width) array of its values}, each value checked
/// against the parameter's range (the first bad one named) like a config value.
std::map<std::string, sim::Plane> maps_from_arrays(const py::dict& maps, int width, int height)
{
    std::map<std::string, sim::Plane> out;
    for (const auto& [key, value] : maps) {
        const std::string name = py::str(key).cast<std::string>();
        const config::ParamDef* def = config::find_param(name);
        if (!def || !def->mappable)
            throw Error(ErrorKind::usage,
                        "deposit: maps: '" + name + "' takes no map; those that do: " + config::mappable_names());
        const py::array input = py::array::ensure(value);
        if (input.ndim() != 2 || input.shape(0) != height || input.shape(1) != width)
            throw Error(ErrorKind::usage, "deposit: maps: " + def->name + " must be an array of shape (" +
                                              std::to_string(height) + ", " + std::to_string(width) + ")");
        const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(input);
        const auto v = a.unchecked<2>();
        sim::Plane plane(width, height);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const float f = v(y, x);
                if (!(f >= def->range.min && f <= def->range.max) ||
                    (def->range.min_open && f == def->range.min))
                    throw Error(ErrorKind::usage, "deposit: maps: " + def->name + " at (" + std::to_string(x) +
                                                      ", " + std::to_string(y) + ") is " + py::str(py::float_(f))
                                                      .cast<std::string>() + ", outside " + config::describe_range(*def));
                plane.at(x, y) = f;
            }
        out[def->name] = std::move(plane);
    }
    return out;
}

/// An HxWxC array (float, or uint8/uint16 scaled to 0..1) as planes.
sim::FramePixels pixels_from_array(const py::array& input)
{
    if (input.ndim() != 3 || input.shape(2) < 3 || input.shape(2) > 4)
        throw Error(ErrorKind::usage, "deposit: expected an array of shape (height, width, 3 or 4), got ndim "
                                          + std::to_string(input.ndim()));
    float divisor = 1.f;
    if (input.dtype().kind() == 'u')  // divided, as OIIO converts integer pixels
        divisor = input.itemsize() == 1 ? 255.f : input.itemsize() == 2 ? 65535.f : 1.f;
    const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(input);
    const int h = int(a.shape(0)), w = int(a.shape(1)), c = int(a.shape(2));
    const auto px = a.unchecked<3>();
    sim::FramePixels out;
    for (auto& p : out.rgb)
        p.reset(w, h);
    if (c == 4)
        out.alpha.emplace(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            for (int k = 0; k < 3; ++k)
                out.rgb[k].at(x, y) = px(y, x, k) / divisor;
            if (c == 4)
                out.alpha->at(x, y) = px(y, x, 3) / divisor;
        }
    return out;
}

/// One plane as a read-only array that shares the simulation's memory.
py::array plane_view(const image::Plane& plane, py::handle owner)
{
    py::array_t<float> view({py::ssize_t(plane.height()), py::ssize_t(plane.width())},
                            {py::ssize_t(plane.stride() * sizeof(float)), py::ssize_t(sizeof(float))},
                            plane.row(0), owner);
    py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return view;
}

py::array_t<float> planes_copy(const std::vector<const image::Plane*>& planes)
{
    const int h = planes[0]->height(), w = planes[0]->width(), c = int(planes.size());
    py::array_t<float> out({h, w, c});
    auto o = out.mutable_unchecked<3>();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < c; ++k)
                o(y, x, k) = planes[k]->at(x, y);
    return out;
}

class PySimulation {
public:
    PySimulation(int width, int height, const std::optional<std::string>& config,
                 const std::optional<std::string>& paper_dir, const std::optional<std::string>& colorconfig,
                 const std::string& input, const py::kwargs& kwargs)
        : m_colorconfig(colorconfig.value_or(""))
    {
        if (width <= 0 || height <= 0)
            throw Error(ErrorKind::usage, "Simulation: width and height must be positive");
        app::Shot::Setup setup;
        setup.paper_dir = paper_dir.value_or("");
        setup.save_textures = !setup.paper_dir.empty();
        setup.input_id = input;
        m_session = std::make_unique<app::Shot>(config::resolve_params(config.value_or(""), assignments(kwargs)),
                                                width, height, setup);
    }
    PySimulation(std::unique_ptr<app::Shot> session, std::string colorconfig)
        : m_colorconfig(std::move(colorconfig)), m_session(std::move(session))
    {
    }

    static std::unique_ptr<PySimulation> load_checkpoint(const std::string& path, const std::optional<std::string>& config,
                                                         const std::optional<std::string>& colorconfig,
                                                         const std::optional<std::string>& input,
                                                         const py::kwargs& kwargs)
    {
        auto params = config::resolve_params(config.value_or(""), assignments(kwargs));
        auto [state, info] = io::read_checkpoint(path);  // checks the stored hash
        // Refused when made with other parameters, or from another input than the one
        // the caller names (none named: the caller vouches for it).
        return std::make_unique<PySimulation>(
            std::make_unique<app::Shot>(std::move(params), io::LoadedCheckpoint{path, std::move(state), std::move(info)},
                                        input.value_or("")),
            colorconfig.value_or(""));
    }

    void save_checkpoint(const std::string& path) const { m_session->save_checkpoint(path); }

    /// (frames deposited, steps run since the last of them): the position a checkpoint keeps.
    std::pair<int, int> position() const { return {m_session->position().next_frame, m_session->position().steps_done}; }

    void deposit(const py::object& image, const std::optional<std::string>& colorspace, bool premultiplied,
                 const std::optional<py::array>& velocity, const std::optional<py::dict>& maps,
                 const std::optional<py::array>& motion)
    {
        if (!art::direction_of(m_session->params()).empty())  // (never ignored in silence)
            throw Error(ErrorKind::usage,
                        "deposit: the shot's map, object and matte lines read channels and Cryptomattes of input "
                        "files: deposit_file(path) reads them; deposit(frame) takes maps={parameter: array}");
        sim::FramePixels pixels;
        std::string from = colorspace.value_or("");
        if (py::hasattr(image, "get_pixels") && py::hasattr(image, "spec")) {  // an OpenImageIO.ImageBuf
            // The display window, as the CLI reads it; OIIO associates alpha unless told not to.
            const py::object oiio = py::module_::import("OpenImageIO");
            pixels = pixels_from_array(image.attr("get_pixels")(oiio.attr("FLOAT"), image.attr("roi_full")));
            const bool associated = image.attr("spec")().attr("get_int_attribute")("oiio:UnassociatedAlpha", 0)
                                        .cast<int>() == 0;
            if (associated && pixels.alpha)
                image::unpremultiply(pixels.rgb, *pixels.alpha);
            const std::string name = py::str(image.attr("name")).cast<std::string>();
            if (from.empty() && !name.empty()) {  // as the CLI decides an input's space (its chromaticities ...)
                std::vector<float> chromaticities;
                const py::object c = image.attr("spec")().attr("getattribute")("chromaticities");
                if (!c.is_none())
                    for (const auto& v : c)
                        chromaticities.push_back(v.cast<float>());
                from = colour().input_space("", name, chromaticities).space;
            }
        } else {
            pixels = pixels_from_array(py::array::ensure(image));
            if (premultiplied && pixels.alpha)
                image::unpremultiply(pixels.rgb, *pixels.alpha);
        }
        if (!from.empty())
            colour().convert({&pixels.rgb[0], &pixels.rgb[1], &pixels.rgb[2]}, from, colour().working_space());
        if (velocity)
            pixels.velocity = planes_from_array(*velocity, width(), height(), "velocity", "in sites per step");
        if (motion && !m_session->follows())  // (never ignored in silence)
            throw Error(ErrorKind::usage, "deposit: motion carries a shot in temporal follow; this one accumulates "
                                          "(set temporal=follow)");
        if (motion) {  // (temporal follow carries by them: app::Shot::carry_to)
            auto [dx, dy] = planes_from_array(*motion, width(), height(), "motion",
                                              "in sites, where each site's content was in the frame before less "
                                              "where it is now");
            pixels.motion = sim::FrameVectors{{std::move(dx), std::move(dy)}, false, std::nullopt};
        }
        if (maps)
            art::give({maps_from_arrays(*maps, width(), height()), {}}, pixels);
        deposited(std::move(pixels));
    }

    void deposit_file(const std::string& path)
    {
        const app::FrameSource source(m_session->params(), colour());
        deposited(source.read(path, m_session->position().next_frame, width(), height()));
    }

    void step(std::optional<int> steps)
    {
        py::gil_scoped_release release;
        const long long n = steps.value_or(int(m_session->params().integer("stepsPerFrame")));
        m_session->step(int(n));
        app::Shot::Position at = m_session->position();
        at.steps_done += int(n);
        m_session->set_position(at);
    }

    py::array_t<float> render() const
    {
        const sim::Rendered image = m_session->render();
        return planes_copy({&image.rgba[0], &image.rgba[1], &image.rgba[2], &image.rgba[3]});
    }

    py::array aov(const std::string& name, py::handle self) const
    {
        const sim::State& st = m_session->simulation().state();
        const sim::Aov map = sim::aov(st, name, &m_session->simulation().params());
        // The flow planes trade buffers with scratch every step, and the fast step trades
        // rho's with rho_prev's: a view of them would go stale (after an odd number of
        // steps it would show the last step's water), so those (and every multi-channel
        // map) are copies.
        bool swapped = false;
        for (const auto* p : map.planes) {
            swapped |= p == &st.rho || p == &st.rho_prev;
            for (const auto& f : st.pf)
                swapped |= p == &f;
        }
        if (map.planes.size() == 1 && !swapped)
            return plane_view(*map.planes[0], self);
        py::array_t<float> copy = planes_copy(map.planes);
        return map.planes.size() == 1 ? py::array(copy.reshape({st.height(), st.width()})) : py::array(copy);
    }

    void write(const std::string& path, const std::vector<std::string>& aovs) const
    {
        const app::FrameSink sink(m_session->params(), colour(), path, aovs);
        const auto& sim = m_session->simulation();
        sink.write(sink.capture(sim.state(), sim.params(), 0));
    }

    int width() const { return m_session->width(); }
    int height() const { return m_session->height(); }
    long long steps_done() const { return m_session->simulation().state().step; }
    std::vector<std::string> warnings() const { return m_session->warnings(); }
    py::dict params() const
    {
        py::dict out;
        for (const auto& def : config::param_table())
            if (m_session->params().has(def.name))
                out[py::str(def.name)] = m_session->params().written(def.name);
        return out;
    }

private:
    /// Deposits a frame: the shot's next frame, none of its steps run yet; in temporal
    /// follow carried first by its motion vectors (the CLI's carry: app::Shot::carry_to).
    void deposited(sim::FramePixels pixels)
    {
        if (auto note = m_session->carry_to(m_session->position().next_frame, pixels))
            if (PyErr_WarnEx(PyExc_UserWarning, note->c_str(), 1) < 0)
                throw py::error_already_set();  // (warnings turned into errors)
        m_session->deposit(pixels);
        m_session->set_position({m_session->position().next_frame + 1, 0, m_session->position().last_written});
    }

    const color::ColorPipeline& colour() const
    {
        if (!m_colour)
            m_colour = std::make_unique<color::ColorPipeline>(
                color::resolve_config_path(m_colorconfig, shipped_colorconfig()));
        return *m_colour;
    }

    std::string m_colorconfig;
    mutable std::unique_ptr<color::ColorPipeline> m_colour;
    std::unique_ptr<app::Shot> m_session;
};

}  // namespace

PYBIND11_MODULE(inkplay, m)
{
    m.doc() = "InkPlay: ink and watercolour on absorbent paper (MoXi lattice-Boltzmann model)";
    static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p)
                std::rethrow_exception(p);
        } catch (const Error& e) {
            const auto type = py::reinterpret_borrow<py::object>(error.ptr());
            py::object err = type(e.what());
            err.attr("exit_code") = exit_code(e.kind());  // as the CLI would exit
            PyErr_SetObject(error.ptr(), err.ptr());
        }
    });

    py::class_<PySimulation>(m, "Simulation",
                             "Simulation(width, height, config=None, paper_dir=None, colorconfig=None, **params)\n\n"
                             "A simulation of width x height sites. `config` is a thesis config file; keyword "
                             "arguments set parameters by name (omega=1.2, initialVelocity=(0.05, -0.3)) and win "
                             "over it. Alum and pinning are generated from `seed`, and saved/reused in `paper_dir` "
                             "as the CLI does beside its output (in memory when None).")
        .def(py::init<int, int, std::optional<std::string>, std::optional<std::string>, std::optional<std::string>,
                      std::string, py::kwargs>(),
             py::arg("width"), py::arg("height"), py::arg("config") = py::none(), py::arg("paper_dir") = py::none(),
             py::arg("colorconfig") = py::none(), py::arg("input") = "python")
        .def_static("load_checkpoint", &PySimulation::load_checkpoint, py::arg("path"), py::arg("config") = py::none(),
                    py::arg("colorconfig") = py::none(), py::arg("input") = py::none(),
                    "A simulation continued from a checkpoint (the CLI's or save_checkpoint's), at its position; "
                    "refused when it was made with other parameters, or from another input than `input` names "
                    "(the CLI records its input pattern and first frame; save_checkpoint the Simulation's `input`).")
        .def("save_checkpoint", &PySimulation::save_checkpoint, py::arg("path"),
             "Saves the whole state, the position and the input as the CLI's --checkpoint-every does (atomically, "
             "with its hash).")
        .def_property_readonly("position", &PySimulation::position,
                               "(frames deposited, steps run since the last one): what a checkpoint resumes at.")
        .def("deposit", &PySimulation::deposit, py::arg("image"), py::arg("colorspace") = py::none(),
             py::arg("premultiplied") = false, py::arg("velocity") = py::none(), py::arg("maps") = py::none(),
             py::arg("motion") = py::none(),
             "Deposits a frame: a (height, width, 3|4) NumPy array (float, or uint8/uint16 as 0..1; straight "
             "colour unless premultiplied=True) in the working space unless `colorspace` names its space, or "
             "an OpenImageIO.ImageBuf (its space from `colorspace` or the config's file rules, its alpha as OIIO "
             "says). Alpha, water and glue follow the thesis' rules. `velocity`, a (height, width, 2) array in "
             "sites per step (y down), is imposed where the frame deposits, as a velocity layer is. `maps`, "
             "{parameter: (height, width) array}, gives parameters per site (art direction: those `inkplay -c` marks "
             "per site), in the parameter's units, for this frame and the steps after it. `motion`, a (height, width, "
             "2) array of backward vectors in sites (where each site's content was in the frame before, less where "
             "it is; y down), carries the shot's paper and ink before the deposit in temporal follow, as a file's "
             "motion vectors do.")
        .def("deposit_file", &PySimulation::deposit_file, py::arg("path"),
             "Reads and deposits an image file exactly as the CLI does.")
        .def("step", &PySimulation::step, py::arg("steps") = py::none(),
             "Advances `steps` steps (stepsPerFrame when None).")
        .def("render", &PySimulation::render, "The ink as (height, width, 4) float32 RGBA in the working space: "
                                               "unpremultiplied RGB and alpha, which over white give the paper.")
        .def(
            "aov",
            [](py::object self, const std::string& name) { return self.cast<PySimulation&>().aov(name, self); },
            py::arg("name"),
            "One map (inkplay.aov_names). The single-plane maps of planes that keep their buffer (surface, kappa, "
            "grain, alum, pinning, height) are read-only views of the live state, without a copy; the others are "
            "copies taken now (water among them: the step trades its buffer with the last step's).")
        .def("write", &PySimulation::write, py::arg("path"), py::arg("aovs") = std::vector<std::string>(),
             "Writes the frame as the CLI would (colour-managed, atomically, AOV layers in EXR).")
        .def_property_readonly("width", &PySimulation::width)
        .def_property_readonly("height", &PySimulation::height)
        .def_property_readonly("step_count", &PySimulation::steps_done, "steps run so far")
        .def_property_readonly("params", &PySimulation::params, "every parameter, as a config file writes it")
        .def_property_readonly("warnings", &PySimulation::warnings);
    m.attr("aov_names") = sim::aov_names();
}
