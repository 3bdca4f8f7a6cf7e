#include "engine/pipeline.h"

#include "engine/calibration.h"
#include "engine/local.h"
#include "operators/registry.h"

namespace otm {

ToneResult measure(const Image& img, const Params& tone, int nthreads)
{
    return measure(img, tone, resolve_calibration(img, tone.nits_per_unit), nthreads);
}

PipelineResult run_pipeline(const Pipeline& p, Image&& img, const ToneResult* measured)
{
    PipelineResult out;
    // Statistics and setup of the scene as given
    out.tone = measured ? *measured : measure(img, p.tone, p.nthreads);
    const ToneSetup& t = out.tone.setup;
    // The operator's own spatial step (night: acuity and noise)
    if (std::optional<std::string> line = operator_info(p.tone.op).spatial_step(p.tone, t, img, p.nthreads))
        out.log.push_back(*line);
    // Bloom, with the threshold from the setup's curve
    if (p.bloom) {
        BloomReport rep;
        Image bloomed;
        bloom(bloomed, img, *p.bloom, display_to_scene(t), &rep);
        img = std::move(bloomed);
        out.log.push_back(rep.reason);
    }
    // Local adaptation: the pixels rewritten so that the setup's curve gives the local result
    if (p.tone.local)
        out.log.push_back(local_adapt(img, t, p.tone, out.tone.stats, out.tone.calibration, p.nthreads).reason);
    // Tone map, gamut and encode, in place
    out.tone.image = std::move(img);
    apply_setup(out.tone.image, out.tone.image, t, out.tone.weights, p.display, p.tone.gamma, p.nthreads);
    return out;
}

}  // namespace otm
