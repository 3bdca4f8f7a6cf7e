#include "core/color.h"

#include <Imath/ImathMatrix.h>

#include <cmath>

namespace otm {

bool Chromaticities::operator==(const Chromaticities& o) const
{
    return rx == o.rx && ry == o.ry && gx == o.gx && gy == o.gy && bx == o.bx && by == o.by
           && wx == o.wx && wy == o.wy;
}

bool Chromaticities::approx_equal(const Chromaticities& o, double tol) const
{
    const double a[8] = { rx, ry, gx, gy, bx, by, wx, wy };
    const double b[8] = { o.rx, o.ry, o.gx, o.gy, o.bx, o.by, o.wx, o.wy };
    for (int i = 0; i < 8; ++i)
        if (std::fabs(a[i] - b[i]) > tol)
            return false;
    return true;
}

Chromaticities rec709_chromaticities() { return { 0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, 0.3290 }; }
Chromaticities acescg_chromaticities() { return { 0.713, 0.293, 0.165, 0.830, 0.128, 0.044, 0.32168, 0.33767 }; }
Chromaticities ap0_chromaticities() { return { 0.7347, 0.2653, 0.0, 1.0, 0.0001, -0.077, 0.32168, 0.33767 }; }

const Names<WorkingSpace>& working_space_names()
{
    static const Names<WorkingSpace> names{ { { WorkingSpace::Rec709, "rec709" }, { WorkingSpace::ACEScg, "acescg" } },
                                            { { WorkingSpace::Rec709, "srgb" } } };
    return names;
}

std::optional<WorkingSpace> parse_working_space(const std::string& name) { return working_space_names().parse(name); }

Chromaticities chromaticities_of(WorkingSpace ws)
{
    return ws == WorkingSpace::ACEScg ? acescg_chromaticities() : rec709_chromaticities();
}

Mat3 identity3() { return { 1, 0, 0, 0, 1, 0, 0, 0, 1 }; }

// Mat3 is row-major, as Imath's Matrix33 (x[row][col]); Imath does the products and inverses
static Imath::M33d to_imath(const Mat3& m)
{
    return Imath::M33d(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]);
}

static Mat3 from_imath(const Imath::M33d& m)
{
    return { m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2] };
}

Mat3 multiply(const Mat3& a, const Mat3& b) { return from_imath(to_imath(a) * to_imath(b)); }

Vec3 apply(const Mat3& m, const Vec3& v)
{
    return { m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
             m[6] * v[0] + m[7] * v[1] + m[8] * v[2] };
}

// Gauss-Jordan with partial pivoting; a singular matrix throws (primaries on a line)
Mat3 invert(const Mat3& m) { return from_imath(to_imath(m).gjInverse(true)); }

bool Chromaticities::valid() const
{
    for (double v : { rx, ry, gx, gy, bx, by, wx, wy })
        if (!std::isfinite(v))
            return false;
    // Primaries may be imaginary (ACES AP0's blue has y < 0), but not at y = 0
    if (ry == 0 || gy == 0 || by == 0 || !(wy > 0))
        return false;
    // Twice the area of the primaries' triangle in xy
    return std::fabs((gx - rx) * (by - ry) - (bx - rx) * (gy - ry)) > 1e-9;
}

static Vec3 xy_to_XYZ(double x, double y) { return { x / y, 1.0, (1.0 - x - y) / y }; }

Mat3 rgb_to_xyz(const Chromaticities& c)
{
    // Columns are the XYZ of each primary at Y = 1 (SMPTE RP 177, eq. 3)
    const Vec3 r = xy_to_XYZ(c.rx, c.ry), g = xy_to_XYZ(c.gx, c.gy), b = xy_to_XYZ(c.bx, c.by);
    const Mat3 P = { r[0], g[0], b[0], r[1], g[1], b[1], r[2], g[2], b[2] };
    // Scale the columns so that RGB (1,1,1) maps to the white (eq. 5)
    const Vec3 S = apply(invert(P), xy_to_XYZ(c.wx, c.wy));
    Mat3 M = P;
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
            M[row * 3 + col] *= S[col];
    return M;
}

Mat3 bradford(double sx, double sy, double dx, double dy)
{
    // Lam 1985 cone response matrix
    const Mat3 B = { 0.8951, 0.2664, -0.1614, -0.7502, 1.7135, 0.0367, 0.0389, -0.0685, 1.0296 };
    const Vec3 s = apply(B, xy_to_XYZ(sx, sy));
    const Vec3 d = apply(B, xy_to_XYZ(dx, dy));
    const Mat3 D = { d[0] / s[0], 0, 0, 0, d[1] / s[1], 0, 0, 0, d[2] / s[2] };
    return multiply(invert(B), multiply(D, B));
}

Mat3 rgb_to_rgb(const Chromaticities& src, const Chromaticities& dst)
{
    Mat3 m = rgb_to_xyz(src);
    if (std::fabs(src.wx - dst.wx) > 1e-6 || std::fabs(src.wy - dst.wy) > 1e-6)
        m = multiply(bradford(src.wx, src.wy, dst.wx, dst.wy), m);
    return multiply(invert(rgb_to_xyz(dst)), m);
}

Vec3 luminance_weights(const Chromaticities& c)
{
    const Mat3 m = rgb_to_xyz(c);
    return { m[3], m[4], m[5] };
}

}  // namespace otm
