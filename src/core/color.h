// Colour science shared by every operator: primaries, RGB<->XYZ matrices and the luminance
// weights that define Y for a working space.
//
//   M_RGB->XYZ from primaries (xr,yr),(xg,yg),(xb,yb) and white (xw,yw):
//     columns are S_i * (x_i/y_i, 1, (1-x_i-y_i)/y_i), with S = P^-1 * W       (SMPTE RP 177-1993, eq. 3-6)
//   Luminance Y = row 1 of M_RGB->XYZ applied to RGB (CIE 1931 Y, relative units).
//   Rec.709 xy with D65 (0.3127, 0.3290) gives (0.2126390, 0.7151687, 0.0721923), which
//   BT.709 rounds to 0.2126/0.7152/0.0722; the lecture's 0.21/0.72/0.07 are these rounded. Its 683 lm/W is the luminous efficacy at 555 nm, which turns a spectral
//   radiance in W/(sr m^2) into cd/m^2; RGB files carry no spectral units, so absolute
//   luminance comes from the file's calibration instead (see engine/calibration.h).
//
//   Chromatic adaptation between different whites uses the linear Bradford transform
//   (Lam 1985; as in ACES and OpenColorIO-Config-ACES).
#pragma once

#include "util/names.h"

#include <array>
#include <optional>
#include <string>

namespace otm {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major

struct Chromaticities {
    double rx, ry, gx, gy, bx, by, wx, wy;
    bool operator==(const Chromaticities& o) const;
    bool approx_equal(const Chromaticities& o, double tol = 1e-4) const;
    // Finite, primaries' y != 0, white y > 0, and primaries that span a triangle: rgb_to_xyz is
    // then invertible
    bool valid() const;
};

// ITU-R BT.709 primaries, D65 white (also sRGB, IEC 61966-2-1).
Chromaticities rec709_chromaticities();
// ACES AP1 (ACEScg), ACES white ~D60 (SMPTE ST 2065-1 / S-2014-004).
Chromaticities acescg_chromaticities();
// ACES AP0 (ACES2065-1).
Chromaticities ap0_chromaticities();

enum class WorkingSpace { Rec709, ACEScg };
// "rec709" | "acescg"; returns std::nullopt for any other name.
const Names<WorkingSpace>& working_space_names();  // rec709 (alias srgb), acescg
std::optional<WorkingSpace> parse_working_space(const std::string& name);
Chromaticities chromaticities_of(WorkingSpace ws);

Mat3 rgb_to_xyz(const Chromaticities& c);
Mat3 invert(const Mat3& m);
Mat3 multiply(const Mat3& a, const Mat3& b);
Vec3 apply(const Mat3& m, const Vec3& v);
Mat3 identity3();
// Bradford chromatic adaptation from white (sx,sy) to white (dx,dy), in XYZ.
Mat3 bradford(double sx, double sy, double dx, double dy);
// RGB in `src` primaries to RGB in `dst` primaries, adapting the white with Bradford.
Mat3 rgb_to_rgb(const Chromaticities& src, const Chromaticities& dst);

// Luminance weights (row Y of rgb_to_xyz). They sum to 1 for any valid primaries.
Vec3 luminance_weights(const Chromaticities& c);

}  // namespace otm
