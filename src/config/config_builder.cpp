#include "config/config_builder.h"

#include "config/naming.h"
#include "core/color.h"
#include "core/image.h"
#include "operators/night/night.h"
#include "util/format.h"

#include <Imath/half.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace otm {

double exposure_for_scale(double s)
{
    if (!(s > 0) || !std::isfinite(s))
        return 0.0;
    return std::clamp(std::log2(s), -126.0, 126.0);
}

double look_default_exposure(const LookDef& look)
{
    const ToneSetup t = operator_info(look.params.op).setup(look.params, reference_stats(), reference_calibration());
    return exposure_for_scale(t.scale);
}

std::string look_curve_id(const LookDef& look)
{
    const ToneSetup t = operator_info(look.params.op).setup(look.params, reference_stats(), reference_calibration());
    std::string id = t.curve == Curve::Reinhard ? "reinhard" : "identity";
    if (std::isfinite(t.white))
        id += "_white_" + fmt_id(t.white);
    if (look.shape == LookShape::NightScotopicCurve)
        return "night_scotopic_" + id;
    return id + (look.shape == LookShape::ScaleRgbCurve ? "_rgb" : "_Y");
}

static OCIO::MatrixTransformRcPtr matrix(const Mat3& m)
{
    const double m44[16] = { m[0], m[1], m[2], 0, m[3], m[4], m[5], 0, m[6], m[7], m[8], 0, 0, 0, 0, 1 };
    auto t = OCIO::MatrixTransform::Create();
    t->setMatrix(m44);
    return t;
}

OCIO::GroupTransformRcPtr make_scale_transform(const LookDef& look)
{
    auto g = OCIO::GroupTransform::Create();
    g->getFormatMetadata().setID(transform_id(look.id + "_scale").c_str());
    g->getFormatMetadata().addChildElement(OCIO::METADATA_DESCRIPTION,
                                           ("Image-adaptive scale of look '" + look.name
                                            + "': 2^exposure. Dynamic; default for a scene of log-average 0.18.")
                                               .c_str());
    auto gp = OCIO::GradingPrimaryTransform::Create(OCIO::GRADING_LIN);
    OCIO::GradingPrimary v(OCIO::GRADING_LIN);
    v.m_exposure.m_master = look_default_exposure(look);
    gp->setValue(v);
    gp->makeDynamic();
    g->appendTransform(gp);
    return g;
}

// A half-domain LUT1D: one entry per half-float code (65536), exact at every half value
static OCIO::Lut1DTransformRcPtr half_domain_lut()
{
    auto lut = OCIO::Lut1DTransform::Create();
    lut->setInputHalfDomain(true);
    lut->setLength(65536);
    return lut;
}

// The value of half code i
static float half_code(unsigned i)
{
    half h;
    h.setBits(uint16_t(i));
    return float(h);
}

// Night, fully scotopic, in xyY (operators/night/night.h): V = Y (1.33/x - 1.68), since
// (X + Y + Z)/X = 1/x. Products become sums of logs:
//   LUT1D a:  (x, y, Y) -> (log2 g(x), 0, log2 Y),  g(x) = 1.33/x - 1.68 (log2 of 0 as -64)
//   Matrix:   -> (0.25, 0.25, log2 g + log2 Y = log2 V)      (Thompson 2002 chromaticity)
//   LUT1D b:  -> (0.25, 0.25, f(2^b) = f(V))                  (the tone curve on V)
static OCIO::GroupTransformRcPtr make_night_curve(const LookDef& look, const ToneSetup& t)
{
    auto g = OCIO::GroupTransform::Create();
    g->getFormatMetadata().setID(transform_id("curve_" + look_curve_id(look)).c_str());
    g->getFormatMetadata().addChildElement(
        OCIO::METADATA_DESCRIPTION,
        "Scotopic luminance V = Y (1.33/x - 1.68) (Larson, Rushmeier and Piatko 1997, eq. 3) in xyY, shown at "
        "chromaticity (0.25, 0.25) (Thompson et al. 2002), with Reinhard 2002 eq. 3 on V.");
    constexpr float kLogZero = -64.0f;
    auto a = half_domain_lut();
    auto b = half_domain_lut();
    for (unsigned i = 0; i < 65536; ++i) {
        const float v = half_code(i);
        const bool finite = std::isfinite(v);
        const double gx = (finite && v > 0) ? 1.33 / v - 1.68 : 0.0;
        const float lg = gx > 0 ? float(std::log2(gx)) : kLogZero;
        const float ly = (finite && v > 0) ? float(std::log2(double(v))) : (v == INFINITY ? 16.0f : kLogZero);
        a->setValue(i, lg, 0.0f, ly);
        const float id = finite ? v : 0.0f;
        // log2 V below -100 only arises from a log2 0 (-64) term: V = 0, black
        const float f = (std::isnan(v) || v < -100.0f) ? 0.0f : float(tone_curve(t.curve, std::exp2(double(v)), t.white));
        b->setValue(i, id, id, f);
    }
    g->appendTransform(a);
    auto m = OCIO::MatrixTransform::Create();
    const double m44[16] = { 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1 };
    const double off[4] = { kScotopicX, kScotopicY, 0, 0 };
    m->setMatrix(m44);
    m->setOffset(off);
    g->appendTransform(m);
    g->appendTransform(b);
    return g;
}

OCIO::GroupTransformRcPtr make_curve_transform(const LookDef& look)
{
    const ToneSetup t = operator_info(look.params.op).setup(look.params, reference_stats(), reference_calibration());
    if (look.shape == LookShape::NightScotopicCurve)
        return make_night_curve(look, t);
    const bool rgb = look.shape == LookShape::ScaleRgbCurve;
    auto g = OCIO::GroupTransform::Create();
    g->getFormatMetadata().setID(transform_id("curve_" + look_curve_id(look)).c_str());
    g->getFormatMetadata().addChildElement(
        OCIO::METADATA_DESCRIPTION,
        (std::string("Tone curve ") + look_curve_id(look) + " on every half-float code"
         + (rgb ? " of R, G and B." : " of Y (channels x, y identity).")
         + (std::isfinite(t.white) ? " Reinhard 2002 eq. 4, Lwhite " + fmt_num(t.white) : " Reinhard 2002 eq. 3"))
            .c_str());
    auto lut = half_domain_lut();
    for (unsigned i = 0; i < 65536; ++i) {
        const float v = half_code(i);
        // f of the code; NaN codes give 0, +Inf gives white
        const float f = std::isnan(v) ? 0.0f : float(tone_curve(t.curve, double(v), t.white));
        const float id = std::isfinite(v) ? v : 0.0f;
        if (rgb)
            lut->setValue(i, f, f, f);
        else
            lut->setValue(i, id, id, f);
    }
    g->appendTransform(lut);
    return g;
}

static OCIO::TransformRcPtr clamp_negative()
{
    auto r = OCIO::RangeTransform::Create();
    r->setMinInValue(0.0);
    r->setMinOutValue(0.0);
    return r;
}

static OCIO::TransformRcPtr file(const std::string& name)
{
    auto f = OCIO::FileTransform::Create();
    f->setSrc(name.c_str());
    f->setInterpolation(OCIO::INTERP_LINEAR);
    return f;
}

static OCIO::TransformRcPtr look_transform(const LookDef& look)
{
    if (look.shape == LookShape::Exponent) {
        auto e = OCIO::ExponentTransform::Create();
        const double inv = 1.0 / look.params.gamma;
        const double v[4] = { inv, inv, inv, 1.0 };
        e->setValue(v);
        e->setNegativeStyle(OCIO::NEGATIVE_CLAMP);
        return e;
    }
    auto g = OCIO::GroupTransform::Create();
    g->appendTransform(clamp_negative());
    g->appendTransform(file(look_scale_file(look.id)));
    if (look.shape == LookShape::ScaleLuminanceCurve || look.shape == LookShape::NightScotopicCurve) {
        const Mat3 toXYZ = rgb_to_xyz(rec709_chromaticities());
        g->appendTransform(matrix(toXYZ));
        auto ff = OCIO::FixedFunctionTransform::Create(OCIO::FIXED_FUNCTION_XYZ_TO_xyY);
        g->appendTransform(ff);
        g->appendTransform(file(curve_file(look_curve_id(look))));
        auto inv = OCIO::FixedFunctionTransform::Create(OCIO::FIXED_FUNCTION_XYZ_TO_xyY);
        inv->setDirection(OCIO::TRANSFORM_DIR_INVERSE);
        g->appendTransform(inv);
        g->appendTransform(matrix(invert(toXYZ)));
    } else if (look.shape == LookShape::ScaleRgbCurve) {
        g->appendTransform(file(curve_file(look_curve_id(look))));
    }
    return g;
}

static OCIO::ColorSpaceRcPtr colorspace(const char* name, const char* family, const std::string& desc,
                                        OCIO::TransformRcPtr from_ref = nullptr, OCIO::TransformRcPtr to_ref = nullptr)
{
    auto cs = OCIO::ColorSpace::Create();
    cs->setName(name);
    cs->setFamily(family);
    cs->setDescription(desc.c_str());
    cs->setBitDepth(OCIO::BIT_DEPTH_F32);
    if (from_ref)
        cs->setTransform(from_ref, OCIO::COLORSPACE_DIR_FROM_REFERENCE);
    if (to_ref)
        cs->setTransform(to_ref, OCIO::COLORSPACE_DIR_TO_REFERENCE);
    return cs;
}

OCIO::ConfigRcPtr make_config()
{
    auto config = OCIO::Config::CreateRaw()->createEditableCopy();
    config->setMajorVersion(2);
    config->setMinorVersion(1);
    config->setName(config_name().c_str());
    config->setDescription(("ocio-tonemap " + project_version()
                            + ": the classic tone-mapping operators of Jensen's CSE168 lecture (gamma, "
                              "normalisation, Ward 1994, Reinhard et al. 2002) as looks and views. Generated by "
                              "`ocio-tonemap make-config`; do not edit. Image-adaptive scales are GradingPrimary "
                              "dynamic properties set by the ocio-tonemap plugin; without it each look assumes a "
                              "scene of log-average luminance 0.18.")
                               .c_str());
    config->setSearchPath("luts");
    config->clearColorSpaces();
    config->clearDisplays();
    config->clearLooks();
    config->clearViewTransforms();
    config->setInactiveColorSpaces("");

    using namespace names;
    // Colour spaces
    auto lin = colorspace(kSceneLinear, "Scene-linear",
                          "Scene-linear Rec.709 primaries, D65 white (ITU-R BT.709); the reference space and "
                          "the process space of every look. Alias 'Linear' is what OpenImageIO tags EXRs with.");
    lin->addAlias("Linear");
    lin->addAlias("lin_rec709");
    config->addColorSpace(lin);
    config->addColorSpace(colorspace(kACEScg, "Scene-linear",
                                     "Scene-linear ACES AP1 primaries (ACEScg, S-2014-004), converted to the "
                                     "Rec.709 reference with a Bradford D60->D65 adaptation.",
                                     nullptr, matrix(rgb_to_rgb(acescg_chromaticities(), rec709_chromaticities()))));
    config->addColorSpace(colorspace(kACES2065, "Scene-linear",
                                     "ACES2065-1: scene-linear ACES AP0 primaries (SMPTE ST 2065-1), converted to "
                                     "the Rec.709 reference with a Bradford D60->D65 adaptation. The "
                                     "aces_interchange role.",
                                     nullptr, matrix(rgb_to_rgb(ap0_chromaticities(), rec709_chromaticities()))));
    config->addColorSpace(colorspace(kXYZ, "Scene-linear",
                                     "CIE 1931 XYZ with a D65 white (Y = luminance of Linear Rec.709). The "
                                     "cie_xyz_d65_interchange role.",
                                     nullptr, matrix(invert(rgb_to_xyz(rec709_chromaticities())))));
    {
        // log2 with 0.18 at 0.5 and 16 stops over [0, 1]
        auto log = OCIO::LogAffineTransform::Create();
        log->setBase(2.0);
        const double slope[3] = { 1.0 / 16.0, 1.0 / 16.0, 1.0 / 16.0 };
        const double off = 0.5 - std::log2(0.18) / 16.0;
        const double offset[3] = { off, off, off };
        log->setLogSideSlopeValue(slope);
        log->setLogSideOffsetValue(offset);
        config->addColorSpace(colorspace(kLog, "Log", "Pure log2 encoding of Linear Rec.709: 0.18 at 0.5, 16 stops "
                                                      "over [0, 1] (for compositing_log and color_timing roles).",
                                         log));
    }
    {
        auto raw = colorspace(kRaw, "Utility", "Raw data: no colour processing (normals, masks, ids).");
        raw->setIsData(true);
        config->addColorSpace(raw);
    }
    config->addColorSpace(colorspace(kDisplayLinear, "Display",
                                     "Display-linear Rec.709 with no encoding: the tone-mapped values as the "
                                     "display receives them. For the gamma-correction looks, which encode "
                                     "themselves.",
                                     OCIO::MatrixTransform::Create()));
    {
        auto srgb = OCIO::ExponentWithLinearTransform::Create();
        const double g[4] = { 2.4, 2.4, 2.4, 1.0 }, o[4] = { 0.055, 0.055, 0.055, 0.0 };
        srgb->setGamma(g);
        srgb->setOffset(o);
        srgb->setDirection(OCIO::TRANSFORM_DIR_INVERSE);
        auto cs = colorspace(kSRGBDisplay, "Display",
                             "sRGB display encoding (IEC 61966-2-1 piecewise curve, gamma 2.4 with linear toe) "
                             "of display-linear Rec.709. Alias 'sRGB' is the name Blender's sequencer asks for.",
                             srgb);
        cs->addAlias("sRGB");
        config->addColorSpace(cs);
    }
    for (auto [name, gamma] : { std::pair<const char*, double>{ kGamma22Display, 2.2 }, { kGamma18Display, 1.8 } }) {
        auto e = OCIO::ExponentTransform::Create();
        const double v[4] = { gamma, gamma, gamma, 1.0 };
        e->setValue(v);
        e->setNegativeStyle(OCIO::NEGATIVE_CLAMP);
        e->setDirection(OCIO::TRANSFORM_DIR_INVERSE);
        config->addColorSpace(colorspace(name, "Display",
                                         "Pure power-law display encoding V = L^(1/" + fmt_num(gamma)
                                             + ") of display-linear Rec.709 (the lecture's 'g is often 1.7-2.2' "
                                               "is a display choice).",
                                         e));
    }

    // Roles (what ociocheck and Blender 3.4 look for)
    const std::pair<const char*, const char*> roles[] = {
        { OCIO::ROLE_SCENE_LINEAR, kSceneLinear }, { OCIO::ROLE_REFERENCE, kSceneLinear },
        { OCIO::ROLE_RENDERING, kSceneLinear },    { OCIO::ROLE_DEFAULT, kSceneLinear },
        { "default_float", kSceneLinear },         { OCIO::ROLE_DATA, kRaw },
        { OCIO::ROLE_COLOR_PICKING, kSRGBDisplay }, { OCIO::ROLE_TEXTURE_PAINT, kSRGBDisplay },
        { "default_byte", kSRGBDisplay },          { "default_sequencer", kSRGBDisplay },
        { OCIO::ROLE_MATTE_PAINT, kSRGBDisplay },  { OCIO::ROLE_COMPOSITING_LOG, kLog },
        { OCIO::ROLE_COLOR_TIMING, kLog },         { "aces_interchange", kACES2065 },
        { "cie_xyz_d65_interchange", kXYZ },
    };
    for (const auto& [role, cs] : roles)
        config->setRole(role, cs);

    // Looks
    const std::vector<LookDef> looks = all_looks();
    for (const LookDef& l : looks) {
        auto look = OCIO::Look::Create();
        look->setName(l.name.c_str());
        look->setProcessSpace(kSceneLinear);
        look->setDescription(l.description.c_str());
        look->setTransform(look_transform(l));
        config->addLook(look);
    }

    // Displays and views: every look is a view. Tone-mapping looks go under the encoded
    // displays; gamma-correction looks encode themselves, so they go under Raw's Display Linear.
    for (const char* disp : { "sRGB", "Gamma 2.2", "Gamma 1.8" }) {
        const char* cs = std::string(disp) == "sRGB" ? kSRGBDisplay
                         : std::string(disp) == "Gamma 2.2" ? kGamma22Display : kGamma18Display;
        config->addDisplayView(disp, kUntonemappedView, cs, "");
        for (const LookDef& l : looks)
            if (l.shape != LookShape::Exponent)
                config->addDisplayView(disp, l.name.c_str(), cs, l.name.c_str());
    }
    config->addDisplayView("Raw", "Raw", kRaw, "");
    config->addDisplayView("Raw", "Display Linear", kDisplayLinear, "");
    for (const LookDef& l : looks)
        if (l.shape == LookShape::Exponent)
            config->addDisplayView("Raw", l.name.c_str(), kDisplayLinear, l.name.c_str());

    // File rules: everything is scene-linear unless a host says otherwise
    auto rules = OCIO::FileRules::Create();
    rules->setDefaultRuleColorSpace(OCIO::ROLE_DEFAULT);
    config->setFileRules(rules);
    return config;
}

static void write_text(const fs::path& p, const std::string& s)
{
    std::ofstream f(p, std::ios::binary);
    f << s;
    if (!f)
        throw Error(p.string() + ": cannot write");
}

void write_config(const std::string& dir)
{
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "luts", ec);
    if (ec)
        throw Error(dir + ": cannot create the config folder (" + ec.message() + ")");
    auto config = make_config();
    auto raw = OCIO::Config::CreateRaw();
    std::map<std::string, OCIO::GroupTransformRcPtr> files;
    for (const LookDef& l : all_looks()) {
        if (l.shape == LookShape::Exponent)
            continue;
        files[look_scale_file(l.id)] = make_scale_transform(l);
        const std::string curve = curve_file(look_curve_id(l));
        if (l.shape != LookShape::Scale && !files.count(curve))
            files[curve] = make_curve_transform(l);
    }
    for (const auto& [name, g] : files) {
        std::ostringstream os;
        g->write(raw, "Color Transform Format", os);
        write_text(fs::path(dir) / "luts" / name, os.str());
    }
    std::ostringstream os;
    config->setWorkingDir(dir.c_str());
    config->validate();
    config->serialize(os);
    write_text(fs::path(dir) / "config.ocio", os.str());
}

}  // namespace otm
