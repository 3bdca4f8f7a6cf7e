// ocio-tonemap: apply SEQ: per frame, with the temporal model, or from a plan.
#include "cli/cli.h"

#include <functional>
#include <map>
#include <set>
#include <sys/stat.h>

namespace otm::cli {

namespace {

// The causal step's time since the previous frame of the shot (s; 0 for its first frame)
double frame_dt(const Shot& shot, size_t i, double fps)
{
    return i ? (double(shot.frames[i]) - double(shot.frames[i - 1])) / fps : 0.0;
}

// A plan file (io/shot.h), by frame: the operator's planned values and each look's planned
// scale_stops. Throws otm::Error naming the file and the frame of a bad entry.
struct PlanFrames {
    nlohmann::json op;  // {"operator", "params"} it was planned for
    std::map<int, temporal::Target> planned;
    std::map<int, std::map<std::string, temporal::Target>> looks;
};

PlanFrames read_plan(const std::string& path)
{
    const nlohmann::json j = read_json_file(path, "--plan", "ocio-tonemap-plan");
    PlanFrames p;
    p.op = { { "operator", j.value("operator", "") }, { "params", j.value("params", nlohmann::json()) } };
    if (!j.contains("frames") || !j["frames"].is_array())
        throw Error("--plan: " + path + ": no frames array; expected the output of 'plan'");
    for (const auto& e : j["frames"]) {
        bool ok = e.is_object() && e.contains("frame") && e["frame"].is_number_integer();
        if (ok && e["frame"].is_number_unsigned())
            ok = e["frame"].get<uint64_t>() <= 2147483647ULL;
        else if (ok)
            ok = e["frame"].get<int64_t>() >= -2147483647LL && e["frame"].get<int64_t>() <= 2147483647LL;
        if (!ok)
            throw Error("--plan: " + path + ": a frame entry " + printable(e.dump(), 60)
                        + " has no frame number in -2147483647..2147483647");
        const int f = int(e["frame"].get<int64_t>());
        if (p.planned.count(f))
            throw Error("--plan: " + path + ": frame " + std::to_string(f) + " is planned twice");
        const std::string what = "--plan: " + path + ": frame " + std::to_string(f);
        p.planned[f] = target_from_json(e.value("planned", nlohmann::json()), what);
        auto& looks = p.looks[f];
        if (e.contains("looks") && e["looks"].is_object())
            for (const auto& [name, v] : e["looks"].items()) {
                if (!v.is_object() || !v.contains(temporal::kScaleStopsKey))
                    throw Error(what + ": looks: " + name + ": expected an object with " + temporal::kScaleStopsKey);
                looks[name] = target_from_json(v, what + ": looks: " + name);
            }
    }
    return p;
}

// Each of `frames`' values from a plan's (`planned` by frame); otm::Error naming the frames absent
template <class T>
std::vector<T> for_frames(const std::map<int, T>& planned, const std::vector<int>& frames, const std::string& path,
                          const std::string& of = "")
{
    std::vector<T> out;
    std::vector<int> absent;
    for (int f : frames) {
        const auto it = planned.find(f);
        if (it == planned.end())
            absent.push_back(f);
        else
            out.push_back(it->second);
    }
    if (!absent.empty()) {
        std::vector<int> has;
        for (const auto& kv : planned)
            has.push_back(kv.first);
        throw Error("--plan: " + path + ": no frame " + frames_text(absent) + of + "; it plans " + frames_text(has));
    }
    return out;
}

// Checks every output before the work: an output may be an input of this run only with --force
// (in place), never another frame of the input shot on disk (-o s.00%d0.exr writes frame 1's
// result over frame 10)
void check_outputs(const Shot& shot, const FramePattern& pattern, const FramePattern& out_pattern)
{
    std::map<std::pair<dev_t, ino_t>, int> others;  // the shot's other frames on disk, by file identity
    const std::set<int> mine(shot.frames.begin(), shot.frames.end());
    struct stat st;
    for (int g : scan_frames(pattern))
        if (!mine.count(g) && ::stat(frame_path(pattern, g).c_str(), &st) == 0)
            others.emplace(std::make_pair(st.st_dev, st.st_ino), g);
    for (int f : shot.frames) {
        const std::string target = frame_path(out_pattern, f);
        if (others.empty() || ::stat(target.c_str(), &st) != 0)
            continue;
        if (auto it = others.find({ st.st_dev, st.st_ino }); it != others.end())
            throw Error("-o: " + target + ": is frame " + std::to_string(it->second) + " of the input shot "
                        + pattern.text + ", outside this run's frames; choose another -o pattern");
    }
}

// apply SEQ --engine ocio --look NAME: the config's look on every frame through the plugin, its
// scale per frame, under the temporal model (the look's own scale_stops adapted, its own jumps
// the cuts; `plan` adapts each look with the operator's cuts), or from a plan's `looks` (the
// values `plan --write-grades` writes as grades)
void apply_shot_ocio(const Args& a, const Options& o, const Shot& shot, std::vector<OutputFile*>& outs,
                     const WriteOptions& frame_write, const std::vector<size_t>& cuts)
{
    const LoadedConfig cfg = load_config(a);
    const LookDef look = recognise(cfg, *a.str("--look"));  // given: check_ocio_options
    const std::string dst = ocio_display_space(look, o);
    plugin::LookProcessor lp(cfg.config, look.name, names::kSceneLinear, dst);
    const size_t n = shot.frames.size();
    // Where each frame's scale comes from
    std::vector<temporal::Target> planned;
    std::optional<temporal::Adapter> causal;
    std::string how = "per frame";
    // nothing measured: no target; a look with a curve: its nodes too
    auto frame_target = [&](const plugin::Adaptation& ad) { return look_target(look, ad); };
    // An error of one frame's measurement names the frame's file
    auto in_frame = [&](size_t i, const std::function<void()>& f) {
        try {
            f();
        } catch (const Error& e) {
            throw Error(shot.files[i] + ": " + e.what());
        }
    };
    auto load_frame = [&](size_t i) {
        Image img = load(shot.files[i], o.ws, o.ws_given, read_options(a));
        to_rec709(img);
        return img;
    };
    if (!lp.is_adaptive()) {
        how = "a gamma look: nothing to adapt";
        for (const char* f : { "--plan", "--temporal" })
            if (a.has(f))
                warn(std::string(f) + ": '" + look.name + "' is a gamma look, with nothing to adapt: ignored");
    } else if (auto plan_path = a.str("--plan")) {
        const PlanFrames p = read_plan(*plan_path);
        std::map<int, temporal::Target> mine;
        std::set<std::string> names;
        for (const auto& [f, looks] : p.looks)
            for (const auto& [name, target] : looks) {
                names.insert(name);
                if (name == look.name) {
                    if (std::isfinite(target.exposure))
                        plugin::check_dynamic_stops(target.exposure, "--plan: " + *plan_path + ": frame " + std::to_string(f)
                                                                         + ": looks: " + name + ": " + temporal::kScaleStopsKey);
                    mine[f] = target;
                }
            }
        if (mine.empty()) {
            std::string list;
            for (const std::string& n : names)
                list += (list.empty() ? "" : ", ") + n;
            throw Error("--plan: " + *plan_path + ": plans no look '" + look.name + "'; "
                        + (list.empty() ? std::string("it plans none (its stats folder was made without a config)")
                                        : "its looks: " + list));
        }
        planned = for_frames(mine, shot.frames, *plan_path, " for the look '" + look.name + "'");
        how = "plan " + *plan_path;
    } else {
        const temporal::Options t = parse_temporal(a, shot_fps(a, shot.files.front()));
        if (t.mode == temporal::Mode::Causal) {
            causal.emplace(t);
            how = "causal temporal adaptation, " + fmt_num(t.fps) + " fps";
        } else if (t.mode == temporal::Mode::Centered) {
            std::vector<temporal::Target> targets;
            for (size_t i = 0; i < n; ++i) {
                step("measuring frame " + std::to_string(shot.frames[i]));
                const plugin::Adaptation ad = plugin::measure(load_frame(i), look, o.params.nits_per_unit);
                in_frame(i, [&] { plugin::check_applicable(ad, look.name); });
                targets.push_back(frame_target(ad));
            }
            for (const temporal::Planned& pl : temporal::plan(targets, t, cuts, shot.frames))
                planned.push_back(pl.value);
            how = temporal::mode_name(t.mode) + " temporal adaptation, " + fmt_num(t.fps) + " fps";
        }
    }
    const std::set<size_t> listed_cuts(cuts.begin(), cuts.end());
    for (size_t i = 0; i < n; ++i) {
        Image img = load_frame(i);
        plugin::Adaptation ad;
        // A curve look whose values adapt is measured only: its processor is built once, below,
        // with the adapted curve (adapt() would build it first with the frame's own)
        const bool measure_only = lp.is_adaptive() && lp.has_curve() && (causal || !planned.empty());
        in_frame(i, [&] {
            if (measure_only) {
                ad = plugin::measure(img, look, o.params.nits_per_unit);
                plugin::check_applicable(ad, look.name);
            } else {
                ad = lp.adapt(img, o.params.nits_per_unit);  // the frame's own, as a single apply
            }
        });
        if (lp.is_adaptive()) {
            // The frame's own exposure (nothing measured: the grade alone), as adapt() sets it
            double stops = measure_only ? (ad.measured ? ad.exposure : lp.grade_exposure()) : lp.exposure();
            bool curve_set = !measure_only;
            std::optional<temporal::Target> adapted;
            if (causal) {
                const double dt = frame_dt(shot, i, causal->options().fps);
                adapted = causal->update(frame_target(ad), dt, listed_cuts.count(i));
            } else if (!planned.empty()) {
                adapted = planned[i];
            }
            if (adapted) {
                stops = adapted->exposure;
                // A look with a curve: the adapted curve, as plan --write-grades writes it
                if (lp.has_curve() && !adapted->values.empty()) {
                    ad.setup = look_setup(look, *adapted);
                    in_frame(i, [&] { lp.set_curve(ad.setup); });
                    curve_set = true;
                } else if (lp.has_curve() && !planned.empty()) {
                    throw Error("--plan: " + *a.str("--plan") + ": frame " + std::to_string(shot.frames[i])
                                + ": look '" + look.name + "' has no planned curve (made by an older version?); "
                                  "run analyze --stats-dir and plan again");
                }
            }
            if (!curve_set)  // nothing adapted: the frame's own curve (nothing measured: the grade's)
                in_frame(i, [&] {
                    if (ad.measured)
                        lp.set_curve(ad.setup);
                    else
                        lp.reset_curve();
                });
            if (!std::isfinite(stops))  // nothing measured yet: the grade alone
                stops = lp.grade_exposure();
            lp.set_exposure(stops);
            ad.setup.scale = std::exp2(stops);
        }
        step("applying '" + look.name + "' to " + shot.files[i]);
        lp.apply(img);
        plugin::LookProcessor::clip_to_display(img, o.params.gamut);
        WriteOptions w = frame_write;
        ocio_output(w, look, o, ad);
        write_output(*outs[i], img, w);
        info("frame " + std::to_string(shot.frames[i]) + " (" + std::to_string(i + 1) + "/" + std::to_string(n)
             + "): " + shot.files[i] + " -> " + outs[i]->target() + (lp.is_adaptive() ? ", scale " + fmt_num(lp.exposure()) + " stops" : std::string()));
    }
    info("ocio look '" + look.name + "' (" + names::kSceneLinear + " -> " + dst + "): " + std::to_string(n)
         + " frames, " + how);
}

}  // namespace

// apply SEQ -o OUTSEQ: per frame, or with the temporal model (two passes: measure every frame,
// plan, render), or from a plan (any chunk of a shot, as the whole-shot run renders it); with
// --engine ocio, through a look of the config
int apply_shot(const Args& a, const FramePattern& pattern)
{
    const auto out = a.str("-o");
    if (!out)
        throw UsageError("apply: -o OUT is required (a pattern, e.g. out.%04d.png or out.####.png)");
    const auto out_pattern = as_usage([&] { return parse_frame_pattern(*out, "-o"); });
    if (!out_pattern)
        throw UsageError("-o: " + *out + ": a sequence needs an output pattern, e.g. out.%04d.png or out.####.png");
    refuse_for_sequence(a, { "--report" }, "not available for a sequence");
    refuse_for_sequence(a, { "--auto-score" },
                        "not available for a sequence (one operator for the whole shot: score a frame with 'analyze FRAME --score' and give --operator)");
    const bool ocio = a.str("--engine").value_or("exact") == "ocio";
    if (!ocio)
        refuse_for_sequence(a, { "--look", "--config" }, "only with --engine ocio");
    Options o = parse_options(a);
    if (o.auto_operator)
        throw UsageError("--operator: auto is not available for a sequence (the operator must stay the same from "
                         "frame to frame); expected an operator name");
    if (ocio)
        check_ocio_options(a, o);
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
    check_outputs(shot, pattern, *out_pattern);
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
    if (ocio) {
        apply_shot_ocio(a, o, shot, outs, frame_write, cuts);
        tx.commit();
        return 0;
    }
    if (auto plan_path = a.str("--plan")) {
        const PlanFrames p = read_plan(*plan_path);
        const nlohmann::ordered_json mine = operator_json(o.params);
        if (nlohmann::json(mine) != p.op)
            // The options given do not match the file: a command-line mistake (exit 2)
            throw UsageError("--plan: " + *plan_path + ": planned for " + p.op.dump() + ", this command's operator is "
                        + nlohmann::json(mine).dump() + "; expected the options given to 'analyze --stats-dir'");
        planned = for_frames(p.planned, shot.frames, *plan_path);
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
            const double dt = frame_dt(shot, i, causal->options().fps);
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
