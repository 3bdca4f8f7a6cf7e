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

// A per-image curve f(L) (Operator::curve) sampled for a LUT whose domain is linear in L below
// the operator's curve_grid lo and logarithmic above it, as the grade's camera log is (CLF
// cameraLinToLog, grades.h): `per_interval` steps of the LUT in each interval of the grid, and one
// interval more below lo for L in [0, 2^lo_stops], where the curve is linear in L (Operator::
// CurveGrid), so that linear interpolation is exact there. values[k] is f at
//   L = 2^lo_stops k / per_interval                                  k <= per_interval
//   log2 L = lo_stops + (hi_stops - lo_stops) (k - per_interval) / (n - 1 - per_interval)   above
// Above hi_stops a LUT holds the last value. Throws otm::Error for a setup without a grid.
struct CurveTable {
    double lo_stops = 0, hi_stops = 0;
    int intervals = 1;     // the grid's
    int per_interval = 1;  // LUT steps per interval of the grid
    std::vector<double> values;
    // The domain's start in the camera log's units: one grid interval below lo_stops
    double domain_lo_stops() const { return lo_stops - (hi_stops - lo_stops) / intervals; }
};
CurveTable curve_table(const ToneSetup& t, int max_nodes);

}  // namespace otm
