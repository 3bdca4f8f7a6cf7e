// One pipeline for every entry point: `apply`, `apply --operator auto` (which only chooses the
// Pipeline, engine/auto.h), the plugin's hosts and every later one run these steps, in
// this order:
//   1. input policy   per pixel in every step: NaN as 0, +Inf as the frame's white, negatives
//                     as 0 (engine/tonemap.h); the working space from the file's primaries
//   2. statistics     of the scene as given, with the operator's delta and percentiles
//                     (stats_options); measured once, before any spatial step, because the
//                     eye adapts to the scene, and because steps 4 and 5 need them
//   3. resolve        the operator against them (night: La and w from the photopic image, the
//                     curve on the night-mapped image's statistics)
//   4. night acuity   the acuity blur and noise (operators/night/acuity.h), where the setup has a
//                     night map; La from step 3
//   5. bloom          (filters/bloom.h), with the bright-pass threshold from step 3's curve
//   5b. local         local adaptation where Params::local (engine/local.h): rewrites each
//                     pixel so that step 6's global curve gives the local operator's result
//   6. tone map       step 3's setup per pixel: night map, curve, colour
//   7. gamut          the policy of Params::gamut
//   8. encode         sRGB, gamma or display-linear
// A step that has nothing to do says so in the log, with the reason.
#pragma once

#include "engine/tonemap.h"
#include "filters/bloom.h"

#include <optional>
#include <string>
#include <vector>

namespace otm {

struct Pipeline {
    Params tone;                        // the operator and its parameters (gamut, gamma included)
    std::optional<BloomOptions> bloom;  // step 5; none: no bloom
    Display display = Display::SRGB;
    int nthreads = 0;
};

struct PipelineResult {
    ToneResult tone;                // the image (encoded), statistics, setup, calibration
    std::vector<std::string> log;   // one line per spatial step: what ran, and why
};

// Runs the steps on `img` (consumed: the result's image reuses its memory). `measured`, when
// given, is steps 2 and 3 already done for this image and p.tone (the auto policy's), and
// is used instead of measuring again.
PipelineResult run_pipeline(const Pipeline& p, Image&& img, const ToneResult* measured = nullptr);

// Steps 2 and 3 alone: the statistics and the resolved setup of `img` for `tone`, calibrated
// as the file and tone.nits_per_unit say.
ToneResult measure(const Image& img, const Params& tone, int nthreads = 0);

}  // namespace otm
