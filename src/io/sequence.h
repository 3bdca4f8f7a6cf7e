// Frame sequences: file-name patterns, frame lists, and the shot files of the two-pass workflow
// (per-frame statistics, the plan). No image I/O beyond reading one header's frame rate.
//
// Patterns: `shot.%04d.exr` (printf: %d, %0Nd) or `shot.####.exr` (a run of N '#' is N digits,
// as Nuke, RV and Houdini read it; a single '#' is four digits and '@' one digit each, as
// oiiotool reads them). One frame field per name. Frame numbers may be negative (printf's sign).
// Frame lists (`--frames`) are OpenImageIO's (Filesystem::enumerate_sequence, what oiiotool
// --frames takes): "1001-1100", "1001-1100x2" (every 2nd), "1001,1005,1010-1020", "5-1" (descending).
#pragma once

#include "engine/temporal.h"

#include <optional>
#include <string>
#include <vector>

namespace otm {

struct FramePattern {
    std::string prefix, suffix;  // around the frame field
    int padding = 0;             // minimum digits (0: none)
    std::string text;            // as given
};

// The pattern in `path`, or none when it has no frame field. Throws otm::Error (naming `label`)
// for a name with two frame fields.
std::optional<FramePattern> parse_frame_pattern(const std::string& path, const std::string& label = "");
// The file name of one frame.
std::string frame_path(const FramePattern& p, int frame);
// A frame list; throws otm::Error "--frames: 'SPEC' is not a frame list; expected ..." naming
// `option`. At most kMaxFrames frames, no frame twice.
std::vector<int> parse_frame_list(const std::string& spec, const std::string& option = "--frames");
constexpr size_t kMaxFrames = 1000000;
// The frames of `p` present on disk (the folder's matching names), ascending.
std::vector<int> scan_frames(const FramePattern& p);
// A short form of a frame list for messages: "1001-1003, 1007" (ascending runs).
std::string frames_text(std::vector<int> frames);

// The EXR framesPerSecond attribute of `path` (OIIO "FramesPerSecond", a rational), if any.
std::optional<double> file_fps(const std::string& path);

// Cut lists (--cuts FILE): frame numbers separated by white space or commas; '#' starts a
// comment. Throws otm::Error naming the file and the first bad token.
std::vector<int> read_cut_list(const std::string& path);

}  // namespace otm

#include <nlohmann/json.hpp>

namespace otm {

// A target as JSON: {"scale_stops": log2 of the scale s, then each of the operator's adaptive values by its
// key (operators/adaptive.h): a number for a scalar, an array for a curve's nodes}, null for NaN,
// e.g. Reinhard's "white_stops", night's "la_stops" and "night_weight". Doubles keep every bit
// (nlohmann writes the shortest text that reads back exactly).
nlohmann::ordered_json target_json(const temporal::Target& t);
// The inverse; `what` names the file (and frame) in errors: a field that is not a number, null or
// an array of them, or a number beyond kMaxAdaptiveMagnitude.
temporal::Target target_from_json(const nlohmann::json& j, const std::string& what);
// Every adaptive value is stops (log2) or a weight: |v| <= 128, i.e. a scale within 2^+-128, the
// range of a float (a forged -200 or 1e308 would render black or white with exit 0)
constexpr double kMaxAdaptiveMagnitude = 128.0;
// One adaptive value read from a file: null as NaN, a number within kMaxAdaptiveMagnitude;
// throws otm::Error "WHAT: KEY: V is out of range; expected ..." otherwise
double adaptive_number(const nlohmann::json& v, const std::string& key, const std::string& what);

}  // namespace otm
