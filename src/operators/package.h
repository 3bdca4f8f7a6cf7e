// A look's OCIO packaging as a list of generic steps, without OpenColorIO (otm_operators does
// not link it). Each operator's package() says which steps realise its look; the
// OCIO adapter (plugin/src/config_builder.h) turns every step kind into the same transform for any
// operator, writes the file-backed steps into the config's `luts` folder, and can swap the
// half-domain LUT for a log2 shaper + N-entry LUT (the benchmark's LUT methods).
#pragma once

#include "core/color.h"

#include <functional>
#include <string>
#include <vector>

namespace otm {

struct LookDef;
struct ToneSetup;

struct PackStep {
    enum class Kind {
        ClampNegative,  // RangeTransform min 0: negatives and -Inf to 0
        Exponent,       // ExponentTransform value per RGB, negatives clamp (gamma correction)
        DynamicScale,   // grade file $OTM_GRADES/<id>_grade.clf (plugin/src/grades.h look_scale_file): GradingPrimary (linear) exposure, dynamic, default `value` stops
        Matrix,         // MatrixTransform: `matrix` (row-major 3x3), then + `offset`
        ToxyY,          // FixedFunction XYZ_TO_xyY
        FromxyY,        // its inverse
        HalfLut,        // file curve_<id>.ctf: half-domain LUT1D, channel c of code value v -> lut(v)[c]
        // grade file $OTM_GRADES/<id>_curve.clf (plugin/src/grades.h curve_grade_file) on (x, y, L):
        // a camera log that passes x and y (its linear segment) and takes log2 L into [0, 1], then
        // a 3-channel LUT1D of the image's curve (curve_table; x and y identity); default: the
        // curve for reference_stats()
        DynamicCurve,
    };
    Kind kind = Kind::ClampNegative;
    double value = 0;          // Exponent: the exponent; DynamicScale: the default exposure, stops
    std::string id;            // DynamicScale: the look id; HalfLut: the curve id (shared by looks)
    std::string description;   // HalfLut: the file's description
    Mat3 matrix = identity3();
    Vec3 offset{ 0, 0, 0 };
    // HalfLut: the three channel outputs at input value v (every half code, NaN and Inf included)
    std::function<void(float v, float out[3])> lut;
    // HalfLut: true when the input is a non-negative linear value, so a log2 shaper over
    // [2^-24, 2^16] may replace the half domain (false for LUTs on logarithms).
    bool linear_domain = true;
};

struct LookPackage {
    std::vector<PackStep> steps;
};

// Building blocks shared by the operators' packages.
PackStep pack_step(PackStep::Kind k);
PackStep pack_matrix(const Mat3& m, const Vec3& offset = { 0, 0, 0 });
// The look's dynamic scale, defaulting to the scale its operator resolves for reference_stats()
PackStep pack_dynamic_scale(const LookDef& look);
// Rec.709 -> xyY and back around a luminance-only step (chromaticity kept exactly; black stays
// black: OCIO's xyY guards its divisions). The config's reference space is Linear Rec.709.
std::vector<PackStep> pack_to_xyY();
std::vector<PackStep> pack_from_xyY();
// A tone curve on luminance with chromaticity kept: Rec.709 -> xyY, the half-domain LUT `lut`
// (its id and description as given) applying f to Y (x and y pass, non-finite as 0; a NaN code
// gives 0), and back; appended to `pk`
void pack_luminance_curve(LookPackage& pk, PackStep lut, std::function<double(double)> f);
// A per-image curve on luminance (Operator::per_image_curve) with chromaticity kept: Rec.709 ->
// xyY, the look's DynamicCurve (its grade file: the image's curve over log2 L), and back;
// appended to `pk`. L is the scaled luminance: the look's dynamic scale comes before.
void pack_image_curve(LookPackage& pk, const LookDef& look);

// A per-image curve f(L) (Operator::curve) sampled for a LUT over log2 L: `values[k]` is f at
// log2 L = lo_stops + k (hi_stops - lo_stops) / (n - 1), linear between (the LUT1D's
// interpolation). The nodes fall on the operator's curve_grid (each of its intervals split into
// the same number of steps, as many as `max_nodes` allows), and the table starts below the
// grid's lo, by whole intervals, until f falls under kCurveTableFloor (at most two grid widths
// lower): below its first node a LUT holds the first value. Without a grid: 24 stops either side
// of L = 1, uniform.
struct CurveTable {
    double lo_stops = 0, hi_stops = 0;
    int per_interval = 1;  // LUT steps per interval of the grid
    std::vector<double> values;
};
constexpr double kCurveTableFloor = 1e-6;  // display-linear: 0.013 10-bit codes through sRGB
CurveTable curve_table(const ToneSetup& t, int max_nodes);

}  // namespace otm
