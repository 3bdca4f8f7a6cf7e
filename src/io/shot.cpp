// A shot's files and its plan (io/shot.h)
#include "io/shot.h"

#include "engine/stats_json.h"
#include "fs/input_file.h"
#include "operators/registry.h"
#include "io/sequence.h"
#include "util/format.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace otm {

namespace {

// Version 1 named log2 of the scale "exposure_stops" in every target, planned value and look; the
// same number is "scale_stops" from version 2 on. A key of a look or target that is not an object
// is left for the readers to reject.
void rename_key(nlohmann::json& o, const char* from, const char* to)
{
    if (o.is_object() && o.contains(from) && !o.contains(to)) {
        o[to] = o[from];
        o.erase(from);
    }  // both: left for target_from_json to refuse the old key
}

void upgrade_from_version_1(nlohmann::json& j)
{
    const auto upgrade = [](nlohmann::json& holder) {
        if (!holder.is_object())
            return;
        for (const char* k : { "target", "planned" })
            if (holder.contains(k))
                rename_key(holder[k], "exposure_stops", temporal::kScaleStopsKey);
        if (holder.contains("looks") && holder["looks"].is_object())
            for (auto& [name, look] : holder["looks"].items()) {
                if (look.is_number() || look.is_null())  // a plan's look: its planned stops
                    look = nlohmann::json{ { temporal::kScaleStopsKey, look } };
                rename_key(look, "exposure_stops", temporal::kScaleStopsKey);
            }
    };
    upgrade(j);
    if (j.contains("frames") && j["frames"].is_array())
        for (nlohmann::json& f : j["frames"])
            upgrade(f);
    j["version"] = kShotFileVersion;
}

}  // namespace

nlohmann::json read_json_file(const std::string& path, const std::string& label, const std::string& format)
{
    const std::string text = read_input_file(path, label, "an " + format + " file", kMaxJsonFileBytes);
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const std::exception& e) {
        throw Error(label + ": " + path + ": not JSON (" + one_line(e.what()) + ")");
    }
    if (!j.is_object() || !j.contains("format") || j["format"] != format)
        throw Error(label + ": " + path + ": not an " + format + " file");
    const bool known = j.contains("version") && j["version"].is_number_integer()
                       && j["version"].get<int64_t>() >= kOldestShotFileVersion && j["version"].get<int64_t>() <= kShotFileVersion;
    if (!known)
        throw Error(label + ": " + path + ": version " + (j.contains("version") ? j["version"].dump() : "missing")
                    + "; expected " + std::to_string(kOldestShotFileVersion) + " to " + std::to_string(kShotFileVersion)
                    + " (a file of another ocio-tonemap version?)");
    if (j["version"] == 1)
        upgrade_from_version_1(j);
    return j;
}

nlohmann::ordered_json operator_json(const Params& p)
{
    nlohmann::json j = nlohmann::json::object();
    operator_info(p.op).params_to_json(p, j);
    return { { "operator", operator_info(p.op).name() }, { "params", j } };
}

nlohmann::ordered_json temporal_json(const temporal::Options& t)
{
    return { { "mode", temporal::mode_name(t.mode) }, { "adapt_up_s", t.adapt_up }, { "adapt_down_s", t.adapt_down },
             { "cut_threshold_stops", json_number(t.cut_threshold) }, { "fps", t.fps } };
}

std::string frame_stats_file(const std::string& dir, int frame)
{
    return (fs::path(dir) / ("frame_" + std::to_string(frame) + ".json")).string();
}

nlohmann::ordered_json frame_stats_json(int frame, const std::string& file, std::optional<double> fps,
                                        const Params& p, const ToneResult& m, const nlohmann::ordered_json& looks)
{
    nlohmann::ordered_json j;
    j["format"] = "ocio-tonemap-frame-stats";
    j["version"] = kShotFileVersion;
    j["frame"] = frame;
    j["file"] = file;
    j["fps"] = fps ? nlohmann::ordered_json(*fps) : nlohmann::ordered_json();
    const nlohmann::ordered_json op = operator_json(p);
    j["operator"] = op["operator"];
    j["params"] = op["params"];
    j["target"] = target_json(temporal::target_of(m.setup, m.stats));
    j["looks"] = looks;
    j["stats"] = stats_json(m.stats, {});
    return j;
}

StatsFolder list_stats_folder(const std::string& dir)
{
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw Error(dir + ": not a folder; expected the --stats-dir of 'analyze SEQ'");
    // Every frame_N.json, in frame order
    std::vector<std::pair<int, std::string>> files;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string n = e.path().filename().string();
        int f = 0;
        char tail[8] = {};
        if (std::sscanf(n.c_str(), "frame_%d.%7s", &f, tail) == 2 && std::string(tail) == "json"
            && n == "frame_" + std::to_string(f) + ".json")
            files.emplace_back(f, e.path().string());
    }
    if (files.empty())
        throw Error(dir + ": no frame_N.json files; expected the --stats-dir of 'analyze SEQ --stats-dir DIR'");
    std::sort(files.begin(), files.end());
    StatsFolder s;
    for (const auto& [f, path] : files) {
        s.frames.push_back(f);
        s.files.push_back(path);
    }
    return s;
}

void read_stats_folder(StatsFolder& s, const std::string& dir)
{
    for (size_t i = 0; i < s.files.size(); ++i) {
        const int f = s.frames[i];
        const std::string& path = s.files[i];
        nlohmann::json j = read_json_file(path, dir, "ocio-tonemap-frame-stats");
        if (!j.contains("frame") || j["frame"] != f)
            throw Error(path + ": its frame is not " + std::to_string(f));
        const nlohmann::json this_op = { { "operator", j.value("operator", "") }, { "params", j.value("params", nlohmann::json()) } };
        if (s.op.is_null())
            s.op = this_op;
        else if (this_op != s.op)
            throw Error(path + ": measured for " + this_op.dump() + ", frame " + std::to_string(s.frames.front())
                        + " for " + s.op.dump() + "; expected one operator and options for the shot (re-run analyze)");
        if (!s.recorded_fps && j.contains("fps") && j["fps"].is_number())
            s.recorded_fps = j["fps"].get<double>();
        s.targets.push_back(target_from_json(j["target"], path));
        s.stats.push_back(std::move(j));
    }
}

ShotPlan plan_shot(const StatsFolder& s, const temporal::Options& t, const std::vector<size_t>& cuts)
{
    ShotPlan p;
    p.temporal = t;
    p.planned = temporal::plan(s.targets, t, cuts, s.frames);
    // Each adaptive look's exposure, with the same model and the shot's cuts
    std::map<std::string, std::vector<temporal::Target>> looks;
    for (size_t i = 0; i < s.stats.size(); ++i)
        if (s.stats[i].contains("looks") && s.stats[i]["looks"].is_object())
            for (auto it = s.stats[i]["looks"].begin(); it != s.stats[i]["looks"].end(); ++it) {
                auto& v = looks[it.key()];
                v.resize(s.stats.size());
                // scale_stops and a curve look's adaptive values (the viewer exposure is not planned)
                if (it.value().is_object() && it.value().contains(temporal::kScaleStopsKey)) {
                    nlohmann::json e = it.value();
                    e.erase("viewer_exposure_stops");
                    v[i] = target_from_json(e, s.files[i] + ": looks: " + it.key());
                }
            }
    for (size_t i = 0; i < p.planned.size(); ++i)
        if (p.planned[i].cut)
            p.cuts.push_back(i);
    temporal::Options lt = t;
    lt.cut_threshold = kInf;  // the shot's cuts, not each look's own
    for (const auto& [name, v] : looks)
        p.looks[name] = temporal::plan(v, lt, p.cuts, s.frames);
    return p;
}

nlohmann::ordered_json plan_json(const StatsFolder& s, const ShotPlan& p)
{
    nlohmann::ordered_json j;
    j["format"] = "ocio-tonemap-plan";
    j["version"] = kShotFileVersion;
    j["operator"] = s.op["operator"];
    j["params"] = s.op["params"];
    j["temporal"] = temporal_json(p.temporal);
    nlohmann::ordered_json fr = nlohmann::ordered_json::array();
    for (size_t i = 0; i < s.frames.size(); ++i) {
        nlohmann::ordered_json e;
        e["frame"] = s.frames[i];
        e["cut"] = p.planned[i].cut;
        e["planned"] = target_json(p.planned[i].value);
        e["target"] = target_json(s.targets[i]);
        nlohmann::ordered_json lj = nlohmann::ordered_json::object();
        for (const auto& [name, lp] : p.looks)
            lj[name] = target_json(lp[i].value);
        e["looks"] = lj;
        fr.push_back(e);
    }
    j["frames"] = fr;
    return j;
}

}  // namespace otm
