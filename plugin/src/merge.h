// Our looks inside a studio's config: `ocio-tonemap make-config DIR --base CONFIG [--rename]`.
//
// The result is CONFIG with additions only (nothing of it removed or changed but its name and
// description, which say what was added):
//   - the tone-mapping looks of make_config() (not the gamma-correction looks, which encode for
//     the display themselves), named merged_name() ("ocio-tonemap Photographic key 0.18"), their
//     tag lines kept, so recognise_look() and the host API find them. Their process space is the
//     base's own Rec.709 scene-linear colour space, found by comparing each scene-referred colour
//     space of the base with ACES2065-1 (the aces_interchange role) -> linear Rec.709 (Bradford
//     D60->D65, the matrix of make_config()'s ACES2065-1); where the base has none, a colour space
//     "ocio-tonemap Linear Rec.709" (family "ocio-tonemap") defined through that role is added;
//   - their files in DIR/ocio-tonemap/ (luts/, grades/), found through two search_path entries
//     appended after the base's ("." first where the base had none, which is what OCIO searches
//     then) and the context variables OTM_GRADES (default "grades") and SHOT;
//   - on every display with an un-tone-mapped path (a view whose view transform is scene-referred
//     and a matrix, no look, onto a colour space that is not data: "Un-tone-mapped" in the ACES
//     configs), one view per look: the look, then that view transform and display colour space,
//     so the look is the only tone scale; active_views extended when the base sets it.
// A name of ours that the base already has is an error, or with `rename` gets " 2", " 3", ...
#pragma once

#include <OpenColorIO/OpenColorIO.h>

#include <map>
#include <string>
#include <vector>

namespace otm {

namespace OCIO = OCIO_NAMESPACE;

struct MergeOptions {
    bool rename = false;  // on a name clash, add ours as "<name> 2" instead of failing
};

struct MergedConfig {
    OCIO::ConfigRcPtr config;
    std::map<std::string, std::string> files;  // path relative to the config's folder -> content
    std::string linear_space;                  // our looks' process space in the result
    bool linear_space_added = false;           // the base had no Rec.709 scene-linear space
    std::vector<std::string> looks;            // the looks added, in order
    std::vector<std::string> copied_dirs;      // the base's search-path folders whose files are in `files`
    // The base's relative search-path entries outside its folder ('../shared'), which the result
    // names by absolute path (entry -> path): not copied, still found
    std::vector<std::pair<std::string, std::string>> outside_paths;
    // Display -> the base view whose path our views take
    std::vector<std::pair<std::string, std::string>> displays;
    // The Blender twin (config_blender.ocio, written by write_merged_config): the merged config
    // under Blender's names, and the renames (base name -> Blender's); null without a data space
    OCIO::ConfigRcPtr blender;
    std::vector<std::pair<std::string, std::string>> blender_renames;
    std::string blender_note;  // why there is no twin, when there is none
};

// Blender's names for a config's colour spaces (naming.h blender_names: "Linear", "Linear ACEScg",
// "Linear ACES", "XYZ", "sRGB"): each found by what it does, from the config's aces_interchange
// (or cie_xyz_d65_interchange) role: the scene-referred space that is linear Rec.709, ACES AP1,
// AP0 or CIE XYZ D65 (a matrix from the role, tested on colours over 12 stops), or linear Rec.709
// with the sRGB curve. A name the config already has is left; one it lacks a space for is not
// given. `data_space`: the data role's space (else the first data space), for Non-Color.
std::vector<std::pair<std::string, std::string>> blender_renames(const OCIO::ConstConfigRcPtr& config,
                                                                 std::string& data_space);

// Loads CONFIG for --base: a file, or on OCIO 2.2+ a built-in "ocio://" name. Throws otm::Error
// (one line, "--base: ...").
OCIO::ConstConfigRcPtr load_base_config(const std::string& spec);

// The merge in memory; base_dir: the base's folder (its relative search paths are copied from
// there: MergedConfig::files has them). Throws otm::Error "--base: ..." on a clash or a base it
// cannot extend.
MergedConfig merge_into_base(const OCIO::ConstConfigRcPtr& base, const std::string& base_dir,
                             const MergeOptions& options = {});

// What was added, in a few lines for the command's output.
std::string merge_summary(const MergedConfig& merged);

// Loads `base_spec`, merges, and writes DIR/config.ocio, its files and its Blender twin
// DIR/config_blender.ocio (blender_renames; where the base has a data space) through the guarded
// writer (all or nothing; never over the base). Returns the merge for the caller's summary.
MergedConfig write_merged_config(const std::string& dir, const std::string& base_spec, const MergeOptions& options);

}  // namespace otm
