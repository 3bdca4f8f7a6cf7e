// Local adaptation, a spatial step of the pipeline (engine/pipeline.h) between bloom and the
// tone map, for each operator with a local variant (Operator::has_local: Reinhard's
// dodging-and-burning, operators/reinhard/dodge_burn.h; Ward 1994 local, operators/ward94/ward94.h).
// The variants' Gaussians are filters/gaussian.h.
//
// Colour and the rest of the pipeline. The step rewrites each pixel's RGB by one factor, so
// that the global setup's own curve f and scale s, applied per pixel by the engine, give the
// local result: Y' = f^-1(Ld) / s, C' = C Y'/Y (chromaticity kept, the saturation exponent and
// the gamut policy as the global operator). Ld at or above f's display white is mapped to
// f^-1(1) (display white; +Inf for eq. 3, then f^-1(1 - 1e-9)). A host that applies the config's
// look on the GPU or the CPU does the same: measure the look (plugin::LookProcessor::adapt),
// local_adapt() with that setup, then LookProcessor::apply.
// NaN/Inf policy: non-finite pixels neither spread nor are rewritten (0 in the blur input; the
// engine then applies its own policy to them); negative channels count as 0 in Y.
#pragma once

#include "core/image.h"
#include "operators/operator.h"

#include <cstdint>
#include <string>
#include <vector>

namespace otm {

// Options: Params::local switches the step on, for an operator with Operator::has_local();
// the operator's own options carry its parameters (Reinhard: --scales, --phi, --epsilon;
// Ward 1994: --adapt-radius), and validate (operators/registry.h) checks them.

struct LocalReport {
    bool applied = false;
    std::string reason;              // one line
    std::vector<uint8_t> scale_map;  // Reinhard: m per pixel (w x h), when asked for
};

// The spatial step: rewrites the RGB of scene-linear `img` so that the global setup `t`
// (resolved for p.op from `stats` and `cal` of the same image) gives the local operator's
// result (see above). p.op must have a local variant (Operator::has_local).
LocalReport local_adapt(Image& img, const ToneSetup& t, const Params& p, const ImageStats& stats,
                        const Calibration& cal, int nthreads = 0, bool want_scale_map = false);

// When a scene calls for local adaptation, from its statistics and the global setup's curve.
//   range_stops:  log2(p99 / p1), the scene's dynamic range without its outliers
//   crushed:      the fraction of finite pixels that the global curve puts in the bottom or
//                 top 5 % of sRGB display codes (Ld encoded below 0.05 or above 0.95)
// Recommended when range_stops >= kLocalRangeStops and crushed >= kLocalCrushed. Tuned on the
// built-in sunlit interior and the OpenEXR sample images (docs/local.md lists what it chose on
// each): 12 stops is where the global curve starts to lose a room's shadows or a window's
// highlights (Desk 15.5, Tree 13.1, interior 16.8 stops pass; Bonita 11.6, MtTamNorth 10.4 do not);
// 10 % of the frame in the outer codes separates those scenes (12.5 %, 15.5 %, 24 %) from
// wide-range frames where only a light source or a shadow corner is crushed (StageEnvLatLong:
// 13.8 stops, 7 %).
constexpr double kLocalRangeStops = 12.0;
constexpr double kLocalCrushed = 0.10;
constexpr double kLocalCodeBand = 0.05;
struct LocalAdvice {
    bool recommended = false;
    double range_stops = 0, crushed = 0, crushed_low = 0, crushed_high = 0;
    std::string reason;  // one line, with the numbers and the thresholds
};
LocalAdvice advise_local(const Image& img, const ToneSetup& t, const ImageStats& stats, int nthreads = 0);

// When a scene that calls for local adaptation needs gradient-domain compression rather than
// the operator's own neighbourhoods (dodging-and-burning). A local variant adapts over
// neighbourhoods of at most Operator::local_reach_px: inside a region wider than that, V = L and
// it gives the global curve's tone (Reinhard 2002 eq. 7 with V1 = L is eq. 3). So the figure is
// the global curve on the frame averaged over cells of that reach:
//   wide_crushed: the fraction of finite pixels whose cell's mean luminance the global curve puts
//                 in the outer 5 % of sRGB codes (as LocalAdvice::crushed, on the cell means)
// Gradient compression when wide_crushed >= kGradientWideCrushed: most of the frame is in
// regions whose tone dodging-and-burning cannot lift, while the gradient-domain pyramid attenuates
// the large gradients between them at every scale. Checked against TMQI on the four frames of
// docs/local.md that call for local adaptation: the rule picks the higher score on each (the
// interior 25.0 %, Desk 11.9 % and Tree 7.7 % keep dodging-and-burning; the wide-float-range chart,
// 91.4 %, goes to gradient compression).
constexpr double kGradientWideCrushed = 0.50;
struct GradientAdvice {
    bool recommended = false;
    double reach_px = 0;  // the cell size, pixels
    int cells_x = 0, cells_y = 0;
    double wide_crushed = 0, wide_crushed_low = 0, wide_crushed_high = 0;
    std::string reason;  // one line, with the numbers and the threshold
};
GradientAdvice advise_gradient(const Image& img, const ToneSetup& t, double reach_px, int nthreads = 0);

}  // namespace otm
