// ocio-tonemap: The commands' option tables, usage and help texts, the version line.
#include "cli/cli.h"

namespace otm::cli {

// The registry's operator names, e.g. "gamma, normalize, ward94, reinhard, night"
std::string operator_names(const char* sep)
{
    std::vector<std::string> names;
    for (const Operator* op : operators())
        names.push_back(op->name());
    return OIIO::Strutil::join(names, sep);
}

const char* kCommands = R"(usage: ocio-tonemap [-v|-q] [--progress] COMMAND [options]
       ocio-tonemap COMMAND --help        one command's options
       ocio-tonemap --version

commands:
  analyze IN [--json] [--look NAME]   image statistics, the operator they call for, a look's viewer exposure
  apply IN -o OUT [options]           tone-map one image, or a sequence (shot.%04d.exr --frames 1001-1100)
  plan DIR -o PLAN [options]          a shot's temporal adaptation from 'analyze SEQ --stats-dir DIR'
  list                                operators, their options and defaults
  bloom IN -o OUT --radius R [options] the lecture's bloom on scene-linear HDR (writes EXR)
  score HDR LDR [--json]              the tone-mapped image's quality against its scene (TMQI)
  scenes -o DIR [--size WxH]          write the built-in HDR scenes as EXR
  demo [--out DIR] [--size WxH]       every operator on every built-in scene, PNGs + contact sheet
  make-config DIR                     generate the OCIO config (config.ocio, luts/, grades/) into DIR
  make-config DIR --base CONFIG [--rename]  CONFIG (a studio's config) plus our looks and views, into DIR
  help [COMMAND]                      this text, or one command's

global options (before or after the command):
  -v, --verbose                       more output: the file's layout, each step
  -q, --quiet                         only warnings and errors
  --progress                          progress on stderr even when it is not a terminal

exit status: 0 done, 1 runtime error (a file, the data), 2 usage error (a command or option)
)";


// Each command's own options; apply and bloom add every operator's (operator_options()). The
// parser, the usage text and the errors all come from these tables.
// Rows more than one command has
const OptionSpec kWorkingSpaceOption = { "--working-space", "rec709|acescg",
                                         "primaries of files without a chromaticities attribute [rec709]" };
const OptionSpec kForceOption = { "--force", "", "allow OUT to be the same file as IN" };
// Which pixels of a multi-part, multi-view or layered file to process
const OptionSpec kPartOption = { "--part", "NAME|INDEX", "the part of a multi-part EXR to process; the others pass through" };
const OptionSpec kViewOption = { "--view", "NAME", "the view of a multi-view (stereo) EXR; the others pass through" };
const OptionSpec kLayerOption = { "--layer", "NAME", "colour channels NAME.R, NAME.G, NAME.B[, NAME.A] [R, G, B, A]" };
const OptionSpec kCompressionOption = { "--compression", "NAME[:LEVEL]",
                                        "EXR: none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa, dwab [the EXR input's, "
                                        "else zip]; TIFF: none, lzw, zip [zip]; PNG: none or zip:0..9 [zip:2]; JPEG: "
                                        "jpeg:1..100" };
const OptionSpec kMaxMemoryOption = { "--max-memory", "SIZE",
                                      "refuse inputs whose working memory exceeds SIZE (e.g. 16G) [this machine's memory]" };

const OptionTable kMakeConfigOwn = {
    { "--base", "CONFIG", "a studio's config (a file; ocio:// names need OCIO 2.2+) to add our looks and views to" },
    { "--rename", "", "with --base: add ours as 'NAME 2' where the base has a name of ours [a clash is an error]" },
};

const OptionTable kApplyOwn = {
    { "-o", "OUT", "output image (PNG, TIFF, EXR, ...)" },
    { "--operator", "NAME|auto", "an operator below [the default operator]; auto: what 'analyze' recommends" },
    { "--report", "FILE", "with --operator auto: write the decisions and statistics as JSON" },
    { "--auto-score", "", "with --operator auto: score every operator, global and --local (TMQI, about 10 tone maps), and take the first within 0.01 of the best, cheapest first; the decision says why" },
    { "--display", "srgb|gamma|linear", "output encoding [srgb; gamma for a display-encoding operator]" },
    { "--engine", "exact|ocio", "exact: the engine (double reference, float fast path); ocio: the config's look [exact]" },
    { "--config", "PATH", "OCIO config for --engine ocio [$OCIO, else the bundled ocio/config.ocio]" },
    { "--look", "NAME", "look for --engine ocio (see 'list'); a sequence adapts its scale, or takes the plan's" },
    kWorkingSpaceOption,
    { "--gamut", "clip|scale|desaturate|none", "channels above 1 after the colour step [clip]; --engine ocio: clip, none" },
    { "--depth", "8|16|half|float", "output sample type [8 for PNG/JPEG, 16 for TIFF; EXR: the EXR input's, else float]" },
    kCompressionOption,
    kForceOption,
    kPartOption,
    kViewOption,
    kLayerOption,
    kMaxMemoryOption,
    { "--bloom-radius", "R", "bloom before tone mapping, radius in px [off]" },
    { "--bloom-method", "direct|fft|fast", "[fft]" },
    { "--bloom-mix", "A", "[1]" },
    { "--bloom-threshold", "T", "[none]" },
};
const OptionTable kBloomOwn = {
    { "-o", "OUT", "output image (EXR or HDR: scene-linear)" },
    { "--radius", "R", "kernel radius in px, [0, 4096] (lecture: 8, 32) [8]" },
    { "--method", "direct|fft|fast", "direct O(N r^2) reference, fft exact (double), fast (float) [fft]" },
    { "--mix", "A", "out = (1-A) I + A bloom(I), [0, 1] [1]" },
    { "--threshold", "T", "bloom only energy above T x display white of --operator [none]" },
    { "--operator", "NAME", "the operator whose display white --threshold uses [the default operator]" },
    kWorkingSpaceOption,
    { "--depth", "half|float", "output sample type [EXR: the EXR input's, else float]" },
    kCompressionOption,
    kForceOption,
    kPartOption,
    kViewOption,
    kLayerOption,
    kMaxMemoryOption,
};
const OptionTable kAnalyzeOwn = {
    { "--json", "", "statistics, the recommendation and each adaptive look's scale and viewer exposure as JSON" },
    { "--write-grades", "DIR", "write each adaptive look's grade for this image into DIR (OTM_GRADES=DIR)" },
    { "--score", "", "tone-map with auto and every operator (global and --local), and score each (TMQI) with its time" },
    { "--look", "NAME", "also measure for this look of --config: its statistics and viewer_exposure_stops" },
    { "--config", "PATH", "the config whose looks are measured [$OCIO, else the bundled ocio/config.ocio]" },
    kWorkingSpaceOption,
    kPartOption,
    kViewOption,
    kLayerOption,
    kMaxMemoryOption,
};
const OptionTable kScoreOwn = {
    { "--json", "", "the index Q (key tmqi), S and N, each scale's S and the naturalness' figures as JSON" },
    kWorkingSpaceOption,
    kPartOption,
    kViewOption,
    kLayerOption,
};
// Frame sequences (apply, analyze): IN is a pattern, shot.%04d.exr or shot.####.exr
const OptionTable kShotOptions = {
    { "--frames", "LIST", "frames of a pattern IN (shot.%04d.exr, shot.####.exr): 1001-1100, 1001-1100x2, 1001,1005,1010-1020 [the files present]" },
    { "--skip-missing", "", "skip missing frames of --frames, with a warning [a missing frame is an error]" },
    { "--fps", "FPS", "frames per second, (0, 1000] [the first frame's framesPerSecond, else 24]" },
};
// The temporal model (apply SEQ, plan)
const OptionTable kTemporalOptions = {
    { "--temporal", "none|causal|centered", "adaptation over time: per frame, causal (previews), centered (zero-phase, final renders) [centered]" },
    { "--adapt-up", "S", "time constant, seconds, when the scale rises (the scene got darker), [0, 3600] [1, Unity HDRP]" },
    { "--adapt-down", "S", "time constant, seconds, when the scale falls (the scene got brighter), [0, 3600] [0.333, Unity HDRP]" },
    { "--cut-threshold", "STOPS", "a jump of a frame's scale_stops target above STOPS is a cut: adaptation restarts, > 0 or inf [1.5]" },
    { "--cuts", "FILE", "frame numbers that start a new shot (cuts), separated by spaces, commas or lines" },
};
const OptionTable kPlanOwn = [] {
    OptionTable t = { { "-o", "PLAN", "the plan: per-frame scale_stops and adaptive values (JSON) for 'apply SEQ --plan PLAN'" } };
    t.insert(t.end(), kTemporalOptions.begin(), kTemporalOptions.end());
    t.push_back({ "--fps", "FPS", "frames per second, (0, 1000] [the frames' framesPerSecond, else 24]" });
    t.push_back({ "--write-grades", "DIR", "one grade folder per frame, DIR/FRAME (OTM_GRADES=DIR/FRAME in stock OCIO hosts)" });
    t.push_back({ "--config", "PATH", "the config whose looks --write-grades names [$OCIO, else the bundled ocio/config.ocio]" });
    return t;
}();
OptionTable concat(OptionTable a, const OptionTable& b)
{
    a.insert(a.end(), b.begin(), b.end());
    return a;
}
// apply's own options, sequences included
const OptionTable& apply_own()
{
    static const OptionTable t = concat(concat(concat(kApplyOwn, kShotOptions), kTemporalOptions),
                                        { { "--plan", "PLAN", "a sequence's adaptive values from 'plan': render any --frames of the shot alone" } });
    return t;
}
const OptionTable kScenesOwn = { { "-o", "DIR", "output folder" }, { "--size", "WxH", "[640x480]" }, kMaxMemoryOption };
const OptionTable kDemoOwn = { { "--out", "DIR", "[out]" }, { "--size", "WxH", "[320x240]" }, kMaxMemoryOption };

OptionTable with_operator_options(OptionTable t)
{
    for (const OptionSpec& o : operator_options())
        if (std::none_of(t.begin(), t.end(), [&](const OptionSpec& x) { return x.flag == o.flag; }))
            t.push_back(o);
    return t;
}

const OptionTable& apply_table()
{
    static const OptionTable t = with_operator_options(apply_own());
    return t;
}

const OptionTable& bloom_table()
{
    static const OptionTable t = with_operator_options(kBloomOwn);
    return t;
}

const OptionTable& analyze_table()
{
    // Of the operators' options, only those the measurement uses
    static const OptionTable t = [] {
        OptionTable v = kAnalyzeOwn;
        for (const OptionSpec& o : operator_options())
            if (o.flag == "--nits-per-unit" || o.flag == "--delta")
                v.push_back(o);
        // A sequence's --stats-dir records the targets of the operator 'apply' will use
        v = concat(v, kShotOptions);
        v.push_back({ "--stats-dir", "DIR", "with a frame pattern IN: one statistics file per frame into DIR, for 'plan'" });
        v.push_back({ "--operator", "NAME", "with --stats-dir: the operator (and its options below) apply will use [the default operator]" });
        return with_operator_options(v);
    }();
    return t;
}

// The usage text: the commands, then each table
std::string with_default_operator(std::string u)
{
    for (size_t at; (at = u.find("[the default operator]")) != std::string::npos;)
        u.replace(at, 22, "[" + default_operator().name() + "]");
    return u;
}

const char* kEnvironment = "\nenvironment:\n  OCIO                               the config for --engine ocio when --config is not given\n";

std::string usage()
{
    return with_default_operator(std::string(kCommands) + "\napply options:\n" + usage_lines(apply_own()) + "\nplan options:\n" + usage_lines(kPlanOwn)
                                 + "\nbloom options:\n" + usage_lines(kBloomOwn) + "\nanalyze options:\n"
                                 + usage_lines(analyze_table()) + "\noperator options (apply; bloom, for --threshold):\n"
                                 + usage_lines(operator_options()) + kEnvironment);
}

// One command's usage: what it does and its options only ("" for an unknown command)
std::string command_usage(const std::string& cmd)
{
    struct Doc {
        const char* name;
        const char* synopsis;
        const char* summary;
        const OptionTable* table;
        bool operator_options;
    };
    static const OptionTable none;
    const Doc docs[] = {
        { "analyze", "analyze IN [options]", "image statistics and the operator they call for", &analyze_table(), false },
        { "apply", "apply IN -o OUT [options]", "tone-map one image, or a sequence (IN and OUT frame patterns)", &apply_own(), true },
        { "plan", "plan DIR -o PLAN [options]", "the temporal model over a shot's per-frame statistics (analyze SEQ --stats-dir DIR)", &kPlanOwn, false },
        { "list", "list", "operators, their options and defaults, and the config's looks", &none, false },
        { "bloom", "bloom IN -o OUT --radius R [options]", "the lecture's bloom on scene-linear HDR (EXR or HDR out)",
          &kBloomOwn, true },
        { "score", "score HDR LDR [options]",
          "the tone-mapped image quality index (TMQI, Yeganeh & Wang 2013) of LDR (8 or 16 bits, as displayed) "
          "against its scene HDR: Q, structural fidelity S and naturalness N, each 0..1",
          &kScoreOwn, false },
        { "scenes", "scenes -o DIR [options]", "write the built-in HDR scenes as EXR", &kScenesOwn, false },
        { "demo", "demo [options]", "every operator on every built-in scene: PNGs and a contact sheet", &kDemoOwn, false },
        { "make-config", "make-config DIR [--base CONFIG [--rename]]",
          "generate the OCIO config (config.ocio, luts/, grades/) into DIR; with --base, CONFIG plus our looks and views",
          &kMakeConfigOwn, false },
        { "help", "help [COMMAND]", "the usage of every command, or of one", &none, false },
    };
    for (const Doc& d : docs)
        if (cmd == d.name) {
            std::string u = std::string("usage: ocio-tonemap ") + d.synopsis + "\n  " + d.summary + "\n";
            if (!d.table->empty())
                u += "\noptions:\n" + usage_lines(*d.table);
            if (d.operator_options)
                u += "\noperator options:\n" + usage_lines(operator_options());
            u += "\nglobal options: -v|--verbose, -q|--quiet, --progress, -h|--help\n";
            if (cmd == "apply")
                u += kEnvironment;
            return with_default_operator(u);
        }
    return "";
}

std::string version_text()
{
    return "ocio-tonemap " + project_version() + " (OpenColorIO " + OCIO::GetVersion() + ", OpenImageIO "
           + OIIO_VERSION_STRING + " [runtime " + std::to_string(OIIO::openimageio_version() / 10000) + "."
           + std::to_string(OIIO::openimageio_version() / 100 % 100) + "."
           + std::to_string(OIIO::openimageio_version() % 100) + "], OpenEXR " + OPENEXR_VERSION_STRING + ")\n";
}

}  // namespace otm::cli
