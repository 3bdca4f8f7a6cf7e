#include "io/banded.h"

#include "engine/calibration.h"
#include "operators/registry.h"
#include "io/preflight.h"

#include <algorithm>

namespace otm {

BandPlan plan_bands(const Pipeline& p, const BandReader& in, const std::string& path)
{
    const Image& header = in.header();
    const uint64_t width = uint64_t(header.width), bpp = in.bytes_per_pixel();
    const uint64_t band_target = std::min<uint64_t>(max_memory() / 8, uint64_t(256) << 20);
    BandPlan b;
    b.rows = std::min(header.height,
                      in.band_rows(int(std::min<uint64_t>(uint64_t(header.height), band_target / (width * bpp) + 1))));
    const bool percentiles = stats_options(p.tone).percentiles;
    b.working_bytes = uint64_t(b.rows) * width * bpp + (percentiles ? uint64_t(4) * width * uint64_t(header.height) : 0);
    if (b.working_bytes > max_memory())
        throw Error(path + ": even in bands of " + std::to_string(b.rows) + " rows, " + std::to_string(header.width)
                    + " x " + std::to_string(header.height) + " pixels need about " + format_bytes(b.working_bytes)
                    + " of working memory, above the limit of " + format_bytes(max_memory()) + "; pass --max-memory "
                    + format_size_option(b.working_bytes) + " to allow it");
    return b;
}

std::string banded_obstacle(const Pipeline& p)
{
    if (p.bloom)
        return "--bloom-radius (bloom spreads light across the frame)";
    if (p.tone.local)
        return "--local (local adaptation blurs across the frame)";
    if (!operator_info(p.tone.op).resolves_from_statistics())
        return "--operator " + operator_info(p.tone.op).name() + " (it measures the whole image, not only its statistics)";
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
