// ocio_tonemap._core: the measurement behind ocio_tonemap.measure() (python/ocio_tonemap).
// Takes numpy arrays and a config path; returns plain Python values. No OCIO object crosses
// the boundary (the PyPI OpenColorIO wheel links its own OCIO statically).
#include "ocio_tonemap/ocio_tonemap.h"
#include "config_builder.h"
#include "grades.h"
#include "naming.h"
#include "plugin.h"
#include "engine/calibration.h"
#include "engine/stats_json.h"
#include "engine/temporal.h"
#include "engine/tonemap.h"
#include "operators/registry.h"
#include "metrics/tmqi.h"
#include "util/format.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>

namespace py = pybind11;
namespace OCIO = OCIO_NAMESPACE;

namespace {

// JSON as plain Python values: null None, numbers int or float, arrays lists, objects dicts (in order)
py::object to_python(const nlohmann::ordered_json& j)
{
    using T = nlohmann::ordered_json::value_t;
    switch (j.type()) {
    case T::null: return py::none();
    case T::boolean: return py::bool_(j.get<bool>());
    case T::number_integer: return py::int_(j.get<std::int64_t>());
    case T::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case T::number_float: return py::float_(j.get<double>());
    case T::string: return py::str(j.get_ref<const std::string&>());
    case T::array: {
        py::list l;
        for (const auto& e : j)
            l.append(to_python(e));
        return std::move(l);
    }
    case T::object: {
        py::dict d;
        for (const auto& [k, v] : j.items())
            d[py::str(k)] = to_python(v);
        return std::move(d);
    }
    default: throw otm::Error("to_python: a JSON value of type " + std::string(j.type_name()) + " has no Python value");
    }
}

// An H x W x 3|4 array, checked with the GIL held: float16/32/64 as they are, uint8 and uint16
// as code / max (display-encoded [0, 1]); `name` names the argument in errors. The copy into an
// Image (alpha ignored) can then run without the GIL while the caller holds the array.
struct ArrayView {
    const char* base = nullptr;
    py::ssize_t h = 0, w = 0, sy = 0, sx = 0, sc = 0;
    char kind = 'f';
    int size = 4;
};

ArrayView array_view(const py::array& a, const std::string& name, bool allow_integer)
{
    if (a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 4))
        throw py::value_error(name + ": shape " + std::string(py::str(py::tuple(py::cast(std::vector<py::ssize_t>(
                                                   a.shape(), a.shape() + a.ndim())))))
                              + " is not an image; expected (height, width, 3) or (height, width, 4)");
    const py::dtype dt = a.dtype();
    // The module reads pixels in the machine's byte order (the Python wrapper converts others)
    const char order = dt.byteorder();
    const bool little = py::module_::import("sys").attr("byteorder").cast<std::string>() == "little";
    if ((order == '>' && little) || (order == '<' && !little))
        throw py::type_error(name + ": dtype " + std::string(py::str(dt)) + " is not in the machine's byte order; "
                             "expected a native array (numpy: a.astype(a.dtype.newbyteorder('=')))");
    ArrayView v;
    v.kind = dt.kind();
    v.size = int(dt.itemsize());
    const bool ok = (v.kind == 'f' && (v.size == 2 || v.size == 4 || v.size == 8))
                    || (allow_integer && v.kind == 'u' && (v.size == 1 || v.size == 2));
    if (!ok)
        throw py::type_error(name + ": dtype " + std::string(py::str(dt)) + " is not supported; expected "
                             + (allow_integer ? "uint8, uint16, float16, float32 or float64" : "float16, float32 or float64"));
    v.h = a.shape(0);
    v.w = a.shape(1);
    if (v.h < 1 || v.w < 1 || v.h > (1 << 30) || v.w > (1 << 30))
        throw py::value_error(name + ": " + std::to_string(v.h) + " x " + std::to_string(v.w)
                              + " is not a valid size; expected height and width >= 1");
    v.base = static_cast<const char*>(a.data());
    v.sy = a.strides(0);
    v.sx = a.strides(1);
    v.sc = a.strides(2);
    return v;
}

// The copy of a checked array into an Image; needs no GIL
otm::Image image_from_view(const ArrayView& v)
{
    otm::Image img = otm::Image::make_for_overwrite(int(v.w), int(v.h));
    auto copy = [&](auto zero, double scale) {
        using T = decltype(zero);
        for (py::ssize_t y = 0; y < v.h; ++y)
            for (py::ssize_t x = 0; x < v.w; ++x) {
                const char* p = v.base + y * v.sy + x * v.sx;
                float* q = img.pixel(size_t(y) * size_t(v.w) + size_t(x));
                for (int c = 0; c < 3; ++c) {
                    T e;
                    std::memcpy(&e, p + c * v.sc, sizeof(T));
                    q[c] = float(double(float(e)) * scale);
                }
                q[3] = 1.0f;
            }
    };
    if (v.kind == 'u')
        v.size == 1 ? copy(std::uint8_t{}, 1.0 / 255) : copy(std::uint16_t{}, 1.0 / 65535);
    else if (v.size == 2)
        copy(Imath::half{}, 1.0);
    else if (v.size == 4)
        copy(float{}, 1.0);
    else
        copy(double{}, 1.0);
    return img;
}

// measure()'s and write_grades()'s calibration and thread count, as the C++ host API checks them
void check_measure_args(std::optional<double> nits_per_unit, int threads)
{
    if (nits_per_unit && !(std::isfinite(*nits_per_unit) && *nits_per_unit > 0))
        throw py::value_error("nits_per_unit: " + otm::fmt_num(*nits_per_unit) + " is out of range; expected > 0");
    if (threads < 0)
        throw py::value_error("threads: " + std::to_string(threads) + " is out of range; expected >= 0 (0: all cores)");
}

py::dict measure(py::array rgb, const std::string& look, const std::string& config_path,
                 std::optional<double> nits_per_unit, int threads, const std::string& source_colorspace)
{
    const ArrayView view = array_view(rgb, "rgb", false);
    check_measure_args(nits_per_unit, threads);
    otm::LookDef def;
    otm::plugin::Adaptation ad;
    double grade = 0.0;  // the exposure of the look's grade in effect (grades.h)
    {
        py::gil_scoped_release nogil;
        const OCIO::ConstConfigRcPtr config = otm::load_config_file(config_path, "config");
        def = otm::recognise_look(config, look);
        if (def.adaptive()) {
            // Only an adaptive look needs the pixels
            ad = otm::plugin::measure_for_host(config, image_from_view(view), def, source_colorspace, nits_per_unit, threads);
            otm::plugin::check_applicable(ad, def.name);  // as apply --engine ocio and otm::measure_look
            grade = otm::grade_in_effect(config, def.name).exposure;
        }
    }
    // analyze --json --look's "look" object, from the same function
    return to_python(otm::look_measurement_json(def, ad, grade)).cast<py::dict>();
}

// analyze --write-grades for an array: every adaptive look's grade (and a curve look's curve)
std::vector<std::string> write_grades_py(py::array rgb, const std::string& dir, const std::string& config_path,
                                         std::optional<double> nits_per_unit, int threads,
                                         const std::string& source_colorspace, const std::string& source)
{
    const ArrayView view = array_view(rgb, "rgb", false);
    check_measure_args(nits_per_unit, threads);
    py::gil_scoped_release nogil;
    const OCIO::ConstConfigRcPtr config = otm::load_config_file(config_path, "config");
    otm::Image img = image_from_view(view);
    // Our looks work in their process space (Linear Rec.709; a merged config's own Rec.709 space):
    // an image in another colour space of the config is converted with the config
    if (!source_colorspace.empty()) {
        if (!config->getColorSpace(source_colorspace.c_str()))
            throw otm::Error("source_colorspace: '" + source_colorspace + "' is not a colour space of the config");
        const std::vector<std::string> ours = otm::tagged_looks(config);
        const OCIO::ConstLookRcPtr first = ours.empty() ? nullptr : config->getLook(ours.front().c_str());
        const std::string process =
            first && first->getProcessSpace() && *first->getProcessSpace() ? first->getProcessSpace() : otm::names::kSceneLinear;
        if (source_colorspace != process) {
            OCIO::PackedImageDesc desc(img.rgba.data(), img.width, img.height, 4);
            config->getProcessor(source_colorspace.c_str(), process.c_str())->getDefaultCPUProcessor()->apply(desc);
        }
    }
    const std::vector<otm::LookGrade> grades = otm::measure_grades(config, img, nits_per_unit, threads);
    for (const otm::LookGrade& g : grades)
        otm::plugin::check_applicable(g.adaptation, g.look.name);
    return otm::write_grades(dir, grades, source);
}

py::dict tmqi_py(const py::array& hdr, const py::array& ldr, int threads)
{
    if (threads < 0)
        throw py::value_error("threads: " + std::to_string(threads) + " is out of range; expected >= 0 (0: all cores)");
    const ArrayView hv = array_view(hdr, "hdr", false), lv = array_view(ldr, "ldr", true);
    if (hv.w != lv.w || hv.h != lv.h)
        throw py::value_error("ldr: " + std::to_string(lv.h) + " x " + std::to_string(lv.w) + " pixels, but hdr has "
                              + std::to_string(hv.h) + " x " + std::to_string(hv.w)
                              + "; TMQI compares images of one size");
    if (hv.w < otm::kTmqiWindow || hv.h < otm::kTmqiWindow)
        throw py::value_error("hdr: " + std::to_string(hv.h) + " x " + std::to_string(hv.w)
                              + " pixels; TMQI needs at least 11 x 11 (its window)");
    otm::TmqiResult r;
    {
        py::gil_scoped_release nogil;
        r = otm::tmqi(image_from_view(hv), image_from_view(lv), 0, threads);
    }
    // score --json's keys, from the same function
    return to_python(otm::tmqi_json(r, true)).cast<py::dict>();
}

// A target as a dict: "scale_stops" and the operator's values by key (a frame-stats file's
// "target"); None for NaN, a list for a curve's nodes
double target_number(const py::handle& v, const std::string& key)
{
    if (v.is_none())
        return std::nan("");
    if (!py::isinstance<py::float_>(v) && !py::isinstance<py::int_>(v))
        throw otm::Error("update_target: " + key + " is not a number, None or a list of them");
    return v.cast<double>();
}

otm::temporal::Target target_from_dict(const py::dict& d)
{
    otm::temporal::Target t;
    for (const auto& [k, v] : d) {
        const std::string key = py::str(k);
        if (key == "exposure_stops")
            throw otm::Error("update_target: exposure_stops: renamed scale_stops (measure()'s scale_stops, a frame-stats "
                             "file's target); expected scale_stops");
        if (key == otm::temporal::kScaleStopsKey)
            t.exposure = target_number(v, key);
        else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
            std::vector<double> nodes;
            for (const py::handle& n : v)
                nodes.push_back(target_number(n, key));
            t.values.set_curve(key, std::move(nodes));
        } else
            t.values.set(key, target_number(v, key));
    }
    return t;
}

py::object target_number_py(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none()); }

py::dict target_to_dict(const otm::temporal::Target& t)
{
    py::dict d;
    d[otm::temporal::kScaleStopsKey] = target_number_py(t.exposure);
    for (const otm::AdaptiveValue& v : t.values.values()) {
        if (!v.curve && v.nodes.size() == 1) {
            d[py::str(v.key)] = target_number_py(v.nodes[0]);
            continue;
        }
        py::list l;
        for (double n : v.nodes)
            l.append(target_number_py(n));
        d[py::str(v.key)] = l;
    }
    return d;
}

// The exact engine on an array: `operator` with `options` (flag -> text; "" for a flag without a
// value), display-linear or encoded; returns the H x W x 3 float32 result and what was resolved
py::tuple tonemap_py(const py::array& rgb, const std::string& op, const std::map<std::string, std::string>& options,
                     const std::string& display, std::optional<double> nits_per_unit, int threads)
{
    const ArrayView view = array_view(rgb, "rgb", false);
    if (threads < 0)
        throw py::value_error("threads: " + std::to_string(threads) + " is out of range; expected >= 0 (0: all cores)");
    const std::optional<otm::Display> d = otm::display_names().parse(display);
    if (!d)
        throw py::value_error("display: unknown display '" + display + "'; expected " + otm::display_names().list());
    if (!otm::find_operator(op)) {
        std::string names;
        for (const otm::Operator* o : otm::operators())
            names += (names.empty() ? "" : ", ") + o->name();
        throw py::value_error("operator: unknown operator '" + op + "'; expected " + names);
    }
    // Only the operator's own options and the shared ones: a misspelt name is an error, not a default
    std::vector<std::string> known = { "--gamma", "--delta", "--nits-per-unit", "--fov", "--local" };
    for (const otm::OptionDoc& d : otm::operator_info(op).options())
        if (!d.note && std::find(known.begin(), known.end(), d.flag) == known.end())
            known.push_back(d.flag);
    auto python_name = [](std::string f) {
        f = f.substr(2);
        std::replace(f.begin(), f.end(), '-', '_');
        return f;
    };
    std::map<std::string, std::string> values;
    std::vector<std::string> flags;
    for (const auto& [k, v] : options) {
        if (std::find(known.begin(), known.end(), k) == known.end()) {
            std::string list;
            for (const std::string& f : known)
                list += (list.empty() ? "" : ", ") + python_name(f);
            throw py::value_error(python_name(k) + ": not an option of operator '" + op + "'; expected " + list);
        }
        (v.empty() ? flags.push_back(k) : void(values[k] = v));
    }
    if (nits_per_unit)
        values["--nits-per-unit"] = otm::fmt_full(*nits_per_unit);
    const otm::Params p = otm::make_params(op, otm::OptionMap(values, flags));
    otm::ToneResult r;
    {
        py::gil_scoped_release nogil;
        const otm::Image img = image_from_view(view);
        r = otm::tonemap_image(img, p, *d, otm::resolve_calibration(img, p.nits_per_unit), threads);
    }
    py::array_t<float> out({ view.h, view.w, py::ssize_t(3) });
    auto o = out.mutable_unchecked<3>();
    for (py::ssize_t y = 0; y < view.h; ++y)
        for (py::ssize_t x = 0; x < view.w; ++x) {
            const float* q = r.image.pixel(size_t(y) * size_t(view.w) + size_t(x));
            for (int c = 0; c < 3; ++c)
                o(y, x, c) = q[c];
        }
    otm::temporal::Target t;
    t.exposure = otm::exposure_for_scale(r.setup.scale);
    t.values = r.setup.op->adaptive_values(r.setup);
    py::dict info;
    info["operator"] = op;
    info["explain"] = r.setup.explain;
    info["scale"] = r.setup.scale;
    info["target"] = target_to_dict(t);
    info["nits_per_unit"] = r.calibration.nits_per_unit;
    info["calibration"] = r.calibration.source;
    return py::make_tuple(out, info);
}

}  // namespace

PYBIND11_MODULE(_core, m)
{
    m.doc() = "ocio_tonemap's measurement (use the ocio_tonemap package, not this module)";
    // ocio_tonemap.Error (a ValueError), in Python's words: a message of the code shared with the
    // CLI names the argument, not the CLI's flag ("--adapt-down: ..." -> "adapt_down: ...")
    static py::exception<otm::Error> error(m, "Error", PyExc_ValueError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p)
                std::rethrow_exception(p);
        } catch (const otm::Error& e) {
            error(otm::plugin::api_message(e.what()).c_str());
        }
    });
    m.def("measure", &measure, py::arg("rgb"), py::arg("look"), py::arg("config"), py::arg("nits_per_unit") = py::none(),
          py::arg("threads") = 0, py::arg("source_colorspace") = "",
          "Measures rgb (H x W x 3|4, float16|float32|float64) for the look of the config at path `config`; the GIL is "
          "released while it runs. Returns the dict of `ocio-tonemap analyze --json --look`'s \"look\" object.");
    m.def("write_grades", &write_grades_py, py::arg("rgb"), py::arg("directory"), py::arg("config"),
          py::arg("nits_per_unit") = py::none(), py::arg("threads") = 0, py::arg("source_colorspace") = "",
          py::arg("source") = "array");
    m.def("read_calibration", [](const std::string& path) {
        otm::FileCalibration c;
        try {
            c = otm::read_calibration(path);
        } catch (const std::runtime_error& e) {
            throw otm::Error(e.what());  // ocio_tonemap.Error
        }
        py::dict d;
        d["nits_per_unit"] = c.nits_per_unit ? py::object(py::float_(*c.nits_per_unit)) : py::object(py::none());
        d["source"] = c.source;
        return d;
    }, py::arg("path"), "A file's calibration (see ocio_tonemap.read_calibration).");
    m.def("tonemap", &tonemap_py, py::arg("rgb"), py::arg("operator"), py::arg("options"), py::arg("display"),
          py::arg("nits_per_unit") = py::none(), py::arg("threads") = 0,
          "The exact engine on rgb; see ocio_tonemap.tonemap.");
    m.def("tmqi", &tmqi_py, py::arg("hdr"), py::arg("ldr"), py::arg("threads") = 0,
          "TMQI (Yeganeh & Wang 2013) of ldr against hdr; see ocio_tonemap.tmqi.");
    m.def("tagged_looks", [](const std::string& config_path) {
        return otm::tagged_looks(OCIO::Config::CreateFromFile(config_path.c_str()));
    }, py::arg("config"), "The names of the config's ocio-tonemap looks, in config order.");
    // The temporal adapter for hosts that play a shot live (engine/temporal.h)
    py::class_<otm::temporal::Adapter>(m, "ExposureAdapter",
                                       "Smooths per-frame exposures (stops) in real time; restarts on a cut.")
        .def(py::init([](double adapt_up, double adapt_down, double cut_threshold, double fps) {
                 otm::temporal::Options o;
                 o.mode = otm::temporal::Mode::Causal;
                 o.adapt_up = adapt_up, o.adapt_down = adapt_down, o.cut_threshold = cut_threshold, o.fps = fps;
                 otm::temporal::validate(o);
                 return otm::temporal::Adapter(o);
             }),
             py::arg("adapt_up") = otm::temporal::kDefaultAdaptUp, py::arg("adapt_down") = otm::temporal::kDefaultAdaptDown,
             py::arg("cut_threshold") = otm::temporal::kDefaultCutThreshold, py::arg("fps") = otm::temporal::kDefaultFps)
        .def("update", [](otm::temporal::Adapter& a, double stops, std::optional<double> dt, bool cut) {
                 otm::temporal::Target t;
                 t.exposure = stops;
                 return a.update(t, dt ? *dt : 1.0 / a.options().fps, cut).exposure;
             },
             py::arg("stops"), py::arg("dt") = py::none(), py::arg("cut") = false,
             "The stops to set for this frame from its own (measure()[\"viewer_exposure_stops\"], or NaN where "
             "measure()[\"measured\"] is False: a frame with nothing to measure holds the adapted value); dt: "
             "seconds since the previous frame [1 / fps]")
        .def("update_target", [](otm::temporal::Adapter& a, const py::dict& target, std::optional<double> dt, bool cut) {
                 return target_to_dict(a.update(target_from_dict(target), dt ? *dt : 1.0 / a.options().fps, cut));
             },
             py::arg("target"), py::arg("dt") = py::none(), py::arg("cut") = false,
             "Smooths all of a frame's adaptive values: a dict of \"scale_stops\" and the operator's own values "
             "by key (a frame-stats file's \"target\": a number or None for a scalar, a list for a curve's nodes, "
             "each in its own domain); returns the values for this frame in the same form. Cuts and the "
             "direction of each step follow scale_stops.")
        .def_property_readonly("last_was_cut", &otm::temporal::Adapter::last_was_cut)
        .def("reset", &otm::temporal::Adapter::reset);
    m.attr("__version__") = otm::project_version();
}
