// The host API (ocio_tonemap/ocio_tonemap.h) over the plugin's measurement and look recognition.
#include "ocio_tonemap/ocio_tonemap.h"

#include "config_builder.h"
#include "grades.h"
#include "plugin.h"
#include "engine/temporal.h"
#include "util/format.h"

#include "engine/calibration.h"
#include "fs/input_file.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace otm {

namespace {

// OCIO's exceptions and ours leave the library as std::runtime_error (one line): their types
// are not part of the API (the shared library exports only OTM_API)
[[noreturn]] void rethrow_one_line(const std::string& context)
{
    try {
        throw;
    } catch (const OCIO::Exception& e) {
        std::string m = e.what();
        for (char& c : m)
            if (c == '\n')
                c = ' ';
        throw std::runtime_error(context + m);
    } catch (const std::exception& e) {
        throw std::runtime_error(plugin::api_message(e.what()));
    }
}

template <class T>
float channel(const void* base, ptrdiff_t offset)
{
    T v;
    std::memcpy(&v, static_cast<const char*>(base) + offset, sizeof(T));
    return float(v);
}

// Copies any float or half ImageDesc (packed in any channel order, or planar; any strides) into
// RGBA float in the engine's layout (alpha 1: the measurement reads RGB only)
Image to_image(const OCIO::ImageDesc& d)
{
    const long w = d.getWidth(), h = d.getHeight();
    if (w <= 0 || h <= 0 || w > std::numeric_limits<int>::max() / 4 || h > std::numeric_limits<int>::max())
        throw Error("image: " + std::to_string(w) + " x " + std::to_string(h)
                    + " is not a valid size; expected width and height in [1, 536870911]");
    const OCIO::BitDepth depth = d.getBitDepth();
    if (depth != OCIO::BIT_DEPTH_F32 && depth != OCIO::BIT_DEPTH_F16)
        throw Error(std::string("image: bit depth ") + OCIO::BitDepthToString(depth)
                    + " is not supported; expected 32f or 16f (scene-linear float or half)");
    const void* ch[3] = { d.getRData(), d.getGData(), d.getBData() };
    if (!ch[0] || !ch[1] || !ch[2])
        throw Error("image: missing R, G or B data");
    const ptrdiff_t xs = d.getXStrideBytes(), ys = d.getYStrideBytes();
    Image img = Image::make_for_overwrite(int(w), int(h));
    for (long y = 0; y < h; ++y)
        for (long x = 0; x < w; ++x) {
            float* p = img.pixel(size_t(y) * size_t(w) + size_t(x));
            const ptrdiff_t off = ptrdiff_t(y) * ys + ptrdiff_t(x) * xs;
            for (int c = 0; c < 3; ++c)
                p[c] = depth == OCIO::BIT_DEPTH_F32 ? channel<float>(ch[c], off) : channel<Imath::half>(ch[c], off);
            p[3] = 1.0f;
        }
    return img;
}

void check_options(const MeasureOptions& options)
{
    if (options.nits_per_unit && !(std::isfinite(*options.nits_per_unit) && *options.nits_per_unit > 0))
        throw Error("nits_per_unit: " + fmt_num(*options.nits_per_unit) + " is out of range; expected > 0");
    if (options.threads < 0)
        throw Error("threads: " + std::to_string(options.threads) + " is out of range; expected >= 0 (0: all cores)");
}

}  // namespace

FileCalibration read_calibration(const std::string& path)
{
    // A regular file first (a FIFO would block OpenImageIO's open), then its header only
    try {
        check_input_file(path, "read_calibration", "an image file", std::numeric_limits<uint64_t>::max());
    } catch (const std::exception& e) {
        throw std::runtime_error(e.what());
    }
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::string m = OIIO::geterror();
        for (char& c : m)
            if (c == '\n')
                c = ' ';
        throw std::runtime_error("read_calibration: " + path + ": not an image OpenImageIO reads"
                                 + (m.empty() ? std::string() : " (" + m + ")"));
    }
    // The reader's rule (io/image_io.cpp) and resolve_calibration's order, without the pixels
    Image header;
    if (const OIIO::ParamValue* wl = in->spec().find_attribute("whiteLuminance", OIIO::TypeDesc::FLOAT))
        header.white_luminance = double(*static_cast<const float*>(wl->data()));
    header.source_format = in->format_name();
    const Calibration c = resolve_calibration(header, std::nullopt);
    if (c.assumed)
        return { std::nullopt, "none in " + path };
    return { c.nits_per_unit, c.source };
}

LookMeasurement measure_look(const OCIO::ConstConfigRcPtr& config, const std::string& look, const OCIO::ImageDesc& image,
                             const MeasureOptions& options)
{
    try {
        if (!config)
            throw Error("config: null OCIO config");
        const LookDef def = recognise_look(config, look);
        check_options(options);
        LookMeasurement m;
        m.uses_absolute_luminance = def.op().uses_absolute_luminance();
        m.adaptive = def.adaptive();
        if (!m.adaptive)
            return m;
        const plugin::Adaptation ad = plugin::measure_for_host(config, to_image(image), def, options.source_colorspace,
                                                               options.nits_per_unit, options.threads);
        m.nits_per_unit = ad.calibration.nits_per_unit;
        m.calibration = plugin::calibration_line(def, ad.calibration);
        // The dynamic property adds to the look's grade in effect (grades.h)
        m.grade_scale_stops = grade_in_effect(config, def.name).exposure;
        m.measured = ad.measured;
        if (!ad.measured) {
            m.scale_stops = std::numeric_limits<double>::quiet_NaN();  // nothing to measure: the grade stays
            return m;
        }
        plugin::check_applicable(ad, def.name);
        m.scale_stops = ad.exposure;
        m.viewer_exposure_stops = plugin::dynamic_value_for(ad.exposure, m.grade_scale_stops);
        return m;
    } catch (...) {
        rethrow_one_line("look '" + look + "': ");
    }
}

bool look_has_curve(const OCIO::ConstConfigRcPtr& config, const std::string& look)
{
    try {
        if (!config)
            throw Error("config: null OCIO config");
        return has_curve_grade(recognise_look(config, look));
    } catch (...) {
        rethrow_one_line("look '" + look + "': ");
    }
}

OCIO::ConfigRcPtr config_with_image_curve(const OCIO::ConstConfigRcPtr& config, const std::string& look,
                                          const OCIO::ImageDesc& image, const MeasureOptions& options)
{
    try {
        if (!config)
            throw Error("config: null OCIO config");
        const LookDef def = recognise_look(config, look);
        check_options(options);
        OCIO::ConfigRcPtr own = plugin::own_config(config);
        if (!has_curve_grade(def))
            return own;
        const plugin::Adaptation ad = plugin::measure_for_host(config, to_image(image), def, options.source_colorspace,
                                                               options.nits_per_unit, options.threads);
        if (ad.measured) {
            plugin::check_applicable(ad, def.name);
            plugin::replace_curve(own, def, ad.setup, kPluginCurveNodes);
        }
        return own;
    } catch (...) {
        rethrow_one_line("look '" + look + "': ");
    }
}

double look_exposure(const OCIO::ConstConfigRcPtr& config, const std::string& look, const OCIO::ImageDesc& image,
                     const MeasureOptions& options)
{
    return measure_look(config, look, image, options).viewer_exposure_stops;
}

bool look_is_adaptive(const OCIO::ConstConfigRcPtr& config, const std::string& look)
{
    try {
        return recognise_look(config, look).adaptive();
    } catch (...) {
        rethrow_one_line("look '" + look + "': ");
    }
}

namespace {
const char* const kNoProperty =
    "the processor has no GradingPrimary dynamic property (a gamma look, a look that is not an ocio-tonemap look, "
    "or optimisation flags such as OPTIMIZATION_DRAFT removed it); expected a processor built with an adaptive look";

void set_primary(OCIO::DynamicPropertyRcPtr dp, double stops)
{
    otm::plugin::set_dynamic_exposure(dp, stops);  // checks the range, NaN included (kMaxDynamicStops)
}
}  // namespace

namespace {

// The GRADING_PRIMARY property of a CPU processor or a GPU shader description, set to `stops`
template <class Holder>
void set_exposure_on(const Holder& holder, double stops, const char* null_error, const char* prefix)
{
    if (!holder)
        throw std::runtime_error(null_error);
    OCIO::DynamicPropertyRcPtr dp;
    try {
        dp = holder->getDynamicProperty(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY);
    } catch (const OCIO::Exception&) {
        throw std::runtime_error(std::string(prefix) + kNoProperty);
    }
    set_primary(dp, stops);
}

}  // namespace

void set_look_exposure(const OCIO::ConstCPUProcessorRcPtr& processor, double stops)
{
    set_exposure_on(processor, stops, "set_look_exposure: null CPU processor", "set_look_exposure: ");
}

void set_look_exposure(const OCIO::GpuShaderDescRcPtr& shader, double stops)
{
    set_exposure_on(shader, stops, "set_look_exposure: null GPU shader description",
                    "set_look_exposure (GPU shader): ");
}

const char* version() { return OCIO_TONEMAP_VERSION_STRING; }

struct ExposureAdapter::Impl {
    temporal::Adapter adapter;
};

ExposureAdapter::ExposureAdapter(const TemporalOptions& o)
{
    temporal::Options t;
    t.mode = temporal::Mode::Causal;
    t.adapt_up = o.adapt_up;
    t.adapt_down = o.adapt_down;
    t.cut_threshold = o.cut_threshold;
    try {
        temporal::validate(t);
    } catch (...) {
        rethrow_one_line("");
    }
    impl_ = new Impl{ temporal::Adapter(t) };
}

ExposureAdapter::~ExposureAdapter() { delete impl_; }
ExposureAdapter::ExposureAdapter(const ExposureAdapter& o) : impl_(new Impl(*o.impl_)) {}
ExposureAdapter& ExposureAdapter::operator=(const ExposureAdapter& o)
{
    if (this != &o)
        *impl_ = *o.impl_;
    return *this;
}

double ExposureAdapter::update(double stops, double dt, bool cut)
{
    temporal::Target t;
    t.exposure = stops;
    return impl_->adapter.update(t, dt, cut).exposure;
}

bool ExposureAdapter::last_was_cut() const { return impl_->adapter.last_was_cut(); }
void ExposureAdapter::reset() { impl_->adapter.reset(); }

}  // namespace otm
