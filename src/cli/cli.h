// The command-line tool's own declarations, shared by its files: one file per command
// (cmd_<name>.cpp, after pbrt-v4's cmd/ tools), what they share (common.cpp, config.cpp,
// shot.cpp) and the usage texts (usage.cpp). Internal to src/cli.
#pragma once

#include "io/image_io.h"
#include "options/args.h"
#include "cli/progress.h"
#include "config_builder.h"
#include "grades.h"
#include "naming.h"
#include "engine/auto.h"
#include "filters/bloom.h"
#include "engine/local.h"
#include "plugin.h"
#include "core/image.h"
#include "core/stats.h"
#include "engine/stats_json.h"
#include "engine/calibration.h"
#include "engine/tonemap.h"
#include "operators/registry.h"
#include "engine/pipeline.h"
#include "core/encoding.h"
#include "merge.h"
#include "io/bands.h"
#include "fs/output_file.h"
#include "io/banded.h"
#include "io/preflight.h"
#include "io/sequence.h"
#include "io/shot.h"
#include "engine/temporal.h"
#include "metrics/tmqi.h"
#include "engine/quality.h"
#include "io/write_to.h"
#include "scenes/scenes.h"
#include "util/clock.h"
#include "util/format.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/strutil.h>
#include <OpenEXR/OpenEXRConfig.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>


namespace fs = std::filesystem;

namespace otm::cli {

// The command line as an option source for the operators (Operator::set_options)
struct ArgValues final : OptionValues {
    explicit ArgValues(const Args& a) : a(a) {}
    std::optional<std::string> text(const std::string& flag) const override { return a.str(flag); }
    bool given(const std::string& flag) const override { return a.flag(flag); }
    const Args& a;
};

struct Options {
    bool auto_operator = false;
    Params params;
    std::vector<Params> auto_given;  // under auto: each operator's defaults with the options given
    Display display = Display::SRGB;
    bool display_given = false;
    WorkingSpace ws = WorkingSpace::Rec709;
    bool ws_given = false;
    PixelDepth depth = PixelDepth::Auto;
};

// The frames of a shot: --frames, else the files present; missing frames are an error before
// any work unless --skip-missing
struct Shot {
    FramePattern pattern;
    std::vector<int> frames;
    std::vector<std::string> files;
};

struct LoadedConfig {
    OCIO::ConstConfigRcPtr config;
    std::string path, source;  // source: --config, $OCIO or bundled config
};

// Option tables and texts (usage.cpp), the output level and progress (common.cpp)
extern const char* kCommands;
extern const OptionSpec kWorkingSpaceOption;
extern const OptionSpec kForceOption;
extern const OptionSpec kPartOption;
extern const OptionSpec kViewOption;
extern const OptionSpec kLayerOption;
extern const OptionSpec kCompressionOption;
extern const OptionSpec kMaxMemoryOption;
extern const OptionTable kMakeConfigOwn;
extern const OptionTable kApplyOwn;
extern const OptionTable kBloomOwn;
extern const OptionTable kAnalyzeOwn;
extern const OptionTable kShotOptions;
extern const OptionTable kTemporalOptions;
extern const OptionTable kPlanOwn;
extern const OptionTable kScenesOwn;
extern const OptionTable kScoreOwn;
extern const OptionTable kDemoOwn;
extern const char* kEnvironment;
extern int g_verbosity;
extern bool g_progress_forced;
extern std::unique_ptr<Progress> g_progress;
extern std::string g_command_line;

// usage.cpp
std::string operator_names(const char* sep);
OptionTable concat(OptionTable a, const OptionTable& b);
const OptionTable& apply_own();
OptionTable with_operator_options(OptionTable t);
const OptionTable& apply_table();
const OptionTable& bloom_table();
const OptionTable& analyze_table();
std::string with_default_operator(std::string u);
std::string usage();
std::string command_usage(const std::string& cmd);
std::string version_text();

// common.cpp
void info(const std::string& line);
void warn(const std::string& line);
bool progress_enabled();
Options parse_options_unchecked(const Args& a);
Options parse_options(const Args& a);
void step(const std::string& what);
BloomOptions parse_bloom(const Args& a, const std::string& prefix);
ReadOptions read_options(const Args& a);
std::vector<std::string> layout_lines(const FileInfo& f);
BandPrepare input_policy(const std::string& path, const InputInfo& input, const Image& header, WorkingSpace ws,
                         bool ws_given);
void report_layout(const std::string& path, const Image& img);
Image load(const std::string& path, WorkingSpace ws, bool ws_given, const ReadOptions& ro = {});
WriteOptions write_options(const Args& a, PixelDepth depth, const std::string& out);
void add_provenance(WriteOptions& w, const ToneResult& t, const Params& p);
std::string display_color_space(Display d, double gamma);
void display_output(WriteOptions& w, const Pipeline& pl, const ToneResult& t);
void write_output(OutputFile& out, const Image& img, const WriteOptions& w);
std::function<void(double)> step_fraction();

// config.cpp
void to_rec709(Image& img);
nlohmann::ordered_json look_json(const Args& a, const Options& o, Image img);
std::string default_config();
LoadedConfig load_config(const Args& a);
LookDef recognise(const LoadedConfig& c, const std::string& look);
std::pair<std::string, std::string> input_and_output(const Args& a, const std::string& cmd);

// shot.cpp
std::optional<FramePattern> sequence_input(const Args& a, const std::string& cmd);
Shot resolve_shot(const Args& a, const FramePattern& p);
double shot_fps(const Args& a, const std::string& first_file, std::optional<double> recorded = std::nullopt);
temporal::Options parse_temporal(const Args& a, double fps);
std::vector<size_t> cut_indices(const Args& a, const std::vector<int>& frames);
ToneResult measure_frame(const Image& img, const Params& p);
void refuse_for_sequence(const Args& a, std::initializer_list<const char*> flags, const std::string& why);
int analyze_shot(const Args& a, const FramePattern& pattern);

// cmd_analyze.cpp
int cmd_analyze(int argc, char** argv);

// cmd_apply.cpp
int apply_ocio(const Args& a, const Options& o, const std::string& in, OutputFile& out_file);
// --engine ocio's usage: --look given; no gamut policy, auto or bloom it cannot apply
void check_ocio_options(const Args& a, const Options& o);
// The config's display colour space for a look under --engine ocio (UsageError for a --gamma
// the config has no display for)
std::string ocio_display_space(const LookDef& look, const Options& o);
// An --engine ocio output: display-referred Rec.709 in the display's encoding, the provenance
// of the look's measurement `ad` and the look's name
void ocio_output(WriteOptions& w, const LookDef& look, const Options& o, const plugin::Adaptation& ad);
int apply_in_bands(const Pipeline& pl, const std::string& in, const InputInfo& input, const Options& o,
                   const ReadOptions& ro, WriteOptions w, OutputTransaction& tx, OutputFile& image_file);
int cmd_apply(int argc, char** argv);

// cmd_bloom.cpp
int cmd_bloom(int argc, char** argv);

// cmd_score.cpp
int cmd_score(int argc, char** argv);

// cmd_scenes.cpp
int cmd_list(int, char**);
std::pair<int, int> parse_size(const Args& a, int w, int h);
void make_folder(const std::string& option, const std::string& dir);
void check_frame_memory(const Args& a, int w, int h);
int cmd_scenes(int argc, char** argv);

// cmd_demo.cpp
bool label(OIIO::ImageBuf& buf, int x, int y, const std::string& text);
void paste_tile(OIIO::ImageBuf& sheet, const Image& tile, int x, int y, int tw, int th);
std::pair<int, int> sheet_tile(int w, int h);
int cmd_demo(int argc, char** argv);

// cmd_make_config.cpp
int make_merged_config(const std::string& dir, const std::string& base, bool rename);
int cmd_make_config(int argc, char** argv);

// cmd_plan.cpp
int cmd_plan(int argc, char** argv);

// cmd_apply_shot.cpp
int apply_shot(const Args& a, const FramePattern& pattern);

}  // namespace otm::cli
