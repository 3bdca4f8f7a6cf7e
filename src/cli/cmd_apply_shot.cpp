// ocio-tonemap: apply SEQ: per frame, with the temporal model, or from a plan.
#include "cli/cli.h"

#include <map>
#include <set>
#include <sys/stat.h>

namespace otm::cli {

// apply SEQ -o OUTSEQ: per frame, or with the temporal model (two passes: measure every frame,
// plan, render), or from a plan (any chunk of a shot, as the whole-shot run renders it)
int apply_shot(const Args& a, const FramePattern& pattern)
{
    const auto out = a.str("-o");
    if (!out)
        throw UsageError("apply: -o OUT is required (a pattern, e.g. out.%04d.png or out.####.png)");
    const auto out_pattern = as_usage([&] { return parse_frame_pattern(*out, "-o"); });
    if (!out_pattern)
        throw UsageError("-o: " + *out + ": a sequence needs an output pattern, e.g. out.%04d.png or out.####.png");
    refuse_for_sequence(a, { "--report", "--look", "--config" }, "not available for a sequence");
    refuse_for_sequence(a, { "--auto-score" },
                        "not available for a sequence (one operator for the whole shot: score a frame with 'analyze FRAME --score' and give --operator)");
    if (a.str("--engine").value_or("exact") != "exact")
        throw UsageError("--engine: " + *a.str("--engine") + " is not available for a sequence; expected exact");
    Options o = parse_options(a);
    if (o.auto_operator)
        throw UsageError("--operator: auto is not available for a sequence (the operator must stay the same from "
                         "frame to frame); expected an operator name");
    if (!a.has("--bloom-radius"))
        refuse_for_sequence(a, { "--bloom-method", "--bloom-mix", "--bloom-threshold" }, "only with --bloom-radius R");
    if (a.has("--plan"))
        refuse_for_sequence(a, { "--temporal", "--adapt-up", "--adapt-down", "--cut-threshold", "--cuts", "--fps" },
                            "not with --plan (the plan holds the temporal model's result)");
    const Shot shot = resolve_shot(a, pattern);
    const std::string first_out = frame_path(*out_pattern, shot.frames.front());
    if (const std::string d = depth_problem(first_out, o.depth); !d.empty())
        throw UsageError(d);
    const WriteOptions frame_write = write_options(a, o.depth, first_out);
    Pipeline pl;
    pl.tone = o.params;
    pl.display = o.display;
    if (a.has("--bloom-radius"))
        pl.bloom = parse_bloom(a, "--bloom-");
    // Every output is checked before the work, and all are committed together after it
    // An output may be an input of this run only with --force (in place); never another frame of
    // the input shot on disk (-o s.00%d0.exr writes frame 1's result over frame 10)
    {
        std::map<std::pair<dev_t, ino_t>, int> others;  // the shot's other frames on disk, by file identity
        const std::set<int> mine(shot.frames.begin(), shot.frames.end());
        struct stat st;
        for (int g : scan_frames(pattern))
            if (!mine.count(g) && ::stat(frame_path(pattern, g).c_str(), &st) == 0)
                others.emplace(std::make_pair(st.st_dev, st.st_ino), g);
        for (int f : shot.frames) {
            const std::string target = frame_path(*out_pattern, f);
            if (others.empty() || ::stat(target.c_str(), &st) != 0)
                continue;
            if (auto it = others.find({ st.st_dev, st.st_ino }); it != others.end())
                throw Error("-o: " + target + ": is frame " + std::to_string(it->second) + " of the input shot "
                            + pattern.text + ", outside this run's frames; choose another -o pattern");
        }
    }
    OutputTransaction tx;
    std::vector<OutputFile*> outs;
    for (int f : shot.frames)
        outs.push_back(&tx.add(frame_path(*out_pattern, f), shot.files, a.flag("--force")));
    const size_t n = shot.frames.size();
    const std::vector<size_t> cuts = a.has("--plan") ? std::vector<size_t>{} : cut_indices(a, shot.frames);
    std::vector<temporal::Target> planned;
    std::optional<temporal::Adapter> causal;
    std::map<size_t, bool> listed_cuts;
    std::string how = "per frame";
    if (auto plan_path = a.str("--plan")) {
        const nlohmann::json j = read_json_file(*plan_path, "--plan", "ocio-tonemap-plan");
        const nlohmann::ordered_json mine = operator_json(o.params);
        const nlohmann::json theirs = { { "operator", j.value("operator", "") },
                                        { "params", j.value("params", nlohmann::json()) } };
        if (nlohmann::json(mine) != theirs)
            // The options given do not match the file: a command-line mistake (exit 2)
            throw UsageError("--plan: " + *plan_path + ": planned for " + theirs.dump() + ", this command's operator is "
                        + nlohmann::json(mine).dump() + "; expected the options given to 'analyze --stats-dir'");
        std::map<int, temporal::Target> by_frame;
        if (!j.contains("frames") || !j["frames"].is_array())
            throw Error("--plan: " + *plan_path + ": no frames array; expected the output of 'plan'");
        for (const auto& e : j["frames"]) {
            bool ok = e.is_object() && e.contains("frame") && e["frame"].is_number_integer();
            if (ok && e["frame"].is_number_unsigned())
                ok = e["frame"].get<uint64_t>() <= 2147483647ULL;
            else if (ok)
                ok = e["frame"].get<int64_t>() >= -2147483647LL && e["frame"].get<int64_t>() <= 2147483647LL;
            if (!ok)
                throw Error("--plan: " + *plan_path + ": a frame entry " + printable(e.dump(), 60)
                            + " has no frame number in -2147483647..2147483647");
            const int f = int(e["frame"].get<int64_t>());
            if (by_frame.count(f))
                throw Error("--plan: " + *plan_path + ": frame " + std::to_string(f) + " is planned twice");
            by_frame[f] = target_from_json(e.value("planned", nlohmann::json()),
                                           "--plan: " + *plan_path + ": frame " + std::to_string(f));
        }
        std::vector<int> absent;
        for (int f : shot.frames) {
            const auto it = by_frame.find(f);
            if (it == by_frame.end())
                absent.push_back(f);
            else
                planned.push_back(it->second);
        }
        if (!absent.empty())
            throw Error("--plan: " + *plan_path + ": no frame " + frames_text(absent) + "; it plans "
                        + frames_text([&] { std::vector<int> v; for (auto& kv : by_frame) v.push_back(kv.first); return v; }()));
        how = "plan " + *plan_path;
    } else {
        const temporal::Options t = parse_temporal(a, shot_fps(a, shot.files.front()));
        if (t.mode == temporal::Mode::Causal) {
            // One pass: the streaming adapter, as plan()'s forward pass runs it
            causal.emplace(t);
            for (size_t c : cuts)
                listed_cuts[c] = true;
            how = "causal temporal adaptation, " + fmt_num(t.fps) + " fps";
        } else if (t.mode == temporal::Mode::Centered) {
            std::vector<temporal::Target> targets;
            for (size_t i = 0; i < n; ++i) {
                step("measuring frame " + std::to_string(shot.frames[i]));
                const Image img = load(shot.files[i], o.ws, o.ws_given, read_options(a));
                const ToneResult m = measure_frame(img, pl.tone);
                targets.push_back(temporal::target_of(m.setup, m.stats));
                info("measured frame " + std::to_string(shot.frames[i]) + " (" + std::to_string(i + 1) + "/"
                     + std::to_string(n) + "): scale target " + fmt_num(targets.back().exposure) + " stops");
            }
            for (const temporal::Planned& p : temporal::plan(targets, t, cuts, shot.frames))
                planned.push_back(p.value);
            how = temporal::mode_name(t.mode) + " temporal adaptation, " + fmt_num(t.fps) + " fps";
        }
    }
    for (size_t i = 0; i < n; ++i) {
        Image img = load(shot.files[i], o.ws, o.ws_given, read_options(a));
        ToneResult m = measure_frame(img, pl.tone);
        if (causal) {
            const double dt = i ? (double(shot.frames[i]) - double(shot.frames[i - 1])) / causal->options().fps : 0.0;
            temporal::apply_target(m.setup, causal->update(temporal::target_of(m.setup, m.stats), dt, listed_cuts.count(i)));
        } else if (!planned.empty())
            temporal::apply_target(m.setup, planned[i]);
        step("tone-mapping " + shot.files[i]);
        const PipelineResult r = run_pipeline(pl, std::move(img), &m);
        for (const std::string& line : r.log)
            info(line);
        WriteOptions w = frame_write;
        display_output(w, pl, r.tone);
        write_output(*outs[i], r.tone.image, w);
        info("frame " + std::to_string(shot.frames[i]) + " (" + std::to_string(i + 1) + "/" + std::to_string(n)
             + "): " + shot.files[i] + " -> " + outs[i]->target() + ", scale " + fmt_num(std::log2(r.tone.setup.scale))
             + " stops");
    }
    tx.commit();
    info(operator_info(pl.tone.op).name() + ": " + std::to_string(n) + " frames, " + how + ": " + pattern.text + " -> "
         + *out);
    return 0;
}

}  // namespace otm::cli
