// ocio-tonemap: Shots: frame patterns, the stats folder, temporal options, analyze SEQ.
#include "cli/cli.h"

namespace otm::cli {

// A frame pattern IN, when the command was given one; the shot-only options are refused for a
// single image. A file that exists as named is a single image even with '#' or '%' in its name.
std::optional<FramePattern> sequence_input(const Args& a, const std::string& cmd)
{
    std::optional<FramePattern> p;
    std::error_code ec;
    if (a.positional.size() == 1 && !fs::is_regular_file(a.positional[0], ec))
        p = as_usage([&] { return parse_frame_pattern(a.positional[0], "IN"); });
    if (!p) {
        OptionTable only = concat(kShotOptions, { { "--stats-dir", "", "" }, { "--plan", "", "" } });
        if (cmd == "apply")
            only = concat(only, kTemporalOptions);
        for (const OptionSpec& s : only)
            if (a.has(s.flag) || a.flag(s.flag))
                throw UsageError(s.flag + ": only with a frame pattern IN (e.g. shot.%04d.exr or shot.####.exr)");
        if (cmd == "analyze")
            for (const OptionSpec& s : with_operator_options({ { "--operator", "", "" } }))
                if (s.flag != "--nits-per-unit" && s.flag != "--delta" && (a.has(s.flag) || a.flag(s.flag)))
                    throw UsageError(s.flag + ": only with a frame pattern IN and --stats-dir");
    }
    return p;
}


Shot resolve_shot(const Args& a, const FramePattern& p)
{
    Shot s{ p, {}, {} };
    if (auto spec = a.str("--frames"))
        s.frames = as_usage([&] { return parse_frame_list(*spec); });
    else {
        s.frames = scan_frames(p);
        if (s.frames.empty())
            throw Error(p.text + ": no files match the pattern; expected files such as " + frame_path(p, 1001)
                        + " (or give --frames)");
    }
    std::sort(s.frames.begin(), s.frames.end());
    std::vector<int> present, missing;
    std::error_code ec;
    for (int f : s.frames)
        (fs::is_regular_file(frame_path(p, f), ec) ? present : missing).push_back(f);
    if (!missing.empty()) {
        const std::string what = p.text + ": frame" + (missing.size() > 1 ? "s " : " ") + frames_text(missing)
                                 + " of " + frames_text(s.frames) + (missing.size() > 1 ? " are" : " is") + " missing";
        if (!a.flag("--skip-missing") || present.empty())
            throw Error(what + (present.empty() ? "" : "; use --skip-missing to skip them"));
        warn(what + ": skipped (--skip-missing)");
    }
    s.frames = present;
    for (int f : s.frames)
        s.files.push_back(frame_path(p, f));
    return s;
}

// --fps, else the first frame's framesPerSecond attribute, else 24
double shot_fps(const Args& a, const std::string& first_file, std::optional<double> recorded)
{
    if (auto v = a.num("--fps"))
        return *v;
    if (!first_file.empty())
        recorded = file_fps(first_file);
    return recorded && *recorded > 0 && *recorded <= temporal::kMaxFps ? *recorded : temporal::kDefaultFps;
}

temporal::Options parse_temporal(const Args& a, double fps)
{
    temporal::Options t;
    if (auto m = a.str("--temporal"); m && !temporal::parse_mode(*m, t.mode))
        throw UsageError("--temporal: unknown mode '" + *m + "'; expected " + temporal::mode_names().list());
    if (auto v = a.num("--adapt-up"))
        t.adapt_up = *v;
    if (auto v = a.num("--adapt-down"))
        t.adapt_down = *v;
    if (auto v = a.num("--cut-threshold"))
        t.cut_threshold = *v;
    t.fps = fps;
    as_usage([&] { temporal::validate(t); });
    return t;
}

// Indices into `frames` of the --cuts list's frames (frames not in the shot are ignored)
std::vector<size_t> cut_indices(const Args& a, const std::vector<int>& frames)
{
    std::vector<size_t> out;
    if (auto f = a.str("--cuts"))
        for (int c : read_cut_list(*f)) {
            const auto it = std::find(frames.begin(), frames.end(), c);
            if (it != frames.end())
                out.push_back(size_t(it - frames.begin()));
        }
    return out;
}

// A frame's statistics and targets: what apply measures, before the temporal model
ToneResult measure_frame(const Image& img, const Params& p)
{
    return measure(img, p);
}

void refuse_for_sequence(const Args& a, std::initializer_list<const char*> flags, const std::string& why)
{
    for (const char* f : flags)
        if (a.has(f) || a.flag(f))
            throw UsageError(std::string(f) + ": " + why);
}

int analyze_shot(const Args& a, const FramePattern& pattern)
{
    refuse_for_sequence(a, { "--look", "--write-grades" },
                        "not for a sequence; use 'plan DIR --write-grades DIR' for per-frame grades");
    Options o = parse_options(a);
    if (o.auto_operator)
        throw UsageError("--operator: auto is not available for a sequence (the operator must stay the same from "
                         "frame to frame); expected an operator name");
    const Shot shot = resolve_shot(a, pattern);
    const auto dir = a.str("--stats-dir");
    if (dir)
        make_folder("--stats-dir", *dir);
    OCIO::ConstConfigRcPtr config;
    try {
        config = load_config(a).config;
    } catch (const Error& e) {
        if (a.has("--config"))
            throw;
        warn(std::string(e.what()) + "; no looks measured");
    }
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    if (!dir && !a.flag("--json"))
        std::printf("%-8s %-14s %-14s %s\n", "frame", "log-average", "scale_stops", "(log2 of the scale)");
    for (size_t i = 0; i < shot.frames.size(); ++i) {
        const int f = shot.frames[i];
        const std::string& file = shot.files[i];
        const Image img = load(file, o.ws, o.ws_given, read_options(a));
        const ToneResult m = measure_frame(img, o.params);
        nlohmann::ordered_json looks = nlohmann::ordered_json::object();
        if (config)
            for (const LookGrade& g : measure_grades(config, img, o.params.nits_per_unit)) {
                // scale_stops, and for a look with a curve its operator's adaptive values (the curve)
                nlohmann::ordered_json e = target_json(look_target(g.look, g.adaptation));
                e["viewer_exposure_stops"] = json_number(g.viewer_exposure());
                looks[g.look.name] = e;
            }
        const nlohmann::ordered_json j = frame_stats_json(f, file, file_fps(file), o.params, m, looks);
        if (dir) {
            const std::string path = frame_stats_file(*dir, f);
            write_file_guarded(path, j.dump(2) + "\n", shot.files, "--stats-dir");
            info("frame " + std::to_string(f) + " (" + std::to_string(i + 1) + "/" + std::to_string(shot.frames.size())
                 + "): " + file + " -> " + path);
        } else if (a.flag("--json"))
            all.push_back(j);
        else
            std::printf("%-8d %-14.6g %+-14.6f\n", f, m.stats.log_average, temporal::target_of(m.setup, m.stats).exposure);
    }
    if (!dir && a.flag("--json"))
        std::cout << all.dump(2) << "\n";
    return 0;
}

}  // namespace otm::cli
