// Reinhard, Stark, Shirley, Ferwerda 2002, "Photographic Tone Reproduction for Digital Images"
// (SIGGRAPH), global operator, as in the lecture ("Photographic Tonemapping"):
//   L~w = exp( (1/N) sum log(delta + Lw(x,y)) )                (eq. 1, log-average luminance)
//   L   = (a / L~w) * Lw                                       (eq. 2, key a)
//   Ld  = L / (1 + L)                                          (eq. 3)
//   Ld  = L (1 + L / Lwhite^2) / (1 + L)                       (eq. 4, burn-out above Lwhite)
// Defaults and their reasons:
//   a = 0.18: middle grey, the "normal key" of the Zone System (paper sec. 2); the lecture
//     also shows a = 0.5 (high key).
//   delta = 1e-5 (relative units): keeps log() finite on black pixels; the value pfstools uses.
//   Lwhite: none (eq. 3). `max` sets Lwhite = max scaled luminance, as pfstools does, so only
//     the brightest pixel reaches 1. `auto` is the JGT estimate below.
// Automatic parameters, Reinhard 2002, "Parameter estimation for photographic tone
// reproduction", Journal of Graphics Tools 7(1), with Lmin, Lmax the 1st and 99th
// percentiles of the luminance (robust against outliers, as that paper advises):
//   a      = 0.18 * 4^((2 log2 L~w - log2 Lmin - log2 Lmax) / (log2 Lmax - log2 Lmin))    (JGT eq. 1)
//   Lwhite = 1.5 * 2^(log2 Lmax - log2 Lmin - 5)                                         (JGT eq. 2)
// Colour: Cd = (Cw / Lw)^s * Ld (s = 1: luminance ratio; Schlick 1994 / paper sec. 3); the
// per-channel variant applies eq. 2-4 to R, G and B separately, which desaturates highlights.
// Ranges: L >= 0 (negative is treated as 0), Lwhite > 0 (kInf means none); output in [0, 1)
// for eq. 3 and [0, 1] for L <= Lwhite with eq. 4.
#pragma once

#include "operators/reinhard/dodge_burn.h"
#include "operators/operator.h"

#include <nlohmann/json_fwd.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace otm {

constexpr double kDefaultKey = 0.18;       // Reinhard 2002 sec. 2, middle grey
constexpr double kHighKey = 0.5;           // lecture, "Key = 0.5"
constexpr double kBurnOutWhitePreset = 4.0;  // see reinhard.cpp: look "Photographic burn-out"

enum class WhiteMode { None, Value, Max, Auto };  // eq. 4 L_white: none (eq. 3), given, max, JGT eq. 2

// The operator's own options (Params::own<ReinhardOptions>()); delta is Params' (shared).
struct ReinhardOptions {
    double key = kDefaultKey;        // --key: a in (0, 1]
    bool key_auto = false;           // --key auto: JGT eq. 1
    WhiteMode white_mode = WhiteMode::None;
    double white = kInf;             // --white: L_white for WhiteMode::Value, > 0
    bool per_channel = false;        // --per-channel: the curve per RGB channel instead of luminance
    double saturation = 1.0;         // --saturation: colour exponent s in [0, 2]
    // --local: dodging-and-burning (Reinhard 2002 sec. 3.2; operators/reinhard/dodge_burn.h)
    int local_scales = kLocalScales;        // --scales, [1, 16]
    double local_phi = kLocalPhi;           // --phi, [0, 64]
    double local_epsilon = kLocalEpsilon;   // --epsilon, (0, 1]
};

// eq. 3 / eq. 4. white = +Inf gives eq. 3.
inline double reinhard_curve(double L, double white)
{
    if (!(L > 0))
        return 0.0;
    if (std::isinf(L))
        return std::isinf(white) ? 1.0 : L;
    const double burn = std::isinf(white) ? 1.0 : 1.0 + L / (white * white);
    return L * burn / (1.0 + L);
}

// eq. 2 scale a / L~w
inline double reinhard_scale(double key, double log_average)
{
    return log_average > 0 ? key / log_average : 1.0;
}

// JGT eq. 1. Falls back to 0.18 when the percentiles do not span a range.
inline double reinhard_auto_key(double log_average, double lmin, double lmax)
{
    if (!(lmin > 0) || !(lmax > lmin) || !(log_average > 0))
        return kDefaultKey;
    const double l2min = std::log2(lmin), l2max = std::log2(lmax);
    return kDefaultKey * std::pow(4.0, (2.0 * std::log2(log_average) - l2min - l2max) / (l2max - l2min));
}

// JGT eq. 2.
inline double reinhard_auto_white(double lmin, double lmax)
{
    if (!(lmin > 0) || !(lmax > lmin))
        return std::numeric_limits<double>::infinity();  // no range: no burn-out
    return 1.5 * std::pow(2.0, std::log2(lmax) - std::log2(lmin) - 5.0);
}

// Eq. 4 inverted: the scaled L with f(L) = Ld, the positive root of L^2/W^2 + (1 - Ld) L - Ld = 0;
// +Inf when eq. 3 never reaches Ld (Ld >= 1 with W = +Inf).
double reinhard_inverse_curve(double Ld, double white);

// The operator (registry), and the pieces the night operator reuses for its curve (the global
// curve's options: key, white, colour; not the local ones).
const Operator& reinhard_operator();
void reinhard_set_curve_options(const OptionValues& v, ReinhardOptions& o);
void reinhard_validate_curve(const ReinhardOptions& o);
// The inverse of reinhard_set_curve_options (Operator::own_options)
void reinhard_curve_options(const ReinhardOptions& o, OptionMap& out);
// The auto policy's photographic parameters: JGT key, burn-out (white = auto) when the scaled
// maximum exceeds the JGT eq. 2 white. Logs the "key" and "burn_out" decisions.
ReinhardOptions reinhard_auto_options(const SceneFacts& f, std::vector<Decision>& log);
// The look tags' JSON: the curve's options and delta
void reinhard_params_to_json(const ReinhardOptions& o, double delta, nlohmann::json& j);
void reinhard_params_from_json(const nlohmann::json& j, ReinhardOptions& o, double& delta);

}  // namespace otm
