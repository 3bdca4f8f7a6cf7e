// ocio-tonemap: Command analyze.
#include "cli/cli.h"

namespace otm::cli {

namespace {

// A per-image curve for analyze --json: how it was resolved, its adaptive values as the frame-stats
// files carry them, and the curve itself, display-linear at every 1/8 stop of scene luminance
// (cd/m^2) where it is strictly between black and white, and one step beyond each end
nlohmann::ordered_json curve_json(const ToneSetup& t, const Calibration& cal)
{
    nlohmann::ordered_json j;
    j["explain"] = t.explain;
    j["scale"] = json_number(t.scale);
    temporal::Target target;
    target.exposure = exposure_for_scale(t.scale);
    target.values = t.op->adaptive_values(t);
    j["adaptive"] = target_json(target);
    const double lo = t.inverse_curve(1e-9), hi = t.inverse_curve(1.0);
    nlohmann::ordered_json pts = nlohmann::ordered_json::array();
    if (lo > 0 && std::isfinite(hi) && hi > lo) {
        const double nits_per_L = cal.nits_per_unit / t.scale;
        for (double e = std::floor(8 * std::log2(lo)) - 1; e <= std::ceil(8 * std::log2(hi)) + 1; ++e) {
            const double L = std::exp2(e / 8);
            pts.push_back({ json_number(L * nits_per_L), json_number(t.curve(L)) });
        }
    }
    j["scene_nits_and_display"] = pts;
    return j;
}

}  // namespace

int cmd_analyze(int argc, char** argv)
{
    Args a(argc, argv, 2, analyze_table(), "analyze");
    if (const auto seq = sequence_input(a, "analyze"))
        return analyze_shot(a, *seq);
    if (a.positional.size() != 1)
        throw UsageError("analyze: expected one input file, got " + std::to_string(a.positional.size()));
    Options o = parse_options(a);
    const Image img = load(a.positional[0], o.ws, o.ws_given, read_options(a));
    const Recommendation rec = recommend(img, o.params.nits_per_unit, o.params.delta);
    const ImageStats& s = rec.stats;
    const std::optional<FileInfo> fi = file_info(img);
    // --look first: a wrong look or config fails before anything is printed
    const nlohmann::ordered_json look = a.has("--look") ? look_json(a, o, img) : nlohmann::ordered_json();
    // Each adaptive look of the config, as the plugin measures it (grades.h)
    // (an explicit --config must load; a $OCIO that does not only loses the looks, with a warning)
    std::vector<LookGrade> grades;
    try {
        grades = measure_grades(load_config(a).config, img, o.params.nits_per_unit);
    } catch (const Error& e) {
        if (a.has("--config") || a.has("--write-grades"))
            throw;
        warn(std::string(e.what()) + "; no looks measured");
    }
    std::fputs(primaries_warning(a.positional[0], img, std::nullopt, true).c_str(), stderr);
    // Every operator and auto, scored (engine/quality.h)
    std::optional<ScoredAuto> scored;
    if (a.flag("--score")) {
        step("scoring every operator on " + a.positional[0]);
        scored = scored_auto(img, o.params);
    }
    // The operators whose curve is the image's own (histogram adjustment), at their defaults
    std::vector<ToneSetup> curves;
    for (const Operator* op : operators())
        if (op->per_image_curve()) {
            Params p = op->defaults();
            p.nits_per_unit = o.params.nits_per_unit;
            curves.push_back(resolve_setup(p, img, s, rec.calibration, 0));
        }
    if (auto dir = a.str("--write-grades"))
        for (const std::string& f : write_grades(*dir, grades, a.positional[0]))
            info("wrote " + f);
    if (a.flag("--json")) {
        nlohmann::ordered_json j = stats_json(s, rec.figures);
        if (fi) {
            nlohmann::ordered_json f;
            f["part"] = fi->part;
            f["parts"] = fi->parts;
            f["part_name"] = fi->part_name;
            f["view"] = fi->view;
            f["data_window"] = { fi->data_x, fi->data_y, fi->data_width, fi->data_height };
            f["display_window"] = { fi->display_x, fi->display_y, fi->display_width, fi->display_height };
            f["colour_channels"] = fi->color_channels;
            f["passthrough_channels"] = fi->passthrough_channels;
            f["pixel_type"] = fi->pixel_type;
            f["compression"] = fi->compression;
            f["tile_size"] = { fi->tile_width, fi->tile_height };
            f["mip_levels"] = fi->mip_levels;
            f["attribute_count"] = fi->attribute_count;
            f["notes"] = fi->notes;
            j["file"] = f;
        }
        j["recommendation"] = rec.to_json();
        if (a.has("--look"))
            j["look"] = look;
        nlohmann::ordered_json looks = nlohmann::ordered_json::object();
        for (const LookGrade& g : grades)
            looks[g.look.name] = { { "viewer_exposure_stops", json_number(g.viewer_exposure()) },
                                   { temporal::kScaleStopsKey, json_number(g.adaptation.exposure) },
                                   { "scale", json_number(g.adaptation.setup.scale) },
                                   { "neutral_scale_stops", json_number(g.default_exposure) },
                                   { "grade_file", grade_file(g.look) },
                                   { "curve_file", has_curve_grade(g.look) ? nlohmann::ordered_json(curve_grade_file(g.look))
                                                                           : nlohmann::ordered_json() } };
        j["looks"] = looks;
        nlohmann::ordered_json cj = nlohmann::ordered_json::object();
        for (const ToneSetup& t : curves)
            cj[t.op->name()] = curve_json(t, rec.calibration);
        j["curves"] = cj;
        if (scored) {
            nlohmann::ordered_json v = nlohmann::ordered_json::array();
            for (const OperatorScore& sc : scored->candidates) {
                nlohmann::ordered_json e;
                e["label"] = sc.label;
                e["operator"] = sc.pipeline.tone.op;
                e["local"] = sc.pipeline.tone.local;
                e["bloom"] = sc.pipeline.bloom.has_value();
                merge_json(e, tmqi_json(sc.tmqi));
                e["seconds"] = json_number(sc.seconds);
                v.push_back(e);
            }
            j["scores"] = v;
            j["scored_auto"] = { { "label", scored->candidates[scored->chosen].label },
                                 { "tmqi", json_number(scored->candidates[scored->chosen].tmqi.q) },
                                 { "reason", scored->decision.reason } };
        }
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    const Calibration& cal = rec.calibration;
    std::printf("%s: %d x %d, %s\n", a.positional[0].c_str(), s.width, s.height, img.source_format.c_str());
    if (fi)
        for (const std::string& l : layout_lines(*fi))
            std::printf("  %s\n", l.c_str());
    std::printf("  log-average   %g (delta %g), %g cd/m^2 (%s)\n", s.log_average, s.delta,
                s.log_average * cal.nits_per_unit, cal.source.c_str());
    std::printf("  min / max     %g / %g (positive finite luminance)\n", s.min, s.max);
    std::printf("  p1 p50 p99    %g %g %g; p99.9 %g\n", s.p1, s.p50, s.p99, s.p999);
    std::printf("  range         %.2f stops, %.2f orders (robust p1..p99: %.2f stops)\n", s.dynamic_range_stops(),
                s.dynamic_range_orders(), s.robust_range_stops());
    std::printf("  NaN %llu, Inf %llu, Y<=0 %llu, negative channel %llu (of %llu pixels)\n",
                (unsigned long long)s.nan_count, (unsigned long long)s.inf_count,
                (unsigned long long)s.nonpositive_count, (unsigned long long)s.negative_channel_count,
                (unsigned long long)s.pixel_count);
    for (const Figure& f : rec.figures)
        std::printf("  %-13s %g (%s)\n", f.key.c_str(), f.value, f.label.c_str());
    std::printf("recommendation (apply --operator auto):\n");
    for (const Decision& d : rec.decisions)
        std::printf("  %-10s %-12s %s\n", d.name.c_str(), d.value.c_str(), d.reason.c_str());
    if (a.has("--look"))
        std::printf("look '%s' (%s): viewer exposure %.17g stops\n", look["name"].get<std::string>().c_str(),
                    look["operator"].get<std::string>().c_str(), look["viewer_exposure_stops"].get<double>());
    std::printf("adaptive looks in OCIO hosts (viewer exposure with the neutral grades, or OTM_GRADES=DIR of "
                "analyze --write-grades DIR):\n");
    for (const LookGrade& g : grades)
        std::printf("  %-30s viewer exposure %+.4f stops  (scale %g, scale_stops %+.4f)%s\n", g.look.name.c_str(),
                    g.viewer_exposure(), g.adaptation.setup.scale, g.adaptation.exposure,
                    has_curve_grade(g.look) ? "; its curve is the image's own: only through the grade files or the "
                                              "plugin (an exposure alone keeps the neutral curve)"
                                            : "");
    if (!curves.empty())
        std::printf("image-adaptive curves (apply --operator NAME, at its defaults):\n");
    for (const ToneSetup& t : curves)
        std::printf("  %-8s %s\n", t.op->name().c_str(), t.explain.c_str());
    if (scored) {
        std::printf("quality (TMQI of the 8-bit result against this image; Q, S, N in 0..1, higher is better) and time:\n");
        for (const OperatorScore& sc : scored->candidates)
            std::printf("  %-32s Q %.4f  S %.4f  N %.4f  %7.3f s\n", sc.label.c_str(), sc.tmqi.q, sc.tmqi.s,
                        sc.tmqi.n, sc.seconds);
        std::printf("apply --operator auto --auto-score: %s (%s)\n", scored->candidates[scored->chosen].label.c_str(),
                    scored->decision.reason.c_str());
    }
    return 0;
}

// $OCIO; else the installed config beside this executable (PREFIX/bin/ocio-tonemap ->

}  // namespace otm::cli
