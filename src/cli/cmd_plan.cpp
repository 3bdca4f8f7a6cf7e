// ocio-tonemap: Command plan: the temporal model over a stats folder.
#include "cli/cli.h"

namespace otm::cli {

// plan DIR -o PLAN: the temporal model over a stats folder
int cmd_plan(int argc, char** argv)
{
    Args a(argc, argv, 2, kPlanOwn, "plan");
    if (a.positional.size() != 1)
        throw UsageError("plan: expected one statistics folder (of 'analyze SEQ --stats-dir DIR'), got "
                         + std::to_string(a.positional.size()));
    const auto out = a.str("-o");
    if (!out)
        throw UsageError("plan: -o PLAN.json is required");
    const std::string dir = a.positional[0];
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
    OutputTransaction tx;
    std::vector<std::string> inputs;
    for (const auto& f : files)
        inputs.push_back(f.second);
    OutputFile& plan_file = tx.add(*out, inputs, false, "-o");
    std::vector<int> frames;
    std::vector<temporal::Target> targets;
    std::vector<nlohmann::json> stats;
    nlohmann::json op;
    std::optional<double> recorded_fps;
    for (const auto& [f, path] : files) {
        nlohmann::json j = read_json_file(path, dir, "ocio-tonemap-frame-stats");
        if (!j.contains("frame") || j["frame"] != f)
            throw Error(path + ": its frame is not " + std::to_string(f));
        const nlohmann::json this_op = { { "operator", j.value("operator", "") }, { "params", j.value("params", nlohmann::json()) } };
        if (op.is_null())
            op = this_op;
        else if (this_op != op)
            throw Error(path + ": measured for " + this_op.dump() + ", frame " + std::to_string(frames.front())
                        + " for " + op.dump() + "; expected one operator and options for the shot (re-run analyze)");
        if (!recorded_fps && j.contains("fps") && j["fps"].is_number())
            recorded_fps = j["fps"].get<double>();
        frames.push_back(f);
        targets.push_back(target_from_json(j["target"], path));
        stats.push_back(std::move(j));
    }
    const temporal::Options t = parse_temporal(a, shot_fps(a, "", recorded_fps));
    const std::vector<temporal::Planned> planned = temporal::plan(targets, t, cut_indices(a, frames), frames);
    // Each adaptive look's exposure, with the same model and the shot's cuts
    std::map<std::string, std::vector<temporal::Target>> looks;
    for (size_t i = 0; i < stats.size(); ++i)
        if (stats[i].contains("looks") && stats[i]["looks"].is_object())
            for (auto it = stats[i]["looks"].begin(); it != stats[i]["looks"].end(); ++it) {
                auto& v = looks[it.key()];
                v.resize(stats.size());
                if (it.value().contains("exposure_stops") && it.value()["exposure_stops"].is_number())
                    v[i].exposure = it.value()["exposure_stops"].get<double>();
            }
    std::vector<size_t> cuts;
    for (size_t i = 0; i < planned.size(); ++i)
        if (planned[i].cut)
            cuts.push_back(i);
    temporal::Options lt = t;
    lt.cut_threshold = kInf;  // the shot's cuts, not each look's own
    std::map<std::string, std::vector<temporal::Planned>> look_plans;
    for (const auto& [name, v] : looks)
        look_plans[name] = temporal::plan(v, lt, cuts, frames);
    nlohmann::ordered_json j;
    j["format"] = "ocio-tonemap-plan";
    j["version"] = 1;
    j["operator"] = op["operator"];
    j["params"] = op["params"];
    j["temporal"] = temporal_json(t);
    nlohmann::ordered_json fr = nlohmann::ordered_json::array();
    for (size_t i = 0; i < frames.size(); ++i) {
        nlohmann::ordered_json e;
        e["frame"] = frames[i];
        e["cut"] = planned[i].cut;
        e["planned"] = target_json(planned[i].value);
        e["target"] = target_json(targets[i]);
        nlohmann::ordered_json lj = nlohmann::ordered_json::object();
        for (const auto& [name, p] : look_plans)
            lj[name] = json_number(p[i].value.exposure);
        e["looks"] = lj;
        fr.push_back(e);
    }
    j["frames"] = fr;
    // --write-grades DIR: DIR/<frame>/<look>_grade.clf, for OTM_GRADES=DIR/<frame> in stock hosts
    if (auto gdir = a.str("--write-grades")) {
        const LoadedConfig cfg = load_config(a);
        make_folder("--write-grades", *gdir);
        for (size_t i = 0; i < frames.size(); ++i) {
            const std::string fdir = (fs::path(*gdir) / std::to_string(frames[i])).string();
            make_folder("--write-grades", fdir);
            for (const auto& [name, p] : look_plans) {
                const double e = p[i].value.exposure;
                if (!std::isfinite(e))
                    continue;
                const LookDef look = recognise(cfg, name);
                const std::string desc = "Grade of look '" + name + "' for frame " + std::to_string(frames[i])
                                         + ": scale 2^" + fmt_num(e) + ", " + temporal::mode_name(t.mode)
                                         + " temporal adaptation by ocio-tonemap plan. Read through $" + kGradesVar + ".";
                tx.add((fs::path(fdir) / grade_file(look)).string(), inputs, false, "--write-grades")
                    .write(grade_clf_text(grade_transform(look, e, desc)));
            }
        }
    }
    plan_file.write(j.dump(2) + "\n");
    tx.commit();
    size_t ncuts = cuts.size();
    info("plan: " + std::to_string(frames.size()) + " frames (" + frames_text(frames) + "), "
         + temporal::mode_name(t.mode) + ", " + fmt_num(t.fps) + " fps, " + std::to_string(ncuts) + " cut"
         + (ncuts == 1 ? "" : "s") + " -> " + *out);
    return 0;
}

}  // namespace otm::cli
