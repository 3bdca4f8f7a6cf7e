// ocio_tonemap: image-adaptive tone-mapping looks for OpenColorIO hosts. The one header a host
// includes; CMake: find_package(ocio_tonemap 0.2 REQUIRED) and
// target_link_libraries(app PRIVATE ocio_tonemap::ocio_tonemap); pkg-config: ocio_tonemap.
//
// OCIO processes one pixel at a time and cannot measure an image. Each adaptive look of the
// ocio-tonemap config has a GradingPrimary dynamic property (DYNAMIC_PROPERTY_GRADING_PRIMARY,
// style linear) whose exposure multiplies by 2^stops. look_exposure() measures the statistic the
// look's operator needs (log-average for the photographic looks, log-average in cd/m^2 for
// Ward 1994, the robust maximum for Normalize) and returns the stops the dynamic property must
// add to the look's grade file in effect (its neutral default, or $OTM_GRADES: the config's
// current context); set_look_exposure() sets them on a CPU processor or a GPU shader
// description, without rebuilding it.
//
// The look is recognised from the config: each of our looks ends its description with a line
// "ocio-tonemap-look: {JSON}" naming its operator and parameters, so a config of a later
// version, a renamed or re-keyed look, or our looks merged into a studio's config work without
// rebuilding the host.
//
// Example (a complete program, built and run against the installed package by a test:
// tests/consumer/example.cpp, README "Use it from C++"):
//
//     #include <ocio_tonemap/ocio_tonemap.h>
//     namespace OCIO = OCIO_NAMESPACE;
//
//     // rgba: width x height interleaved float RGBA, scene-linear Rec.709
//     void tonemap(float* rgba, long width, long height, const char* config_path)
//     {
//         OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(config_path);
//         const std::string look = "Photographic key 0.18";
//         OCIO::PackedImageDesc image(rgba, width, height, 4);
//         const double stops = otm::look_exposure(config, look, image);
//
//         // One processor per image (or per thread): with OCIO's processor cache on, a second
//         // getProcessor() for the same transforms returns the same object, dynamic value
//         // included. Turn the cache off on a copy of the config.
//         OCIO::ConfigRcPtr own = config->createEditableCopy();
//         own->setProcessorCacheFlags(OCIO::PROCESSOR_CACHE_OFF);
//         auto lt = OCIO::LookTransform::Create();
//         lt->setSrc("Linear Rec.709");
//         lt->setDst("sRGB Display");
//         lt->setLooks(look.c_str());
//         OCIO::ConstCPUProcessorRcPtr cpu = own->getProcessor(lt)->getDefaultCPUProcessor();
//         otm::set_look_exposure(cpu, stops);
//         cpu->apply(image);
//     }
//
// Input pixels: the look's process space (Linear Rec.709, our looks' in every config) or the
// colour space MeasureOptions::source_colorspace names (ACEScg in a studio config: converted
// with the config first, as the look's processor converts it), any OCIO::ImageDesc with 32-bit
// float or half channels: PackedImageDesc (RGB, RGBA, BGR, BGRA, ABGR; any x and y
// strides) or PlanarImageDesc. The measurement follows the project's input policy: NaN
// channels count as 0, a pixel with +Inf is the frame's white, -Inf and negative channels
// count as 0.
//
// Errors: std::runtime_error whose what() is one line naming the look, the parameter or the
// value (a look that is not an ocio-tonemap look, an unsupported bit depth, a processor
// without the look's dynamic property).
//
// Threads: every function is thread-safe for distinct processors (and shader descriptions);
// look_exposure() only reads the image and the config and runs on OpenImageIO's thread pool
// (MeasureOptions::threads). Setting a dynamic value on one processor while another thread
// applies that processor is a data race: give each thread or image its own processor.
#pragma once

#include "ocio_tonemap/version.h"

#include <OpenColorIO/OpenColorIO.h>

#include <optional>
#include <string>

namespace otm {

namespace OCIO = OCIO_NAMESPACE;

struct MeasureOptions {
    // Ward 1994 and the night look work in cd/m^2: scene value 1.0 is this many cd/m^2. Unset:
    // the look's own value (the config's tag), else 100, which LookMeasurement::calibration
    // then says was assumed. read_calibration() gives a file's. Must be finite and > 0.
    std::optional<double> nits_per_unit;
    // Threads of the measurement; 0: all cores (OpenImageIO's pool). Must be >= 0.
    int threads = 0;
    // The image's colour space in the config, e.g. "ACEScg" in a studio config. Empty: the
    // look's process space (Linear Rec.709), as is. Any other is converted to the process space
    // with the config before measuring.
    std::string source_colorspace;
};

// A file's absolute calibration as `ocio-tonemap analyze` reads it (OpenImageIO): an OpenEXR
// whiteLuminance attribute (cd/m^2 of RGB 1,1,1), else 179 lm/W for a Radiance RGBE file (the
// format's luminous efficacy), else none. Throws std::runtime_error naming the file if
// OpenImageIO cannot open it.
struct FileCalibration {
    std::optional<double> nits_per_unit;  // cd/m^2 of scene value 1.0; unset: the file says nothing
    std::string source;                   // one line: "whiteLuminance 250 cd/m^2", "Radiance 179 lm/W", ...
};
OTM_API FileCalibration read_calibration(const std::string& path);

// Everything look_exposure() measures, for a host that shows or records it.
struct LookMeasurement {
    bool adaptive = false;  // the look has a dynamic exposure (not a gamma look)
    bool measured = false;  // some finite pixel of Y > 0 (else the grade stays: 0 stops to set)
    double viewer_exposure_stops = 0.0;  // the stops for set_look_exposure(): look_exposure()
    double scale_stops = 0.0;            // log2 of the look's scale for the image; NaN if not measured
    double grade_scale_stops = 0.0;      // that of the grade file in effect
    bool uses_absolute_luminance = false;  // the look's operator works in cd/m^2 (Ward 1994, night)
    double nits_per_unit = 100.0;           // the calibration the measurement used
    // One line: where nits_per_unit came from; for a look that uses absolute luminance with no
    // calibration given, that the default was assumed and how to give the image's
    std::string calibration;
};
OTM_API LookMeasurement measure_look(const OCIO::ConstConfigRcPtr& config, const std::string& look,
                                     const OCIO::ImageDesc& image, const MeasureOptions& options = {});

// The stops to set with set_look_exposure() for `look` on `image`: log2 of the look's scale for
// the image, minus the exposure of the grade file the config's current context resolves.
// 0 for a look without a dynamic exposure (the gamma looks). Throws std::runtime_error for a
// look the config lacks or that is not an ocio-tonemap look, and for images it cannot read.
OTM_API double look_exposure(const OCIO::ConstConfigRcPtr& config, const std::string& look,
                             const OCIO::ImageDesc& image, const MeasureOptions& options = {});

// Whether `look` is one of ours with a dynamic exposure (a look_exposure() to set).
OTM_API bool look_is_adaptive(const OCIO::ConstConfigRcPtr& config, const std::string& look);

// Sets the look's exposure on a processor built with it. Throws std::runtime_error when the
// processor has no GradingPrimary dynamic property: a gamma look, a look of another config, or
// optimisation flags such as OPTIMIZATION_DRAFT that removed it.
OTM_API void set_look_exposure(const OCIO::ConstCPUProcessorRcPtr& processor, double stops);
OTM_API void set_look_exposure(const OCIO::GpuShaderDescRcPtr& shader, double stops);

// A look whose curve is the image's own (Histogram adjustment) has, besides its exposure, a
// curve: look_has_curve() says which looks have one. config_with_image_curve() measures the image
// and returns a copy of the config (processor cache off) in which that look reads the image's
// curve from memory, in place of its curve file $OTM_GRADES/<look id>_curve.clf: build the look's
// processor (CPU or GPU) from the copy, and set look_exposure() on it as for any look. OCIO has
// no dynamic LUT, so a new image needs a new copy and processor (on the GPU a new LUT texture;
// the shader text is the same). For an image with nothing to measure, or a look without a curve,
// the copy reads the look's files as the config does. Errors as look_exposure().
OTM_API bool look_has_curve(const OCIO::ConstConfigRcPtr& config, const std::string& look);
OTM_API OCIO::ConfigRcPtr config_with_image_curve(const OCIO::ConstConfigRcPtr& config, const std::string& look,
                                                  const OCIO::ImageDesc& image, const MeasureOptions& options = {});

// Playing a shot live: an exposure measured per frame flickers (the log-average moves with every
// spark and every noisy frame). ExposureAdapter smooths the stops look_exposure() gives, frame by
// frame, in real time: exponentially, with one time constant when the exposure rises (the scene
// got darker) and another when it falls (Pattanaik et al. 2000; defaults: Unity HDRP's automatic
// exposure, 1 s and 1/3 s), and restarts at a frame's own value on a cut (a jump above
// cut_threshold stops, or cut = true). The same adapter as `ocio-tonemap apply SEQ --temporal
// causal` (src/engine/temporal.h in the source tree).
//
//     otm::ExposureAdapter adapt;                       // per playback session
//     for each frame:
//         const otm::LookMeasurement m = otm::measure_look(config, look, image);
//         // A frame with nothing to measure (black, all NaN) is no target: NaN holds the value
//         const double stops = m.measured ? m.viewer_exposure_stops : std::nan("");
//         otm::set_look_exposure(cpu, adapt.update(stops, 1.0 / 24));
struct TemporalOptions {
    double adapt_up = 1.0;           // s, [0, 3600]: exposure rising (0: instant)
    double adapt_down = 1.0 / 3.0;   // s, [0, 3600]: exposure falling
    double cut_threshold = 1.5;      // stops, > 0 (infinity: only explicit cuts)
};

class OTM_API ExposureAdapter {
public:
    // Throws std::runtime_error naming the option out of range.
    explicit ExposureAdapter(const TemporalOptions& options = {});
    ~ExposureAdapter();
    ExposureAdapter(const ExposureAdapter&);
    ExposureAdapter& operator=(const ExposureAdapter&);
    // The stops to set for this frame: `stops` is the frame's own (look_exposure()), `dt` the
    // seconds since the previous frame (negative or non-finite as 0), `cut` a new shot. A
    // non-finite `stops` holds the adapted value (or is returned as given before any finite one).
    double update(double stops, double dt, bool cut = false);
    bool last_was_cut() const;  // whether the last update restarted
    void reset();               // the next update starts afresh

private:
    struct Impl;
    Impl* impl_;
};

// The version of the library linked (OCIO_TONEMAP_VERSION_STRING is that of the header).
OTM_API const char* version();

}  // namespace otm
