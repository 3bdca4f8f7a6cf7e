// The engine: applies a resolved operator (operators/operator.h) to an image. Two paths:
//   reference  double precision per pixel: the operator's curve() and premap(), the colour
//              step, the gamut policy and the exact encoding formulas;
//   fast       (the default where the operator has one) the operator's float block kernel
//              (operators/kernel.h) and table-interpolated encoding; pixels the float path
//              cannot hold (s Y >= 1e18, +Inf) go through the reference. Its error against the
//              reference is bounded in tests/test_pipeline.cpp (kFastPathTol).
//
// Input policy, per pixel (the same in stats, engine and the tests):
//   - a NaN channel is treated as 0 (and counted by compute_stats);
//   - a pixel with a +Inf channel is the frame's white: display (1, 1, 1);
//   - -Inf and negative channels are treated as 0 (non-physical light);
//   - alpha passes through unchanged.
// Output: display-linear RGB in [0, 1] (after the gamut policy), in Rec.709 primaries: a
// file in other primaries is tone-mapped in its own primaries (its luminance weights) and the
// result converted to Rec.709 for display.
#pragma once

#include "core/image.h"
#include "core/stats.h"
#include "operators/operator.h"
#include "operators/registry.h"
#include "util/names.h"

#include <functional>

namespace otm {

enum class Display { SRGB, Gamma, Linear };
const Names<Display>& display_names();  // srgb, gamma, linear (--display)

struct ToneResult {
    Image image;        // display-linear or encoded, see tonemap_image
    ImageStats stats;
    ToneSetup setup;
    Calibration calibration;
    Vec3 weights;
};

// One pixel: scene-linear working-space RGB in, display-linear RGB out, before the gamut
// policy (channels may exceed 1). Pure; any float input gives finite output.
void tonemap_pixel(const ToneSetup& t, const Vec3& w, const float in[3], double out[3]);

// Applies the gamut policy to display-linear RGB with luminance weights w, then clamps to
// [0, 1] (GamutPolicy::None: only to >= 0).
void apply_gamut(GamutPolicy g, const Vec3& w, double rgb[3]);

// A display level of the setup's curve as relative scene luminance, f^-1(Ld) / s: the bloom's
// bright-pass level (filters/bloom.h DisplayToScene)
std::function<double(double)> display_to_scene(const ToneSetup& t);

// Encodes display-linear RGB in place for the display (Linear: unchanged).
double encode_display(Display d, double linear, double gamma);

// Statistics (stats_options(p)) and the resolved setup: everything but the per-pixel pass.
ToneResult measure(const Image& in, const Params& p, const Calibration& cal, int nthreads = 0);

// Statistics, setup, per-pixel map, conversion to Rec.709, encoding: the per-pixel part of the
// pipeline (engine/pipeline.h adds the spatial steps).
ToneResult tonemap_image(const Image& in, const Params& p, Display display, const Calibration& cal,
                         int nthreads = 0);
// The same, in place: `in` becomes the result's image (no second frame in memory).
ToneResult tonemap_image(Image&& in, const Params& p, Display display, const Calibration& cal, int nthreads = 0);

// Applies a resolved setup to every pixel (no statistics); the pipeline (engine/pipeline.cpp), banded
// runs (io/banded.cpp) and the benchmarks use it directly. `dst` may alias `src`.
enum class EnginePath { Fast, Reference };
void apply_setup(Image& dst, const Image& src, const ToneSetup& t, const Vec3& w, Display display,
                 double gamma, int nthreads = 0, EnginePath path = EnginePath::Fast);

}  // namespace otm
