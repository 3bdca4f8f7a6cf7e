#include "merge.h"

#include "core/color.h"
#include "core/encoding.h"
#include "config_builder.h"
#include "grades.h"
#include "core/image.h"
#include "naming.h"
#include "operators/registry.h"
#include "fs/output_file.h"
#include "util/format.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace otm {

namespace {

// Two colour spaces are the same when they agree on these test colours to this relative error:
// the base's ACES2065-1 -> Linear Rec.709 (sRGB) of the ACES configs and ours are the same
// 15-digit Bradford matrix; 1e-5 allows other configs' rounding of it (single-precision
// matrices: about 1e-7) and refuses any other primaries or white (differences of 1e-3 and more).
constexpr double kSameSpaceTolerance = 1e-5;

OCIO::MatrixTransformRcPtr matrix_transform(const Mat3& m)
{
    const double m44[16] = { m[0], m[1], m[2], 0, m[3], m[4], m[5], 0, m[6], m[7], m[8], 0, 0, 0, 0, 1 };
    auto t = OCIO::MatrixTransform::Create();
    t->setMatrix(m44);
    return t;
}

// Whether a processor is linear: after optimisation, matrices only (no curve, no LUT, no range)
bool is_matrix_only(const OCIO::ConstProcessorRcPtr& p)
{
    auto g = p->getOptimizedProcessor(OCIO::OPTIMIZATION_DEFAULT)->createGroupTransform();
    for (int i = 0; i < g->getNumTransforms(); ++i)
        if (!OCIO::DynamicPtrCast<const OCIO::MatrixTransform>(g->getTransform(i)))
            return false;
    return true;
}

// The CPU processor `from` -> `to` of `config`; null where OCIO cannot build it
OCIO::ConstCPUProcessorRcPtr cpu_between(const OCIO::ConstConfigRcPtr& config, const std::string& from,
                                         const std::string& to)
{
    try {
        return config->getProcessor(from.c_str(), to.c_str())->getDefaultCPUProcessor();
    } catch (const OCIO::Exception&) {
        return nullptr;
    }
}

// Whether converting `from` -> `to` in `config` is the matrix `m` (on a few colours, scaled over
// 12 stops, so a curve that meets the matrix at one level does not pass)
bool converts_as(const OCIO::ConstConfigRcPtr& config, const std::string& from, const std::string& to, const Mat3& m)
{
    const OCIO::ConstCPUProcessorRcPtr cpu = cpu_between(config, from, to);
    if (!cpu)
        return false;
    const Vec3 tests[] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 0.18, 0.18, 0.18 }, { 0.02, 0.5, 3 } };
    for (const Vec3& t : tests)
        for (double k : { 1.0 / 64, 1.0, 64.0 }) {
            const Vec3 v = { t[0] * k, t[1] * k, t[2] * k };
            const Vec3 want = apply(m, v);
            float rgb[3] = { float(v[0]), float(v[1]), float(v[2]) };
            cpu->applyRGB(rgb);
            const double scale = std::max({ 1.0, std::abs(want[0]), std::abs(want[1]), std::abs(want[2]) }) * k;
            for (int c = 0; c < 3; ++c)
                if (!(std::abs(rgb[c] - want[c]) <= kSameSpaceTolerance * scale))
                    return false;
        }
    return true;
}

std::vector<std::string> color_space_names(const OCIO::ConstConfigRcPtr& c, OCIO::SearchReferenceSpaceType ref)
{
    std::vector<std::string> v;
    for (int i = 0; i < c->getNumColorSpaces(ref, OCIO::COLORSPACE_ALL); ++i)
        v.push_back(c->getColorSpaceNameByIndex(ref, OCIO::COLORSPACE_ALL, i));
    return v;
}

// All views of a display, display-defined then shared (active_views ignored)
std::vector<std::string> all_views(const OCIO::ConstConfigRcPtr& c, const char* display)
{
    std::vector<std::string> v;
    for (auto type : { OCIO::VIEW_DISPLAY_DEFINED, OCIO::VIEW_SHARED })
        for (int i = 0; i < c->getNumViews(type, display); ++i)
            v.push_back(c->getView(type, display, i));
    return v;
}

// A name of ours, or with --rename the first of "name 2", "name 3", ... that is free
std::string free_name(const std::string& name, const std::function<bool(const std::string&)>& taken, bool rename,
                      const std::string& base_name, const std::string& what)
{
    if (!taken(name))
        return name;
    if (!rename)
        throw Error("--base: " + base_name + " already has " + what + " '" + name
                    + "'; use --rename to add ours as '" + name + " 2'");
    for (int k = 2;; ++k)
        if (!taken(name + " " + std::to_string(k)))
            return name + " " + std::to_string(k);
}

// The context variables a config's text uses ($NAME, ${NAME})
std::set<std::string> variables_used(const std::string& text)
{
    std::set<std::string> v;
    static const std::regex re(R"(\$\{?([A-Za-z_][A-Za-z0-9_]*))");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
        v.insert((*it)[1].str());
    return v;
}

// The file paths a config reads: its search path and every FileTransform's src
void collect_paths(const OCIO::ConstTransformRcPtr& t, std::vector<std::string>& out)
{
    if (!t)
        return;
    if (auto f = OCIO::DynamicPtrCast<const OCIO::FileTransform>(t))
        out.push_back(f->getSrc());
    else if (auto g = OCIO::DynamicPtrCast<const OCIO::GroupTransform>(t))
        for (int i = 0; i < g->getNumTransforms(); ++i)
            collect_paths(g->getTransform(i), out);
}

std::set<std::string> variables_in_paths(const OCIO::ConstConfigRcPtr& c)
{
    std::vector<std::string> paths;
    for (int i = 0; i < c->getNumSearchPaths(); ++i)
        paths.push_back(c->getSearchPath(i));
    for (const std::string& n : color_space_names(c, OCIO::SEARCH_REFERENCE_SPACE_ALL))
        for (auto dir : { OCIO::COLORSPACE_DIR_TO_REFERENCE, OCIO::COLORSPACE_DIR_FROM_REFERENCE })
            collect_paths(c->getColorSpace(n.c_str())->getTransform(dir), paths);
    for (int i = 0; i < c->getNumLooks(); ++i) {
        auto l = c->getLook(c->getLookNameByIndex(i));
        collect_paths(l->getTransform(), paths);
        collect_paths(l->getInverseTransform(), paths);
    }
    for (int i = 0; i < c->getNumViewTransforms(); ++i)
        for (auto dir : { OCIO::VIEWTRANSFORM_DIR_TO_REFERENCE, OCIO::VIEWTRANSFORM_DIR_FROM_REFERENCE })
            collect_paths(c->getViewTransform(c->getViewTransformNameByIndex(i))->getTransform(dir), paths);
    for (int i = 0; i < c->getNumNamedTransforms(OCIO::NAMEDTRANSFORM_ALL); ++i) {
        auto nt = c->getNamedTransform(c->getNamedTransformNameByIndex(OCIO::NAMEDTRANSFORM_ALL, i));
        for (auto dir : { OCIO::TRANSFORM_DIR_FORWARD, OCIO::TRANSFORM_DIR_INVERSE })
            collect_paths(nt->getTransform(dir), paths);
    }
    std::set<std::string> v;
    for (const std::string& p : paths)
        for (const std::string& x : variables_used(p))
            v.insert(x);
    return v;
}

bool declares(const OCIO::ConstConfigRcPtr& c, const std::string& var)
{
    for (int i = 0; i < c->getNumEnvironmentVars(); ++i)
        if (var == c->getEnvironmentVarNameByIndex(i))
            return true;
    return false;
}

std::string description_with(const std::string& desc, const std::string& note)
{
    // The tag line stays last (recognise_look reads it there)
    const size_t at = desc.rfind(kLookTagPrefix);
    if (at == std::string::npos)
        return desc + "\n" + note;
    std::string head = desc.substr(0, at);
    while (!head.empty() && head.back() == '\n')
        head.pop_back();
    return head + " " + note + "\n" + desc.substr(at);
}

// A scene-referred interchange space of `c` whose relation to linear Rec.709 we know (the
// aces_interchange role, else cie_xyz_d65_interchange), and that relation; "" without one
std::string find_anchor(const OCIO::ConstConfigRcPtr& c, Mat3& anchor_to_709)
{
    for (auto [role, m] : { std::pair<const char*, Mat3>{ "aces_interchange", rgb_to_rgb(ap0_chromaticities(), rec709_chromaticities()) },
                            { "cie_xyz_d65_interchange", invert(rgb_to_xyz(rec709_chromaticities())) } }) {
        auto cs = c->getColorSpace(role);
        if (cs && cs->getReferenceSpaceType() == OCIO::REFERENCE_SPACE_SCENE) {
            anchor_to_709 = m;
            return cs->getName();
        }
    }
    return "";
}

// Whether `from` -> `to` in `config` is linear Rec.709 (`m` from `from`) encoded with the sRGB
// curve (IEC 61966-2-1), on colours in [0, 1]: a scene-referred sRGB texture space
bool converts_as_srgb(const OCIO::ConstConfigRcPtr& config, const std::string& from, const std::string& to, const Mat3& m)
{
    const OCIO::ConstCPUProcessorRcPtr cpu = cpu_between(config, from, to);
    if (!cpu)
        return false;
    const Mat3 back = invert(m);
    for (const Vec3& lin : { Vec3{ 0.18, 0.18, 0.18 }, Vec3{ 0.9, 0.2, 0.05 }, Vec3{ 0.01, 0.5, 0.7 }, Vec3{ 0.002, 0.002, 0.002 } }) {
        const Vec3 v = apply(back, lin);  // `from` values whose Rec.709 is `lin`
        float rgb[3] = { float(v[0]), float(v[1]), float(v[2]) };
        cpu->applyRGB(rgb);
        for (int c = 0; c < 3; ++c)
            if (!(std::abs(rgb[c] - srgb_encode(lin[c])) <= 1e-4))
                return false;
    }
    return true;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> blender_renames(const OCIO::ConstConfigRcPtr& config,
                                                                 std::string& data_space)
{
    std::vector<std::pair<std::string, std::string>> out;
    data_space.clear();
    if (auto d = config->getColorSpace(OCIO::ROLE_DATA))
        data_space = d->getName();
    Mat3 to709{};
    const std::string anchor = find_anchor(config, to709);
    const auto own_name = [&](const std::string& n) {
        auto cs = config->getColorSpace(n.c_str());
        return cs && std::string(cs->getName()) == n;
    };
    const std::vector<std::string> scene = color_space_names(config, OCIO::SEARCH_REFERENCE_SPACE_SCENE);
    if (data_space.empty())
        for (const std::string& n : scene)
            if (config->getColorSpace(n.c_str())->isData()) {
                data_space = n;
                break;
            }
    if (anchor.empty())
        return out;
    const Chromaticities rec709 = rec709_chromaticities();
    const std::vector<std::pair<std::string, Mat3>> linear = {
        { "Linear", to709 },
        { "Linear ACEScg", multiply(rgb_to_rgb(rec709, acescg_chromaticities()), to709) },
        { "Linear ACES", multiply(rgb_to_rgb(rec709, ap0_chromaticities()), to709) },
        { "XYZ", multiply(rgb_to_xyz(rec709), to709) },
    };
    std::set<std::string> used;
    auto take = [&](const std::string& blender, const std::function<bool(const std::string&)>& is) {
        if (own_name(blender))
            return;  // the base has it already
        for (const std::string& n : scene)
            if (!used.count(n) && !config->getColorSpace(n.c_str())->isData() && is(n)) {
                out.emplace_back(n, blender);
                used.insert(n);
                return;
            }
    };
    for (const auto& [blender, m] : linear)
        take(blender, [&, m = m](const std::string& n) { return converts_as(config, anchor, n, m); });
    take("sRGB", [&](const std::string& n) { return converts_as_srgb(config, anchor, n, to709); });
    return out;
}

OCIO::ConstConfigRcPtr load_base_config(const std::string& spec)
{
    if (spec.rfind("ocio://", 0) == 0) {
#if OCIO_VERSION_HEX < 0x02020000
        throw Error("--base: " + spec + ": built-in configs (ocio://) need OpenColorIO 2.2 or later (this is "
                    + OCIO::GetVersion() + "); write it to a file with the OCIO wheel: python -c 'import PyOpenColorIO "
                    "as O; print(O.Config.CreateFromFile(\"" + spec + "\").serialize())' > base.ocio, then --base base.ocio");
#endif
    } else {
        std::error_code ec;
        if (!fs::is_regular_file(spec, ec))
            throw Error("--base: " + spec + ": no such config file");
    }
    try {
        return OCIO::Config::CreateFromFile(spec.c_str());
    } catch (const OCIO::Exception& e) {
        throw Error("--base: " + spec + ": cannot load (" + one_line(e.what()) + ")");
    }
}

MergedConfig merge_into_base(const OCIO::ConstConfigRcPtr& base, const std::string& base_dir,
                             const MergeOptions& options)
{
    const std::string base_name = base->getName()[0] ? base->getName() : std::string("the base config");
    if (base->getMajorVersion() < 2)
        throw Error("--base: " + base_name + " is an OCIO v1 config (ocio_profile_version "
                    + std::to_string(base->getMajorVersion()) + "); our looks need profile 2.0 or later");
    if (const auto tagged = tagged_looks(base); !tagged.empty())
        throw Error("--base: " + base_name + " already has the ocio-tonemap looks (" + quoted_list(tagged)
                    + "); merge into the config it was made from");
    MergedConfig out;
    OCIO::ConfigRcPtr cfg = base->createEditableCopy();
    // OCIO 2.1.2's copy drops default_view_transform (then the first view transform, a tone
    // scale in the ACES configs, would convert scene to display colour spaces)
    cfg->setDefaultViewTransformName(base->getDefaultViewTransformName());
    const OCIO::ConstConfigRcPtr ours = make_config();

    // The anchor: a scene-referred interchange space whose relation to linear Rec.709 we know
    Mat3 anchor_to_709{};
    const std::string anchor = find_anchor(base, anchor_to_709);
    if (anchor.empty())
        throw Error("--base: " + base_name + " has no scene-referred aces_interchange or cie_xyz_d65_interchange role, "
                    "from which our looks' Rec.709 scene-linear space is placed; add the role to the base");

    // Our looks' process space: the base's own linear Rec.709, else ours
    for (const std::string& name : color_space_names(base, OCIO::SEARCH_REFERENCE_SPACE_SCENE)) {
        auto cs = base->getColorSpace(name.c_str());
        if (!cs->isData() && converts_as(base, anchor, name, anchor_to_709)) {
            out.linear_space = name;
            break;
        }
    }
    auto cs_taken = [&](const std::string& n) { return cfg->getColorSpace(n.c_str()) != nullptr; };
    if (out.linear_space.empty()) {
        out.linear_space = free_name(merged_name(names::kSceneLinear), cs_taken, options.rename, base_name, "a colour space");
        auto a = base->getColorSpace(anchor.c_str());
        auto g = OCIO::GroupTransform::Create();
        g->appendTransform(matrix_transform(invert(anchor_to_709)));
        if (auto t = a->getTransform(OCIO::COLORSPACE_DIR_TO_REFERENCE))
            g->appendTransform(t->createEditableCopy());
        else if (auto f = a->getTransform(OCIO::COLORSPACE_DIR_FROM_REFERENCE)) {
            auto inv = f->createEditableCopy();
            inv->setDirection(OCIO::TRANSFORM_DIR_INVERSE);
            g->appendTransform(inv);
        }
        auto cs = OCIO::ColorSpace::Create();
        cs->setName(out.linear_space.c_str());
        cs->setFamily(merged_family().c_str());
        cs->setBitDepth(OCIO::BIT_DEPTH_F32);
        cs->setDescription(("Scene-linear Rec.709 primaries, D65 white (ITU-R BT.709): the process space of the "
                            "ocio-tonemap looks, placed from '" + anchor + "' ("
                            + (anchor_to_709 == rgb_to_rgb(ap0_chromaticities(), rec709_chromaticities())
                                   ? "ACES2065-1, Bradford D60->D65"
                                   : "CIE XYZ D65")
                            + "). Added by ocio-tonemap: the base had no Rec.709 scene-linear colour space.")
                               .c_str());
        cs->setTransform(g, OCIO::COLORSPACE_DIR_TO_REFERENCE);
        cfg->addColorSpace(cs);
        out.linear_space_added = true;
    }

    // The base's undeclared context variables would stop resolving once it declares ours
    const std::set<std::string> base_vars = variables_in_paths(base);
    if (base->getNumEnvironmentVars() == 0) {
        const std::set<std::string>& used = base_vars;
        if (!used.empty())
            throw Error("--base: " + base_name + " uses the context variable $" + *used.begin()
                        + " without an environment section; declare its variables there first (adding ours "
                          "would stop OCIO reading undeclared ones from the environment)");
    }
    for (const char* v : { kGradesVar })
        if (declares(base, v) || base_vars.count(v))
            throw Error("--base: " + base_name + " already uses the context variable " + v
                        + ", which the ocio-tonemap looks read their grades through");
    cfg->addEnvironmentVar(kGradesVar, kNeutralGradesDir);
    if (!declares(base, kShotVar))
        cfg->addEnvironmentVar(kShotVar, "");

    // Files: DIR/ocio-tonemap/{luts,grades}, after the base's search path. A file name of ours
    // the base's search path already resolves would be the base's: a clash.
    const std::string folder = merged_folder();
    for (int i = 0; i < base->getNumSearchPaths(); ++i) {
        const std::string e = base->getSearchPath(i);
        if (e == folder || e.rfind(folder + "/", 0) == 0)
            throw Error("--base: " + base_name + " already has the search path '" + e + "', where the ocio-tonemap "
                        "files go");
    }
    auto base_ctx = base->getCurrentContext()->createEditableCopy();
    base_ctx->setWorkingDir(base_dir.c_str());
    for (const auto& [rel, text] : config_files()) {
        const std::string name = rel.substr(rel.find('/') + 1);
        const std::string probe = rel.rfind(kNeutralGradesDir, 0) == 0 ? rel : name;
        bool found = false;
        try {
            found = !std::string(base_ctx->resolveFileLocation(probe.c_str())).empty();
        } catch (const OCIO::Exception&) {
        }
        if (found)
            throw Error("--base: " + base_name + "'s search path already has a file '" + probe
                        + "', a name the ocio-tonemap looks read");
        out.files[folder + "/" + rel] = text;
    }
    // The base's relative entries that leave its folder would resolve from the result's folder
    // to other files, or none: the result names them by absolute path instead
    std::vector<std::string> entries;
    for (int i = 0; i < base->getNumSearchPaths(); ++i)
        entries.push_back(base->getSearchPath(i));
    cfg->clearSearchPaths();
    for (const std::string& e : entries) {
        const fs::path p = e, norm = p.lexically_normal();
        if (!e.empty() && !p.is_absolute() && e.find('$') == std::string::npos && norm.string().rfind("..", 0) == 0) {
            const std::string abs = (fs::path(base_dir) / norm).lexically_normal().generic_string();
            out.outside_paths.emplace_back(e, abs);
            cfg->addSearchPath(abs.c_str());
        } else {
            cfg->addSearchPath(e.c_str());
        }
    }
    if (base->getNumSearchPaths() == 0)
        cfg->addSearchPath(".");  // what OCIO searches for an empty search path: the config's folder
    cfg->addSearchPath((folder + "/luts").c_str());
    cfg->addSearchPath(folder.c_str());
    // The base's own relative search-path folders come along
    for (int i = 0; i < base->getNumSearchPaths(); ++i) {
        const fs::path e = base->getSearchPath(i);
        std::error_code ec;
        const fs::path norm = e.lexically_normal();
        if (e.empty() || e.is_absolute() || e.string().find('$') != std::string::npos || norm == "."
            || norm.string().rfind("..", 0) == 0 || !fs::is_directory(fs::path(base_dir) / e, ec))
            continue;  // the config's folder itself, outside it, or resolved per shot: not carried
        out.copied_dirs.push_back((fs::path(base_dir) / norm).string());
        for (auto it = fs::recursive_directory_iterator(fs::path(base_dir) / e, ec); !ec && it != fs::end(it);
             it.increment(ec))
            if (it->is_regular_file()) {
                std::ifstream in(it->path(), std::ios::binary);
                std::ostringstream s;
                s << in.rdbuf();
                out.files[fs::relative(it->path(), base_dir).generic_string()] = s.str();
            }
    }

    // Looks
    std::vector<std::pair<std::string, std::string>> looks;  // ours -> name in the result
    for (const LookDef& l : all_looks()) {
        if (l.display_encoded)
            continue;  // the gamma-correction looks encode for the display: the base's displays do
        const std::string name = free_name(merged_name(l.name), [&](const std::string& n) { return cfg->getLook(n.c_str()) != nullptr; },
                                           options.rename, base_name, "a look");
        auto look = ours->getLook(l.name.c_str())->createEditableCopy();
        look->setName(name.c_str());
        look->setProcessSpace(out.linear_space.c_str());
        look->setDescription(description_with(look->getDescription(),
                                              "In this config it runs in '" + out.linear_space + "'"
                                                  + (out.linear_space_added ? " (added by ocio-tonemap)" : " (the base's own)")
                                                  + "; show it through an un-tone-mapped view only (the 'ocio-tonemap' "
                                                    "views do), or it tone-maps twice.")
                                 .c_str());
        cfg->addLook(look);
        looks.emplace_back(l.name, name);
        out.looks.push_back(name);
    }

    // Views on every display with an un-tone-mapped path
    std::vector<std::string> added_views;
    for (int i = 0; i < base->getNumDisplaysAll(); ++i) {
        if (base->isDisplayTemporary(i))
            continue;
        const std::string display = base->getDisplayAll(i);
        std::string path_view, vt, dcs;
        for (const std::string& v : all_views(base, display.c_str())) {
            const std::string t = base->getDisplayViewTransformName(display.c_str(), v.c_str());
            std::string c = base->getDisplayViewColorSpaceName(display.c_str(), v.c_str());
            if (c == OCIO::OCIO_VIEW_USE_DISPLAY_NAME)
                c = display;
            auto vtr = t.empty() ? nullptr : base->getViewTransform(t.c_str());
            auto cs = base->getColorSpace(c.c_str());
            if (!vtr || vtr->getReferenceSpaceType() != OCIO::REFERENCE_SPACE_SCENE || !cs || cs->isData()
                || base->getDisplayViewLooks(display.c_str(), v.c_str())[0])
                continue;
            OCIO::ConstProcessorRcPtr p;
            try {
                if (auto f = vtr->getTransform(OCIO::VIEWTRANSFORM_DIR_FROM_REFERENCE))
                    p = base->getProcessor(f);
                else
                    p = base->getProcessor(vtr->getTransform(OCIO::VIEWTRANSFORM_DIR_TO_REFERENCE),
                                           OCIO::TRANSFORM_DIR_INVERSE);
            } catch (const OCIO::Exception&) {
                continue;
            }
            if (!is_matrix_only(p))
                continue;
            path_view = v, vt = t, dcs = c;
            break;
        }
        if (path_view.empty())
            continue;
        for (const auto& [mine, look] : looks) {
            const std::string view = free_name(
                merged_name(mine),
                [&](const std::string& n) {
                    const auto v = all_views(cfg, display.c_str());
                    return std::find(v.begin(), v.end(), n) != v.end();
                },
                options.rename, base_name, "on display '" + display + "' a view");
            const std::string desc = "ocio-tonemap look '" + look + "' in '" + out.linear_space
                                     + "', then this display's un-tone-mapped path (the view '" + path_view
                                     + "': view transform '" + vt + "' to '" + dcs
                                     + "'): the look is the only tone scale.";
            cfg->addDisplayView(display.c_str(), view.c_str(), vt.c_str(), dcs.c_str(), look.c_str(), "", desc.c_str());
            if (std::find(added_views.begin(), added_views.end(), view) == added_views.end())
                added_views.push_back(view);
        }
        out.displays.emplace_back(display, path_view);
    }
    if (out.displays.empty())
        throw Error("--base: " + base_name + " has no display with an un-tone-mapped view (a scene-referred view "
                    "transform that is a matrix, no look, onto a display colour space), for the ocio-tonemap views");
    if (base->getActiveViews()[0]) {
        std::string active = base->getActiveViews();
        for (const std::string& v : added_views)
            active += ", " + v;
        cfg->setActiveViews(active.c_str());
    }

    // Name and description say what was added
    std::string displays;
    for (const auto& [d, v] : out.displays)
        displays += std::string(displays.empty() ? "" : ", ") + "'" + d + "'";
    cfg->setName(merged_config_name(base->getName()).c_str());
    std::string desc = base->getDescription();
    while (!desc.empty() && desc.back() == '\n')
        desc.pop_back();
    desc += "\n\nWith the ocio-tonemap " + project_version() + " looks added by `ocio-tonemap make-config --base` ("
            + config_name() + "; nothing of the base removed or changed): looks, views and colour spaces named '"
            + merged_name("...") + "', files in " + folder + "/, context variables " + kGradesVar
            + " (the grades folder) and " + kShotVar + ". The looks run in '" + out.linear_space
            + "'; their views on " + displays
            + " pass through each display's un-tone-mapped path, so the look is the only tone scale.\n";
    cfg->setDescription(desc.c_str());
    out.config = cfg;
    return out;
}

std::string merge_summary(const MergedConfig& m)
{
    std::string s = "added " + std::to_string(m.looks.size()) + " looks (" + quoted_list(m.looks) + ") in '"
                    + m.linear_space + "'" + (m.linear_space_added ? " (added)" : " (the base's own)") + "; views on "
                    + std::to_string(m.displays.size()) + " displays:";
    for (const auto& [d, v] : m.displays)
        s += "\n  '" + d + "' through its view '" + v + "'";
    for (const auto& [e, abs] : m.outside_paths)
        s += "\n  the base's search path '" + e + "' is outside its folder: the merged config names it as '" + abs
             + "' (not copied; move the files into the base's folder for a config that travels)";
    if (!m.blender && !m.blender_note.empty())
        s += std::string("\n  no Blender twin (") + blender_config_file() + "): " + m.blender_note;
    if (m.blender) {
        std::string names;
        for (const auto& [from, to] : m.blender_renames)
            names += (names.empty() ? "'" : ", '") + from + "' as '" + to + "'";
        s += std::string("\n  Blender twin ") + blender_config_file() + ": " + (names.empty() ? "no space renamed" : names)
             + ", and '" + kBlenderData + "'";
    }
    return s;
}

MergedConfig write_merged_config(const std::string& dir, const std::string& base_spec, const MergeOptions& options)
{
    const OCIO::ConstConfigRcPtr base = load_base_config(base_spec);
    const bool builtin = base_spec.rfind("ocio://", 0) == 0;
    std::error_code same_ec;
    if (!builtin && fs::equivalent(fs::path(dir) / "config.ocio", base_spec, same_ec))
        throw Error((fs::path(dir) / "config.ocio").string() + ": is the base config (--base); the merged config "
                    "never replaces it: give another folder");
    const std::string base_dir = builtin ? dir : fs::absolute(base_spec).parent_path().string();
    MergedConfig m = merge_into_base(base, base_dir, options);
    std::error_code ec;
    for (const std::string& src : m.copied_dirs) {
        const std::string a = fs::weakly_canonical(dir, ec).generic_string() + "/";
        const std::string b = fs::weakly_canonical(src, ec).generic_string() + "/";
        if (a.rfind(b, 0) == 0)
            throw Error(dir + ": inside " + src + ", a search-path folder of the base that the merged config copies; "
                        "write it elsewhere");
    }
    fs::create_directories(dir, ec);
    if (ec)
        throw Error(dir + ": cannot create the config folder (" + ec.message() + ")");
    OutputTransaction tx;
    std::vector<std::string> inputs;
    if (!builtin)
        inputs.push_back(base_spec);
    for (const auto& [rel, text] : m.files) {
        const fs::path p = fs::path(dir) / rel;
        fs::create_directories(p.parent_path(), ec);
        if (ec)
            throw Error(p.parent_path().string() + ": cannot create the folder (" + ec.message() + ")");
        tx.add(p.string(), inputs).write(text);
    }
    m.config->setWorkingDir(dir.c_str());
    try {
        m.config->validate();
    } catch (const OCIO::Exception& e) {
        throw Error("--base: " + base_spec + ": the merged config does not validate (" + one_line(e.what()) + ")");
    }
    std::ostringstream os;
    m.config->serialize(os);
    tx.add((fs::path(dir) / "config.ocio").string(), inputs).write(os.str());
    // Its Blender twin: the same config under Blender's colour-space names, for scripts and add-ons
    // (a twin OCIO refuses, e.g. a Blender name that is another space's alias, is left out and
    // said: the merged config stands without it)
    std::string data_space;
    const auto renames = blender_renames(m.config, data_space);
    if (data_space.empty())
        m.blender_note = "the base has no data space for Non-Color";
    else
        try {
            m.blender = blender_named(m.config, renames, data_space, std::string(m.config->getName()) + "_blender");
            m.blender->setWorkingDir(dir.c_str());
            m.blender->validate();
            m.blender_renames = renames;
        } catch (const OCIO::Exception& e) {
            m.blender.reset();
            m.blender_note = "OCIO refuses it (" + one_line(e.what()) + ")";
        }
    if (m.blender) {
        std::ostringstream ob;
        m.blender->serialize(ob);
        tx.add((fs::path(dir) / blender_config_file()).string(), inputs).write(ob.str());
    }
    tx.commit();
    return m;
}

}  // namespace otm
