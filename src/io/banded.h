// The pipeline on a frame in bands of rows, for frames above --max-memory (internal).
//
// Where no step needs the whole frame (a global operator that resolves from the statistics of
// the scene as given, no bloom, no local adaptation, no night map), run_pipeline's steps 2, 3
// and 6-8 run in two reads of the file: the statistics band by band (StatsAccumulator: the
// same bands, in the same order, as compute_stats), then the tone map band by band into the
// writer. The output is the file run_pipeline's whole frame gives, bit for bit; the working
// memory is the bands' (BandReader::bytes_per_pixel per pixel of a band) and, where the
// operator needs percentiles, 4 bytes per positive pixel.
#pragma once

#include "engine/pipeline.h"
#include "io/bands.h"

#include <functional>
#include <string>

namespace otm {

// "" where `p` can run in bands; else what needs the whole frame, as the option that asks for it
std::string banded_obstacle(const Pipeline& p);

// The input policy of each band before any step (the caller's: decoding of display-encoded
// integer samples, the working space's primaries); may be empty
using BandPrepare = std::function<void(Image&)>;

// The bands for `in` under the working-memory limit (io/preflight.h max_memory()): bands of
// about an eighth of the limit (at most 256 MiB), and never above it with the statistics' 4
// bytes per pixel for the percentiles where the operator needs them.
struct BandPlan {
    int rows = 0;                 // rows per band (BandReader::band_rows)
    uint64_t working_bytes = 0;   // the working memory they need
};
// Throws otm::Error naming `path` and the --max-memory that would allow it when even bands
// of the smallest height the file allows are above the limit.
BandPlan plan_bands(const Pipeline& p, const BandReader& in, const std::string& path);

// Steps 2 and 3 (engine/pipeline.h) over the bands of `in`, `rows` rows each
// (BandReader::band_rows). `p` must pass banded_obstacle; the result's image is empty.
ToneResult measure_banded(const Pipeline& p, BandReader& in, int rows, const BandPrepare& prepare);

// Steps 6-8 of `measured` over the bands of `in` into `out`.
void apply_banded(const Pipeline& p, const ToneResult& measured, BandReader& in, int rows,
                  const BandPrepare& prepare, BandWriter& out, const std::function<void(double)>& progress = {});

}  // namespace otm
