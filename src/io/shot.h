// A shot's files: the per-frame statistics of `analyze SEQ --stats-dir DIR`, the plan of
// `plan DIR -o PLAN` and the temporal model over them (docs/shots.md). The library's, so that a
// farm script, the Python module or a host plans a shot as the CLI does; the grade files of a
// plan are the OCIO side's (plugin/src/grades.h).
#pragma once

#include "engine/temporal.h"
#include "engine/tonemap.h"
#include "operators/operator.h"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace otm {

// The version of the frame-stats and plan files this build writes. It reads version 1 too (0.2's,
// whose "exposure_stops" was log2 of the scale, now "scale_stops": read_json_file renames it).
constexpr int kShotFileVersion = 2;
constexpr int kOldestShotFileVersion = 1;

// A JSON file of ours: a regular file of at most kMaxJsonFileBytes (fs/input_file.h: no FIFO,
// device or directory), checked for its `format` ("ocio-tonemap-frame-stats", "ocio-tonemap-plan")
// and its version (kOldestShotFileVersion..kShotFileVersion; an older file comes back in this
// version's keys); errors are one line naming `label` and the file.
nlohmann::json read_json_file(const std::string& path, const std::string& label, const std::string& format);

// The operator and its parameters, as a plan and a stats file record them:
// {"operator": NAME, "params": {...}} (Operator::params_to_json)
nlohmann::ordered_json operator_json(const Params& p);
// The temporal model's options as a plan records them
nlohmann::ordered_json temporal_json(const temporal::Options& t);

// The stats-dir file of one frame: DIR/frame_N.json
std::string frame_stats_file(const std::string& dir, int frame);
// One frame's measurement as a stats folder records it (format "ocio-tonemap-frame-stats",
// kShotFileVersion): frame, file, fps (null where the file has none), the operator and its
// parameters, the operator's targets (temporal::target_of), each adaptive look's measurement
// (`looks`: by look name, {"scale_stops", "viewer_exposure_stops"} and a curve look's adaptive
// values, which the OCIO side measures)
// and the statistics.
nlohmann::ordered_json frame_stats_json(int frame, const std::string& file, std::optional<double> fps,
                                        const Params& p, const ToneResult& m, const nlohmann::ordered_json& looks);

// A stats folder: every frame_N.json, in frame order, all measured for one operator and options
struct StatsFolder {
    std::vector<int> frames;
    std::vector<std::string> files;
    std::vector<nlohmann::json> stats;      // each file's object
    std::vector<temporal::Target> targets;  // each frame's adaptive values, before the model
    nlohmann::json op;                      // operator_json of the shot
    std::optional<double> recorded_fps;     // the first frame's recorded fps, where there is one
};
// The folder's frame_N.json files and their frames, in frame order (nothing read yet, so that a
// command can check its outputs against them first). Throws otm::Error naming the folder: not a
// folder, or no frame_N.json in it.
StatsFolder list_stats_folder(const std::string& dir);
// Reads the files list_stats_folder found. Throws otm::Error naming the file: not a frame-stats
// file, not of its frame, or measured for another operator than the first frame.
void read_stats_folder(StatsFolder& s, const std::string& dir);

// The temporal model over a shot: the operator's adaptive values per frame, where the shot cuts,
// and each adaptive look's exposure under the same model and the same cuts.
struct ShotPlan {
    temporal::Options temporal;
    std::vector<temporal::Planned> planned;                      // per frame
    std::vector<size_t> cuts;                                    // frame indices where the model restarted
    std::map<std::string, std::vector<temporal::Planned>> looks;  // by look name, per frame
};
// `cuts`: the frame indices of the user's cuts (--cuts), besides those the model finds
ShotPlan plan_shot(const StatsFolder& s, const temporal::Options& t, const std::vector<size_t>& cuts);
// The plan file: format "ocio-tonemap-plan", kShotFileVersion (docs/shots.md); each frame's
// `looks` are targets by look name: {"scale_stops"}, and a curve look's adaptive values
nlohmann::ordered_json plan_json(const StatsFolder& s, const ShotPlan& p);

}  // namespace otm
