// Generates the OCIO config from the operator registry (operators/operator.h), so the config
// and the exact engine share one definition per operator.
//
// Each look is packaged by its LookShape:
//   Exponent:            ExponentTransform 1/g (negatives clamp)
//   Scale:               Range clamp(min 0) -> <id>_scale.ctf
//   ScaleLuminanceCurve: Range clamp(min 0) -> <id>_scale.ctf -> Matrix RGB->XYZ -> XYZ_TO_xyY
//                        -> curve_<id>.ctf (half-domain LUT1D: x, y identity, f on Y)
//                        -> xyY_TO_XYZ -> Matrix XYZ->RGB
//   ScaleRgbCurve:       Range clamp(min 0) -> <id>_scale.ctf -> curve_<id>.ctf (f on R, G, B)
// <id>_scale.ctf is a CTF v2 GradingPrimary (style linear) whose Exposure master is
// log2(s) with s the look's scale for reference_stats(), and is a DynamicParameter PRIMARY, so
// a host's own DYNAMIC_PROPERTY_EXPOSURE does not clash (shared/NOTES.md).
// A half-domain LUT1D has one entry per half-float code: exact at every half value, linear
// between adjacent codes for float input, clamped above 65504.
#pragma once

#include "operators/operator.h"

#include <OpenColorIO/OpenColorIO.h>

#include <string>

namespace otm {

namespace OCIO = OCIO_NAMESPACE;

// The GradingPrimary exposure (stops) that realises scale s: log2(s), finite for any s.
double exposure_for_scale(double s);
// Default exposure of a look: the scale it has for reference_stats().
double look_default_exposure(const LookDef& look);
// Curve id shared by looks with the same curve, e.g. "reinhard_Y", "reinhard_white_4_Y".
std::string look_curve_id(const LookDef& look);

// The look's CTF scale transform and curve LUT, as written to the config folder.
OCIO::GroupTransformRcPtr make_scale_transform(const LookDef& look);
OCIO::GroupTransformRcPtr make_curve_transform(const LookDef& look);

// The config in memory; its FileTransforms name files in the `luts` search path.
OCIO::ConfigRcPtr make_config();

// Writes DIR/config.ocio and DIR/luts/*.ctf. Throws otm::Error on I/O failure.
void write_config(const std::string& dir);

}  // namespace otm
