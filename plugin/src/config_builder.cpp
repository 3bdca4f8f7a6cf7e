#include "config_builder.h"

#include "grades.h"

#include "naming.h"
#include "core/color.h"
#include "core/image.h"
#include "operators/registry.h"
#include "fs/output_file.h"
#include "util/format.h"

#include <Imath/half.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace otm {

double look_default_exposure(const LookDef& look)
{
    for (const PackStep& s : look.package().steps)
        if (s.kind == PackStep::Kind::DynamicScale)
            return s.value;
    return 0.0;
}

static OCIO::MatrixTransformRcPtr matrix(const Mat3& m, const Vec3& offset = { 0, 0, 0 })
{
    const double m44[16] = { m[0], m[1], m[2], 0, m[3], m[4], m[5], 0, m[6], m[7], m[8], 0, 0, 0, 0, 1 };
    const double off[4] = { offset[0], offset[1], offset[2], 0 };
    auto t = OCIO::MatrixTransform::Create();
    t->setMatrix(m44);
    t->setOffset(off);
    return t;
}

// The value of half code i
static float half_code(unsigned i)
{
    half h;
    h.setBits(uint16_t(i));
    return float(h);
}

// A half-domain LUT1D: one entry per half-float code (65536), exact at every half value
static OCIO::TransformRcPtr half_domain_lut(const PackStep& s)
{
    auto lut = OCIO::Lut1DTransform::Create();
    lut->setInputHalfDomain(true);
    lut->setLength(65536);
    float o[3];
    for (unsigned i = 0; i < 65536; ++i) {
        s.lut(half_code(i), o);
        lut->setValue(i, o[0], o[1], o[2]);
    }
    return lut;
}

// A log2 shaper over [2^-24, 2^16] and an n-entry LUT1D of the same channel functions
static OCIO::TransformRcPtr shaper_lut(const PackStep& s, int n)
{
    const double lo = -24, hi = 16;
    auto g = OCIO::GroupTransform::Create();
    auto log = OCIO::LogAffineTransform::Create();
    log->setBase(2);
    const double s3[3] = { 1 / (hi - lo), 1 / (hi - lo), 1 / (hi - lo) };
    const double o3[3] = { -lo / (hi - lo), -lo / (hi - lo), -lo / (hi - lo) };
    log->setLogSideSlopeValue(s3);
    log->setLogSideOffsetValue(o3);
    g->appendTransform(log);
    auto lut = OCIO::Lut1DTransform::Create();
    lut->setLength(unsigned(n));
    float o[3];
    for (int k = 0; k < n; ++k) {
        s.lut(float(std::exp2(lo + (hi - lo) * k / double(n - 1))), o);
        lut->setValue(unsigned(k), o[0], o[1], o[2]);
    }
    g->appendTransform(lut);
    return g;
}

static OCIO::TransformRcPtr grading_primary(double stops)
{
    auto gp = OCIO::GradingPrimaryTransform::Create(OCIO::GRADING_LIN);
    OCIO::GradingPrimary v(OCIO::GRADING_LIN);
    v.m_exposure.m_master = stops;
    gp->setValue(v);
    gp->makeDynamic();
    return gp;
}

static std::string step_file(const PackStep& s)
{
    return s.kind == PackStep::Kind::DynamicScale ? look_dynamic_file(s.id) : curve_file(s.id);
}

// One step as its OCIO transform, inline (file-backed steps as the file's content)
static OCIO::TransformRcPtr step_transform(const PackStep& s, const Packaging& pk)
{
    using K = PackStep::Kind;
    switch (s.kind) {
    case K::ClampNegative: {
        auto r = OCIO::RangeTransform::Create();
        r->setMinInValue(0.0);
        r->setMinOutValue(0.0);
        return r;
    }
    case K::Exponent: {
        auto e = OCIO::ExponentTransform::Create();
        const double v[4] = { s.value, s.value, s.value, 1.0 };
        e->setValue(v);
        e->setNegativeStyle(OCIO::NEGATIVE_CLAMP);
        return e;
    }
    case K::DynamicScale: return grading_primary(pk.exposure.value_or(s.value));
    case K::Matrix: return matrix(s.matrix, s.offset);
    case K::ToxyY: return OCIO::FixedFunctionTransform::Create(OCIO::FIXED_FUNCTION_XYZ_TO_xyY);
    case K::FromxyY: {
        auto inv = OCIO::FixedFunctionTransform::Create(OCIO::FIXED_FUNCTION_XYZ_TO_xyY);
        inv->setDirection(OCIO::TRANSFORM_DIR_INVERSE);
        return inv;
    }
    case K::HalfLut:
        return pk.lut == LutMethod::Shaper && s.linear_domain ? shaper_lut(s, pk.shaper_size) : half_domain_lut(s);
    case K::DynamicCurve: break;  // needs its look: look_transform
    }
    throw Error("internal: unknown packaging step");
}

// The file-backed step as the CTF it is written to, with its id and description
static OCIO::GroupTransformRcPtr step_file_transform(const PackStep& s, const LookDef& look)
{
    auto g = OCIO::GroupTransform::Create();
    const std::string base = step_file(s);
    g->getFormatMetadata().setID(transform_id(base.substr(0, base.size() - 4)).c_str());
    const bool dyn = s.kind == PackStep::Kind::DynamicScale;
    const std::string desc = dyn ? "The ocio-tonemap plugin's exposure of look '" + look.name
                                       + "', before the look's grade ($OTM_GRADES): 0 unless the plugin sets it "
                                         "(to its measurement minus the grade's)."
                                 : s.description;
    g->getFormatMetadata().addChildElement(OCIO::METADATA_DESCRIPTION, desc.c_str());
    Packaging zero;
    zero.exposure = 0.0;
    g->appendTransform(step_transform(s, dyn ? zero : Packaging{}));
    return g;
}

static bool file_backed(const PackStep& s)
{
    return s.kind == PackStep::Kind::DynamicScale || s.kind == PackStep::Kind::HalfLut;
}

// A look's per-image curve for reference_stats(): the neutral curve grade
static OCIO::GroupTransformRcPtr neutral_curve(const LookDef& l)
{
    return curve_grade_transform(
        l, look_setup(l, {}), kCurveGradeNodes,
        "Neutral curve of look '" + l.name + "' over log2 of the scaled luminance: the look's curve for a scene of "
            "log-average 0.18 (maximum 1) that nobody measured. Read through $" + kGradesVar
            + " (default: this folder); `ocio-tonemap analyze IN --write-grades DIR` writes an image's curve.");
}

OCIO::TransformRcPtr look_transform(const LookDef& look, const Packaging& pk)
{
    const LookPackage p = look.package();
    if (p.steps.size() == 1 && !file_backed(p.steps[0]))
        return step_transform(p.steps[0], pk);
    auto g = OCIO::GroupTransform::Create();
    for (const PackStep& s : p.steps) {
        if (pk.files && s.kind == PackStep::Kind::DynamicScale) {
            // The plugin's dynamic exposure at 0, then the look's grade (a static scale, read
            // through the context variable; grades.h). In this order a plugin that
            // darkens a huge value (dynamic = measured - grade < 0) does so before the grade
            // multiplies it, so float never overflows where the product would not.
            auto d = OCIO::FileTransform::Create();  // a CTF: YAML cannot hold a dynamic GradingPrimary
            d->setSrc(step_file(s).c_str());
            g->appendTransform(d);
            auto f = OCIO::FileTransform::Create();
            f->setSrc((std::string("$") + kGradesVar + "/" + look_scale_file(s.id)).c_str());
            g->appendTransform(f);
        } else if (s.kind == PackStep::Kind::DynamicCurve) {
            if (pk.files) {
                auto f = OCIO::FileTransform::Create();
                f->setSrc((std::string("$") + kGradesVar + "/" + curve_grade_file(look)).c_str());
                f->setInterpolation(OCIO::INTERP_LINEAR);
                g->appendTransform(f);
            } else {
                g->appendTransform(neutral_curve(look));
            }
        } else if (pk.files && file_backed(s)) {
            auto f = OCIO::FileTransform::Create();
            f->setSrc(step_file(s).c_str());
            f->setInterpolation(OCIO::INTERP_LINEAR);
            g->appendTransform(f);
        } else {
            g->appendTransform(step_transform(s, pk));
        }
    }
    return g;
}

std::string look_tag(const LookDef& look)
{
    nlohmann::json params;
    look.op().params_to_json(look.params, params);
    nlohmann::json j = { { "operator", look.op().name() }, { "id", look.id }, { "params", params } };
    return std::string(kLookTagPrefix) + j.dump();
}

std::vector<std::string> tagged_looks(const OCIO::ConstConfigRcPtr& config)
{
    std::vector<std::string> names;
    for (int i = 0; i < config->getNumLooks(); ++i) {
        const char* name = config->getLookNameByIndex(i);
        if (std::string(config->getLook(name)->getDescription()).find(kLookTagPrefix) != std::string::npos)
            names.push_back(name);
    }
    return names;
}

LookDef recognise_look(const OCIO::ConstConfigRcPtr& config, const std::string& name)
{
    auto unknown = [&](const std::string& why) {
        const std::string names = quoted_list(tagged_looks(config));
        return Error("--look: " + why + "; expected one of " + (names.empty() ? std::string("(none)") : names));
    };
    auto look = config->getLook(name.c_str());
    if (!look && tagged_looks(config).empty())
        throw Error("--config: " + std::string(config->getName()) + " has no look '" + name
                    + "' (is it an ocio-tonemap config?)");
    if (!look)
        throw unknown("unknown look '" + name + "'");
    const std::string desc = look->getDescription();
    const size_t at = desc.rfind(kLookTagPrefix);
    if (at == std::string::npos)
        throw unknown("look '" + name + "' is not an ocio-tonemap look (its description has no '"
                      + std::string(kLookTagPrefix) + "' line)");
    const std::string text = desc.substr(at + std::strlen(kLookTagPrefix));
    const nlohmann::json j = nlohmann::json::parse(text.substr(0, text.find('\n')), nullptr, false);
    const Operator* op = j.is_object() && j.contains("operator") && j["operator"].is_string()
                             ? find_operator(j["operator"].get<std::string>())
                             : nullptr;
    if (!op)
        throw unknown("look '" + name + "' has a tag this version cannot read: " + text.substr(0, 80));
    LookDef l;
    l.name = name;
    l.id = j.value("id", name);
    l.description = desc.substr(0, at);
    l.params.op = op->name();
    if (j.contains("params") && j["params"].is_object())
        op->params_from_json(j["params"], l.params);
    l.display_encoded = !l.adaptive();
    return l;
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
    // The operators with a look, as the registry lists them, so that a new one is named without
    // an edit here
    std::string names;
    const std::vector<LookDef>& all = all_looks();
    for (const Operator* op : operators())
        if (std::any_of(all.begin(), all.end(), [&](const LookDef& l) { return l.params.op == op->name(); }))
            names += (names.empty() ? "" : ", ") + op->name();
    config->setDescription(("ocio-tonemap " + project_version()
                            + ": the classic tone-mapping operators of Jensen's CSE168 lecture (" + names
                            + ") as looks and views. Generated by "
                              "`ocio-tonemap make-config`; do not edit. Image-adaptive scales and curves are grade files read "
                              "through the context variable OTM_GRADES (a folder; default: the neutral grades in "
                              "grades/, which assume a scene of log-average luminance 0.18): `ocio-tonemap analyze "
                              "IN --write-grades DIR` writes an image's grades, OTM_GRADES=DIR applies them in any "
                              "host. Before each grade comes a GradingPrimary dynamic exposure at 0, through which the "
                              "ocio-tonemap plugin replaces the grade with its own measurement. The first view of each display is '"
                              + std::string(names::kLandingView)
                              + "', a tone-mapped view, because hosts open the first view: Reinhard's curve "
                                "keeps every highlight below display white whatever the exposure.")
                               .c_str());
    // luts/ for the curves; the config folder for the default $OTM_GRADES (grades/)
    config->setSearchPath("luts:.");
    config->addEnvironmentVar(kGradesVar, kNeutralGradesDir);
    // Declared so that OTM_GRADES=/shows/x/grades/${SHOT} resolves: with an environment section
    // OCIO loads only the variables it declares
    config->addEnvironmentVar(kShotVar, "");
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
    // Aliases "Linear ACEScg", "Linear ACES", "XYZ" and (on Raw) "Non-Color": the names Blender's
    // own config gives these spaces, which .blend files saved with it ask for
    {
        auto cs = colorspace(kACEScg, "Scene-linear",
                             "Scene-linear ACES AP1 primaries (ACEScg, S-2014-004), converted to the Rec.709 "
                             "reference with a Bradford D60->D65 adaptation. Alias 'Linear ACEScg' is Blender's "
                             "name. OCIO hosts tag EXRs 'Linear' whatever their chromaticities: set an ACEScg "
                             "file's colour space to this one there.",
                             nullptr, matrix(rgb_to_rgb(acescg_chromaticities(), rec709_chromaticities())));
        cs->addAlias("Linear ACEScg");
        config->addColorSpace(cs);
    }
    {
        auto cs = colorspace(kACES2065, "Scene-linear",
                             "ACES2065-1: scene-linear ACES AP0 primaries (SMPTE ST 2065-1), converted to the "
                             "Rec.709 reference with a Bradford D60->D65 adaptation. The aces_interchange role. "
                             "Alias 'Linear ACES' is Blender's name.",
                             nullptr, matrix(rgb_to_rgb(ap0_chromaticities(), rec709_chromaticities())));
        cs->addAlias("Linear ACES");
        config->addColorSpace(cs);
    }
    {
        auto cs = colorspace(kXYZ, "Scene-linear",
                             "CIE 1931 XYZ with a D65 white (Y = luminance of Linear Rec.709). The "
                             "cie_xyz_d65_interchange role. Alias 'XYZ' is Blender's name.",
                             nullptr, matrix(invert(rgb_to_xyz(rec709_chromaticities()))));
        cs->addAlias("XYZ");
        config->addColorSpace(cs);
    }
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
        auto raw = colorspace(kRaw, "Utility",
                              "Raw data: no colour processing (normals, masks, ids). Alias 'Non-Color' is the "
                              "name Blender gives data textures.");
        raw->setIsData(true);
        raw->addAlias("Non-Color");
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
        const std::string grades =
            !l.adaptive()        ? std::string()
            : has_curve_grade(l) ? std::string(" Hosts without the plugin read the scale from $") + kGradesVar + "/"
                                       + look_scale_file(l.id) + " and the curve from $" + kGradesVar + "/"
                                       + curve_grade_file(l) + " (`ocio-tonemap analyze IN --write-grades DIR` writes both)."
                                 : std::string(" Hosts without the plugin read the scale from $") + kGradesVar + "/"
                                       + look_scale_file(l.id) + " (`ocio-tonemap analyze IN --write-grades DIR` writes it).";
        look->setDescription((l.description + grades + "\n" + look_tag(l)).c_str());
        look->setTransform(look_transform(l));
        config->addLook(look);
    }

    if (std::none_of(looks.begin(), looks.end(), [](const LookDef& l) { return l.name == names::kLandingView; }))
        throw Error(std::string("internal: the landing view '") + kLandingView + "' is not a look");
    // Displays and views: every look is a view. Tone-mapping looks go under the encoded
    // displays; gamma-correction looks encode themselves, so they go under Raw's Display Linear.
    for (const char* disp : { "sRGB", "Gamma 2.2", "Gamma 1.8" }) {
        const char* cs = std::string(disp) == "sRGB" ? kSRGBDisplay
                         : std::string(disp) == "Gamma 2.2" ? kGamma22Display : kGamma18Display;
        // The landing view first (hosts open the first view of the first display), then the other
        // looks, then the un-tone-mapped view
        config->addDisplayView(disp, kLandingView, cs, kLandingView);
        for (const LookDef& l : looks)
            if (!l.display_encoded && l.name != kLandingView)
                config->addDisplayView(disp, l.name.c_str(), cs, l.name.c_str());
        config->addDisplayView(disp, kUntonemappedView, cs, "");
    }
    config->addDisplayView("Raw", "Raw", kRaw, "");
    config->addDisplayView("Raw", "Display Linear", kDisplayLinear, "");
    for (const LookDef& l : looks)
        if (l.display_encoded)
            config->addDisplayView("Raw", l.name.c_str(), kDisplayLinear, l.name.c_str());

    // File rules: everything is scene-linear unless a host says otherwise
    auto rules = OCIO::FileRules::Create();
    rules->setDefaultRuleColorSpace(OCIO::ROLE_DEFAULT);
    config->setFileRules(rules);
    return config;
}

std::map<std::string, std::string> config_files()
{
    auto raw = OCIO::Config::CreateRaw();
    std::map<std::string, OCIO::GroupTransformRcPtr> files;
    std::map<std::string, OCIO::GroupTransformRcPtr> grades;
    for (const LookDef& l : all_looks())
        for (const PackStep& s : l.package().steps) {
            if (s.kind == PackStep::Kind::DynamicScale) {
                files[step_file(s)] = step_file_transform(s, l);
                grades[grade_file(l)] = grade_transform(
                    l, s.value,
                    "Neutral grade of look '" + l.name + "': scale 2^" + fmt_num(s.value)
                        + ", the look's scale for a scene of log-average 0.18 (maximum 1) that nobody measured. "
                          "Read through $" + kGradesVar + " (default: this folder); `ocio-tonemap analyze IN "
                          "--write-grades DIR` writes an image's grades.");
            } else if (s.kind == PackStep::Kind::DynamicCurve) {
                grades[curve_grade_file(l)] = neutral_curve(l);
            } else if (file_backed(s) && !files.count(step_file(s)))
                files[step_file(s)] = step_file_transform(s, l);
        }
    std::map<std::string, std::string> out;
    for (const auto& [name, g] : files) {
        std::ostringstream os;
        g->write(raw, "Color Transform Format", os);
        out["luts/" + name] = os.str();
    }
    for (const auto& [name, g] : grades)
        out[std::string(kNeutralGradesDir) + "/" + name] = grade_clf_text(g);
    return out;
}

OCIO::ConfigRcPtr blender_named(const OCIO::ConstConfigRcPtr& base)
{
    return blender_named(base, blender_names(), names::kRaw, blender_config_name());
}

OCIO::ConfigRcPtr blender_named(const OCIO::ConstConfigRcPtr& base,
                                const std::vector<std::pair<std::string, std::string>>& renames,
                                const std::string& data_space, const std::string& name)
{
    auto config = base->createEditableCopy();
    config->setDefaultViewTransformName(base->getDefaultViewTransformName());  // OCIO 2.1.2's copy drops it
    config->setName(name.c_str());
    std::string list;
    for (const auto& [from, to] : renames)
        list += (list.empty() ? "" : ", ") + to + " (" + from + ")";
    config->setDescription(("Blender's colour-space names: " + list + ", and " + kBlenderData + " beside "
                            + data_space + "; the former names are aliases. Otherwise " + base->getName() + ": "
                            + base->getDescription())
                               .c_str());
    auto renamed = [&](const std::string& n) {
        for (const auto& [from, to] : renames)
            if (n == from)
                return to;
        return n;
    };
    // 1. Every colour space in order, renamed where Blender has a name for it (ours becomes an
    //    alias); Non-Color, a data space of its own, after the data space (unless the base has a
    //    colour space of that name: an alias does not count)
    const OCIO::ConstColorSpaceRcPtr nc = base->getColorSpace(kBlenderData);
    const bool has_own_space = nc && std::string(nc->getName()) == kBlenderData;
    std::vector<OCIO::ColorSpaceRcPtr> spaces;
    for (int i = 0; i < base->getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL); ++i) {
        const char* n = base->getColorSpaceNameByIndex(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL, i);
        auto cs = base->getColorSpace(n)->createEditableCopy();
        const std::string to = renamed(n);
        if (to != n) {
            cs->removeAlias(to.c_str());
            cs->setName(to.c_str());
            cs->addAlias(n);
            cs->setDescription((std::string(cs->getDescription()) + " Here named as Blender names it; '" + n
                                + "' is an alias.").c_str());
        }
        if (n == data_space)
            cs->removeAlias(kBlenderData);
        spaces.push_back(cs);
        if (n == data_space && !has_own_space) {
            auto data = cs->createEditableCopy();
            data->setName(kBlenderData);
            data->clearAliases();
            data->setDescription("Non-color data (normals, masks, ids): no colour processing, as Raw; the name "
                                 "Blender gives data textures, and the data role.");
            spaces.push_back(data);
        }
    }
    config->clearColorSpaces();
    for (const auto& cs : spaces)
        config->addColorSpace(cs);
    // 2. Roles (data: Blender's Non-Color), looks' process spaces and views by the new names
    for (int i = 0; i < base->getNumRoles(); ++i) {
        const std::string role = base->getRoleName(i);
        config->setRole(role.c_str(), role == OCIO::ROLE_DATA ? kBlenderData : renamed(base->getRoleColorSpace(i)).c_str());
    }
    for (int i = 0; i < base->getNumLooks(); ++i) {
        auto look = base->getLook(base->getLookNameByIndex(i))->createEditableCopy();
        look->setProcessSpace(renamed(look->getProcessSpace()).c_str());
        config->addLook(look);
    }
    for (int d = 0; d < base->getNumDisplays(); ++d) {
        const std::string disp = base->getDisplay(d);
        for (int v = 0; v < base->getNumViews(disp.c_str()); ++v) {
            const std::string view = base->getView(disp.c_str(), v);
            const std::string space = base->getDisplayViewColorSpaceName(disp.c_str(), view.c_str());
            if (renamed(space) == space)
                continue;  // unchanged (and a shared view stays shared)
            config->addDisplayView(disp.c_str(), view.c_str(), base->getDisplayViewTransformName(disp.c_str(), view.c_str()),
                                   renamed(base->getDisplayViewColorSpaceName(disp.c_str(), view.c_str())).c_str(),
                                   base->getDisplayViewLooks(disp.c_str(), view.c_str()),
                                   base->getDisplayViewRule(disp.c_str(), view.c_str()),
                                   base->getDisplayViewDescription(disp.c_str(), view.c_str()));
        }
    }
    return config;
}

void write_config(const std::string& dir)
{
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "luts", ec);
    if (ec)
        throw Error(dir + ": cannot create the config folder (" + ec.message() + ")");
    auto config = make_config();
    // The config and its LUTs through the guarded writer, committed together
    OutputTransaction tx;
    fs::create_directories(fs::path(dir) / kNeutralGradesDir, ec);
    if (ec)
        throw Error(dir + ": cannot create the grades folder (" + ec.message() + ")");
    for (const auto& [rel, text] : config_files())
        tx.add((fs::path(dir) / rel).string()).write(text);
    std::ostringstream os;
    config->setWorkingDir(dir.c_str());
    config->validate();
    config->serialize(os);
    tx.add((fs::path(dir) / "config.ocio").string()).write(os.str());
    auto blender = blender_named(config);
    blender->setWorkingDir(dir.c_str());
    blender->validate();
    std::ostringstream ob;
    blender->serialize(ob);
    tx.add((fs::path(dir) / blender_config_file()).string()).write(ob.str());
    tx.commit();
}

}  // namespace otm
