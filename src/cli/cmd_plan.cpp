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
    StatsFolder shot = list_stats_folder(dir);
    OutputTransaction tx;
    const std::vector<std::string>& inputs = shot.files;
    OutputFile& plan_file = tx.add(*out, inputs, false, "-o");
    read_stats_folder(shot, dir);
    const std::vector<int>& frames = shot.frames;
    const temporal::Options t = parse_temporal(a, shot_fps(a, "", shot.recorded_fps));
    const ShotPlan plan = plan_shot(shot, t, cut_indices(a, frames));
    const nlohmann::ordered_json j = plan_json(shot, plan);
    // --write-grades DIR: DIR/<frame>/<look>_grade.clf (and <look>_curve.clf), for
    // OTM_GRADES=DIR/<frame> in stock hosts
    if (auto gdir = a.str("--write-grades")) {
        const LoadedConfig cfg = load_config(a);
        // Step 1: every look the statistics name, recognised in the config before any folder is made
        std::map<std::string, LookDef> defs;
        for (const auto& [name, p] : plan.looks) {
            try {
                defs.emplace(name, recognise(cfg, name));
            } catch (const Error& e) {
                std::string why = e.what();
                if (why.rfind("--look: ", 0) == 0)
                    why = why.substr(8);
                throw Error(dir + ": the statistics files measure the look '" + name + "', but " + cfg.path + " ("
                            + cfg.source + ") cannot give its grade: " + why
                            + "; give the --config the statistics were made with");
            }
        }
        // Step 2: the grades, one folder per frame
        make_folder("--write-grades", *gdir);
        for (size_t i = 0; i < frames.size(); ++i) {
            const std::string fdir = (fs::path(*gdir) / std::to_string(frames[i])).string();
            make_folder("--write-grades", fdir);
            for (const auto& [name, p] : plan.looks) {
                const double e = p[i].value.exposure;
                if (!std::isfinite(e))
                    continue;
                const LookDef& look = defs.at(name);
                const std::string desc = "Grade of look '" + name + "' for frame " + std::to_string(frames[i])
                                         + ": scale 2^" + fmt_num(e) + ", " + temporal::mode_name(t.mode)
                                         + " temporal adaptation by ocio-tonemap plan. Read through $" + kGradesVar + ".";
                tx.add((fs::path(fdir) / grade_file(look)).string(), inputs, false, "--write-grades")
                    .write(grade_clf_text(grade_transform(look, e, desc)));
                // A look with a curve: the frame's planned curve, node by node under the same model
                if (has_curve_grade(look)) {
                    if (p[i].value.values.empty())
                        throw Error(dir + ": frame " + std::to_string(frames[i]) + ": the statistics of look '" + name
                                    + "' carry no curve (made by an older version?); run analyze --stats-dir again");
                    const std::string cdesc = "Curve of look '" + name + "' for frame " + std::to_string(frames[i])
                                              + ", " + temporal::mode_name(t.mode)
                                              + " temporal adaptation by ocio-tonemap plan. Read through $" + kGradesVar + ".";
                    tx.add((fs::path(fdir) / curve_grade_file(look)).string(), inputs, false, "--write-grades")
                        .write(grade_clf_text(curve_grade_transform(look, look_setup(look, p[i].value), kCurveGradeNodes, cdesc)));
                }
            }
        }
    }
    plan_file.write(j.dump(2) + "\n");
    tx.commit();
    const size_t ncuts = plan.cuts.size();
    info("plan: " + std::to_string(frames.size()) + " frames (" + frames_text(frames) + "), "
         + temporal::mode_name(t.mode) + ", " + fmt_num(t.fps) + " fps, " + std::to_string(ncuts) + " cut"
         + (ncuts == 1 ? "" : "s") + " -> " + *out);
    return 0;
}

}  // namespace otm::cli
