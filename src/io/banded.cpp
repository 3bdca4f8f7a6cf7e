#include "io/banded.h"

#include "engine/calibration.h"
#include "operators/registry.h"

namespace otm {

std::string banded_obstacle(const Pipeline& p)
{
    if (p.bloom)
        return "--bloom-radius (bloom spreads light across the frame)";
    if (p.tone.local)
        return "--local (local adaptation blurs across the frame)";
    if (!operator_info(p.tone.op).resolves_from_statistics())
        return "--operator " + operator_info(p.tone.op).name() + " (it measures its own mapped image)";
    return "";
}

ToneResult measure_banded(const Pipeline& p, BandReader& in, int rows, const BandPrepare& prepare)
{
    Image header = in.header();
    if (prepare)
        prepare(header);
    ToneResult r;
    r.calibration = resolve_calibration(header, p.tone.nits_per_unit);
    r.weights = luminance_weights(header.chromaticities);
    // Statistics, band by band in frame order
    StatsAccumulator acc(header.width, header.height, r.weights, stats_options(p.tone, p.nthreads));
    Image band;
    std::vector<unsigned char> passthrough;
    for (int y0 = 0; y0 < header.height; y0 += rows) {
        in.read(y0, rows, band, passthrough);
        if (prepare)
            prepare(band);
        acc.add_rows(band, y0);
    }
    r.stats = acc.finish();
    // Resolve, from the statistics alone
    r.setup = resolve_setup(p.tone, r.stats, r.calibration);
    return r;
}

void apply_banded(const Pipeline& p, const ToneResult& m, BandReader& in, int rows, const BandPrepare& prepare,
                  BandWriter& out, const std::function<void(double)>& progress)
{
    const int height = in.header().height;
    Image band;
    std::vector<unsigned char> passthrough;
    for (int y0 = 0; y0 < height; y0 += rows) {
        in.read(y0, rows, band, passthrough);
        if (prepare)
            prepare(band);
        // Tone map, gamut and encode, in place
        apply_setup(band, band, m.setup, m.weights, p.display, p.tone.gamma, p.nthreads);
        out.write(y0, band, passthrough);
        if (progress)
            progress(double(std::min(height, y0 + rows)) / height);
    }
}

}  // namespace otm
