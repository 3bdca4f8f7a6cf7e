#include "scenes/scenes.h"

#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>

namespace otm {

namespace {

struct RGB {
    double r, g, b;
};
RGB operator*(RGB a, double k) { return { a.r * k, a.g * k, a.b * k }; }
RGB operator+(RGB a, RGB b) { return { a.r + b.r, a.g + b.g, a.b + b.b }; }

// Integer hash (Wang/Jenkins mix) to [0, 1)
double hash01(int64_t x, int64_t y, uint32_t seed)
{
    uint64_t h = uint64_t(x) * 0x9E3779B97F4A7C15ull ^ (uint64_t(y) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full
                 ^ (uint64_t(seed) << 32);
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ull;
    h ^= h >> 33;
    return double(h >> 11) * (1.0 / 9007199254740992.0);
}

// Smooth value noise in [0, 1] at frequency `f` cells per unit
double value_noise(double u, double v, double f, uint32_t seed)
{
    const double x = u * f, y = v * f;
    const int64_t xi = int64_t(std::floor(x)), yi = int64_t(std::floor(y));
    const double fx = x - xi, fy = y - yi;
    const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
    const double a = hash01(xi, yi, seed), b = hash01(xi + 1, yi, seed);
    const double c = hash01(xi, yi + 1, seed), d = hash01(xi + 1, yi + 1, seed);
    return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy;
}

double fbm(double u, double v, double f, uint32_t seed)
{
    double s = 0, amp = 0.5;
    for (int o = 0; o < 4; ++o, f *= 2, amp *= 0.5)
        s += amp * value_noise(u, v, f, seed + o);
    return s / 0.9375;
}

double disc(double u, double v, double cu, double cv, double r, double aspect)
{
    const double du = (u - cu) * aspect, dv = v - cv;
    return (du * du + dv * dv) <= r * r ? 1.0 : 0.0;
}

// u, v in [0, 1), v down; aspect = width / height
RGB sunlit_interior(double u, double v, double aspect)
{
    // Window on the left wall: sky gradient and the sun
    if (u > 0.08 && u < 0.38 && v > 0.15 && v < 0.55) {
        const bool mullion = std::fabs(u - 0.23) < 0.006 || std::fabs(v - 0.35) < 0.006;
        if (mullion)
            return RGB{ 0.06, 0.05, 0.04 };
        if (disc(u, v, 0.30, 0.24, 0.018, aspect) > 0)
            return RGB{ 1.0, 0.95, 0.85 } * 20000.0;                      // sun, 2e6 cd/m^2
        const double t = (v - 0.15) / 0.4;
        return RGB{ 0.45, 0.65, 1.0 } * (40.0 * (1.0 - 0.5 * t));        // sky, 2000-4000 cd/m^2
    }
    const double tex = 0.85 + 0.3 * fbm(u, v, 24, 7);
    if (v > 0.72) {
        // Floor: a sunlit patch from the window, shadow under a table, falloff into the room
        const double pu = u - 0.55 * (v - 0.72) / 0.28;
        if (pu > 0.18 && pu < 0.42 && v > 0.78)
            return RGB{ 1.0, 0.9, 0.75 } * (12.0 * tex);                  // sunlit floor
        if (u > 0.62 && u < 0.9 && v > 0.8)
            return RGB{ 0.6, 0.5, 0.4 } * (0.0004 * tex);                 // under the table
        const double fall = 0.02 + 0.25 * std::exp(-3.0 * u);
        return RGB{ 0.7, 0.55, 0.4 } * (fall * tex);
    }
    // Walls: light falls off away from the window; a dark corner at the right
    const double fall = 0.01 + 0.6 * std::exp(-4.0 * u);
    double k = fall * tex;
    if (u > 0.93)
        k *= 0.02 + (1.0 - u) * 0.5;                                     // deep corner ~1e-3
    return RGB{ 0.8, 0.78, 0.72 } * k;
}

RGB night_street(double u, double v, double aspect)
{
    // Calibrated in cd/m^2 directly (white_luminance = 1)
    const double lamps[4] = { 0.15, 0.4, 0.65, 0.9 };
    for (double lu : lamps) {
        if (disc(u, v, lu, 0.28, 0.008, aspect) > 0)
            return RGB{ 1.0, 0.6, 0.25 } * 3000.0;                        // sodium lamp head
        if (std::fabs(u - lu) < 0.003 && v > 0.28 && v < 0.7)
            return RGB{ 0.3, 0.3, 0.3 } * 0.004;                          // pole
    }
    if (v < 0.45) {
        // Sky and building silhouettes with a few lit windows
        const double bx = std::floor(u * 7.0);
        const double top = 0.12 + 0.2 * hash01(int64_t(bx), 0, 3);
        if (v > top) {
            const double wu = u * 60, wv = v * 40;
            if (hash01(int64_t(wu), int64_t(wv), 5) > 0.93 && std::fmod(wu, 1.0) > 0.3 && std::fmod(wv, 1.0) > 0.3)
                return RGB{ 1.0, 0.8, 0.5 } * 2.0;                        // lit window
            return RGB{ 0.5, 0.5, 0.55 } * (0.003 + 0.004 * fbm(u, v, 30, 11));
        }
        return RGB{ 0.25, 0.3, 0.6 } * (0.002 * (1.0 + v));              // night sky
    }
    // Street: pools of lamp light on the ground
    double lit = 0.0;
    for (double lu : lamps) {
        const double du = (u - lu) * aspect, dv = (v - 0.75) * 2.5;
        lit += 1.2 * std::exp(-(du * du + dv * dv) / 0.006);
    }
    const double tex = 0.8 + 0.4 * fbm(u, v, 40, 13);
    return RGB{ 1.0, 0.65, 0.35 } * (lit * tex) + RGB{ 0.4, 0.4, 0.45 } * (0.003 * tex);
}

RGB overcast(double u, double v, double)
{
    if (v < 0.45) {
        const double cloud = 0.85 + 0.15 * fbm(u, v, 6, 17);
        return RGB{ 0.92, 0.94, 1.0 } * cloud;                            // overcast sky ~0.8-1.0
    }
    const double horizon = 0.45 + 0.04 * fbm(u, 0, 10, 19);
    if (v < horizon + 0.05)
        return RGB{ 0.25, 0.3, 0.22 } * (0.35 + 0.2 * fbm(u, v, 50, 23)); // tree line
    const double tex = 0.7 + 0.6 * fbm(u, v, 30, 29);
    return RGB{ 0.35, 0.42, 0.25 } * (0.45 * tex);                       // meadow
}

RGB lights(double u, double v, double aspect)
{
    struct Light {
        double u, v, r;
        RGB c;
    };
    static const Light ls[5] = {
        { 0.2, 0.3, 0.006, { 1.0, 0.9, 0.7 } },  { 0.5, 0.5, 0.004, { 1.0, 0.3, 0.2 } },
        { 0.8, 0.35, 0.008, { 0.5, 0.7, 1.0 } }, { 0.35, 0.75, 0.003, { 0.3, 1.0, 0.4 } },
        { 0.7, 0.78, 0.005, { 1.0, 1.0, 1.0 } },
    };
    for (const Light& l : ls)
        if (disc(u, v, l.u, l.v, l.r, aspect) > 0)
            return l.c * 2000.0;                                         // bulbs, 2e5 cd/m^2
    const double tex = 0.8 + 0.4 * fbm(u, v, 20, 31);
    const double ambient = 0.2 + 0.3 * (1.0 - v);  // a lit room: ~20 cd/m^2, photopic
    return RGB{ 0.6, 0.55, 0.5 } * (ambient * tex);
}

struct SceneDef {
    SceneInfo info;
    double nits_per_unit;
    std::function<RGB(double, double, double)> fn;
};

const std::vector<SceneDef>& defs()
{
    static const std::vector<SceneDef> d = {
        { { "sunlit_interior", "room lit through a window with the sun in view, > 7 orders of magnitude" }, 100.0, sunlit_interior },
        { { "night_street", "street lamps at night, log-average luminance below 0.1 cd/m^2" }, 1.0, night_street },
        { { "overcast", "overcast landscape, under 2 orders of magnitude" }, 100.0, overcast },
        { { "lights", "small very bright lights in a lit room, for bloom" }, 100.0, lights },
    };
    return d;
}

}  // namespace

const std::vector<SceneInfo>& scene_list()
{
    static const std::vector<SceneInfo> l = [] {
        std::vector<SceneInfo> v;
        for (const auto& d : defs())
            v.push_back(d.info);
        return v;
    }();
    return l;
}

Image make_scene(const std::string& name, int width, int height)
{
    if (width < 1 || width > 16384 || height < 1 || height > 16384)
        throw Error("--size: " + std::to_string(width) + "x" + std::to_string(height)
                    + " is out of range; expected 1..16384 x 1..16384");
    for (const auto& d : defs()) {
        if (d.info.name != name)
            continue;
        Image img = Image::make(width, height);
        img.white_luminance = d.nits_per_unit;
        img.source_format = "builtin";
        const double aspect = double(width) / double(height);
        OIIO::parallel_for(int64_t(0), int64_t(height), [&](int64_t y) {
            for (int x = 0; x < width; ++x) {
                const RGB c = d.fn((x + 0.5) / width, (y + 0.5) / height, aspect);
                float* p = img.pixel(size_t(y) * width + x);
                p[0] = float(c.r);
                p[1] = float(c.g);
                p[2] = float(c.b);
            }
        }, par(0));
        return img;
    }
    std::string names;
    for (const auto& d : defs())
        names += (names.empty() ? "" : ", ") + d.info.name;
    throw Error("--scene: unknown scene '" + name + "'; expected one of " + names);
}

}  // namespace otm
