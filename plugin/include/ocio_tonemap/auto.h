// "Model only what the scene requires": measured statistics decide which tone curve, whether
// burn-out, bloom and the night model are needed, and why. Thresholds (named below):
//   tone curve   normalisation alone when the robust range p1..p99.9 spans at most
//                kLdrOrders orders of magnitude (an 8-bit display shows about 2.4, so
//                normalisation keeps every level); else the photographic operator with the
//                automatic key (Reinhard 2002 JGT eq. 1).
//   burn-out     when the scaled maximum s Lmax exceeds Lwhite of JGT eq. 2: then Lwhite = auto.
//   night        when the adaptation luminance La (log-average, cd/m^2) is below the CIE
//                191:2010 photopic limit of 5 cd/m^2 (mesopic or scotopic): the night operator.
//   bloom        when some pixel exceeds display white (what the chosen curve maps to 1) by
//                kBloomOverWhite (2 stops: a light source, not a clipped highlight); radius 1 %
//                of the frame diagonal (the lecture's 8 px on an 800 px frame), bright pass at
//                display white, mix 1 (energy above white is spread, energy is conserved).
#pragma once

#include "core/image.h"
#include "engine/tonemap.h"
#include "ocio_tonemap/bloom.h"
#include "operators/night/night.h"
#include "operators/operator.h"

#include <optional>
#include <string>
#include <vector>

namespace otm {

constexpr double kLdrOrders = 2.0;
constexpr double kBloomOverWhite = 4.0;
constexpr double kBloomRadiusFraction = 0.01;

struct Decision {
    std::string name;    // "tone_curve", "burn_out", "night", "bloom", "key"
    std::string value;   // "normalize", "yes", "no", "0.146"...
    std::string reason;  // measured numbers against the threshold
};

struct Recommendation {
    ImageStats stats;
    Calibration calibration;
    double la_nits = 0;
    VisionClass vision = VisionClass::Photopic;
    double auto_key = 0.18;
    Params params;  // what --operator auto runs
    ToneSetup setup;  // params resolved for this image (night map included): what apply runs
    bool bloom = false;
    BloomOptions bloom_options;
    bool night = false;
    std::vector<Decision> decisions;

    std::string json() const;  // one JSON object: statistics, decisions with reasons, parameters
};

// Measures `img` once (log-average with `delta`) and decides; every figure the decisions use is kept.
Recommendation recommend(const Image& img, std::optional<double> nits_per_unit = std::nullopt,
                         double delta = kDefaultDelta, int nthreads = 0);

}  // namespace otm
