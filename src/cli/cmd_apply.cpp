// ocio-tonemap: Command apply: one frame, with the engine or the config (--engine ocio), whole or in bands.
#include "cli/cli.h"

namespace otm::cli {

void check_ocio_options(const Args& a, const Options& o)
{
    if (!a.has("--look"))
        throw UsageError("--look: required with --engine ocio; see 'ocio-tonemap list' for the looks");
    if (o.params.gamut == GamutPolicy::Scale || o.params.gamut == GamutPolicy::Desaturate)
        throw UsageError(std::string("--gamut: ") + gamut_names().name(o.params.gamut)
                    + " is not available with --engine ocio (an OCIO display clips each channel); expected clip "
                      "or none, or --engine exact");
    if (o.auto_operator)
        throw UsageError("--operator: auto is not available with --engine ocio; expected --look NAME");
    for (const char* b : { "--bloom-radius", "--bloom-method", "--bloom-mix", "--bloom-threshold" })
        if (a.has(b))
            throw UsageError(std::string(b) + ": not with --engine ocio (bloom is a spatial step OCIO cannot run); "
                             "expected --engine exact");
}

std::string ocio_display_space(const LookDef& look, const Options& o)
{
    // A look that encodes for the display itself sits under Display Linear
    const std::string dst = names::display_space(look.display_encoded ? Display::Linear : o.display, o.params.gamma);
    if (dst.empty())
        throw UsageError("--gamma: " + fmt_num(o.params.gamma)
                         + " has no display colour space in the config; expected 2.2 or 1.8 with --engine ocio");
    return dst;
}

void ocio_output(WriteOptions& w, const LookDef& look, const Options& o, const plugin::Adaptation& ad)
{
    w.chromaticities = rec709_chromaticities();
    w.display_referred = true;
    w.color_space = look.display_encoded ? "Gamma" + fmt_num(look.params.gamma)
                                         : display_color_space(o.display, o.params.gamma);
    ToneResult t;
    t.setup = ad.setup;
    t.stats = ad.stats;
    add_provenance(w, t, look.params);
    w.attributes.push_back({ "ocio-tonemap:look", look.name });
}

// --engine ocio: the config's look with the plugin's adaptive value
int apply_ocio(const Args& a, const Options& o, const std::string& in, OutputFile& out_file)
{
    const std::string out = out_file.target();
    check_ocio_options(a, o);
    const auto look_name = a.str("--look");
    const LoadedConfig cfg = load_config(a);
    const OCIO::ConstConfigRcPtr config = cfg.config;
    const LookDef look = recognise(cfg, *look_name);
    const std::string dst = ocio_display_space(look, o);
    Image img = load(in, o.ws, o.ws_given, read_options(a));
    to_rec709(img);
    plugin::LookProcessor lp(config, look.name, names::kSceneLinear, dst);
    const plugin::Adaptation ad = lp.adapt(img, o.params.nits_per_unit);
    lp.apply(img);
    plugin::LookProcessor::clip_to_display(img, o.params.gamut);
    WriteOptions w = write_options(a, o.depth, out);
    ocio_output(w, look, o, ad);
    write_output(out_file, img, w);
    out_file.commit();
    info("ocio look '" + look.name + "' (" + names::kSceneLinear + " -> " + dst + "): " + in + " -> " + out);
    info("  scale " + fmt_num(lp.exposure()) + " stops (dynamic exposure " + fmt_num(lp.dynamic_value()) + " + grade "
         + fmt_num(lp.grade_exposure()) + "); " + ad.setup.explain);
    if (const char* g = std::getenv(kGradesVar); g && *g && lp.is_adaptive())
        info("  " + std::string(kGradesVar) + " is set: the plugin's measurement replaces the grade " + lp.grade_path()
             + " (" + fmt_num(lp.grade_exposure()) + " stops)");
    return 0;
}

// `apply` on a frame above --max-memory: run_pipeline's steps in two reads of the file, a band
// of rows at a time (io/banded.h), into the same file the whole frame would give
int apply_in_bands(const Pipeline& pl, const std::string& in, const InputInfo& input, const Options& o,
                   const ReadOptions& ro, WriteOptions w, OutputTransaction& tx, OutputFile& image_file)
{
    step("reading " + in + " in bands");
    BandReader reader(in, ro);
    const Image& header = reader.header();
    const BandPrepare prepare = input_policy(in, input, header, o.ws, o.ws_given);
    report_layout(in, header);
    const BandPlan bands = plan_bands(pl, reader, in);
    const int rows = bands.rows;
    const uint64_t need = bands.working_bytes;
    step("measuring " + in);
    const ToneResult m = measure_banded(pl, reader, rows, prepare);
    display_output(w, pl, m);
    step("tone-mapping " + in);
    BandWriter writer(image_file, header, w);
    apply_banded(pl, m, reader, rows, prepare, writer);
    for (const std::string& n : writer.close())
        warn(n);
    if (g_progress)
        g_progress->done();
    tx.commit();
    info(operator_info(pl.tone.op).name() + ": " + in + " -> " + image_file.target());
    info("  " + m.setup.explain);
    info("  " + format_bytes(input.working_bytes) + " whole is above --max-memory " + format_bytes(max_memory())
         + ": read twice in bands of " + std::to_string(rows) + " rows (" + format_bytes(need) + ")");
    return 0;
}

int cmd_apply(int argc, char** argv)
{
    Args a(argc, argv, 2, apply_table(), "apply");
    if (const auto seq = sequence_input(a, "apply"))
        return apply_shot(a, *seq);
    const auto [in, out] = input_and_output(a, "apply");
    Options o = parse_options(a);
    if (a.flag("--auto-score") && !o.auto_operator)
        throw UsageError("--auto-score: only with --operator auto");
    if (a.has("--report") && !o.auto_operator)
        throw UsageError("--report: only with --operator auto");
    if (const std::string d = depth_problem(out, o.depth); !d.empty())
        throw UsageError(d);
    WriteOptions w = write_options(a, o.depth, out);
    // Every output is checked before the work, and committed together after it
    OutputTransaction tx;
    OutputFile& image_file = tx.add(out, { in }, a.flag("--force"));
    OutputFile* report_file = a.has("--report") ? &tx.add(*a.str("--report"), { in }, false, "--report") : nullptr;
    if (a.str("--engine").value_or("exact") == "ocio")
        return apply_ocio(a, o, in, image_file);
    if (a.has("--look") || a.has("--config"))
        throw UsageError(std::string(a.has("--look") ? "--look" : "--config") + ": only with --engine ocio");
    if (a.has("--bloom-radius") == false)
        for (const char* b : { "--bloom-method", "--bloom-mix", "--bloom-threshold" })
            if (a.has(b))
                throw UsageError(std::string(b) + ": only with --bloom-radius R");
    // Choose the pipeline: the options given, or what the scene's statistics call for
    Pipeline pl;
    pl.tone = o.params;
    pl.display = o.display;
    if (a.has("--bloom-radius"))
        pl.bloom = parse_bloom(a, "--bloom-");
    // A frame above --max-memory is tone-mapped in bands, where no step needs it whole
    if (const InputInfo input = preflight_input(in, false); input.working_bytes > max_memory()) {
        const std::string why = o.auto_operator ? "--operator auto (its policy measures the whole frame)"
                                                : banded_obstacle(pl);
        if (!why.empty())
            throw Error(memory_limit_error(in, input) + "; a frame above the limit is tone-mapped in bands, but not with "
                        + why);
        return apply_in_bands(pl, in, input, o, read_options(a), w, tx, image_file);
    }
    Image img = load(in, o.ws, o.ws_given, read_options(a));
    std::optional<Recommendation> rec;
    std::optional<ToneResult> measured;  // auto has measured the scene already
    const char* prefix = "";
    if (o.auto_operator) {
        std::optional<ScoredAuto> scored;
        if (a.flag("--auto-score")) {
            step("scoring every operator on " + in);
            scored = scored_auto(img, o.params, o.auto_given);
            rec = scored->rec;
            rec->decisions.push_back(scored->decision);
        } else {
            rec = recommend(img, o.params.nits_per_unit, o.params.delta);
            rec->decisions.push_back({ "quality", "not scored",
                                       "the statistics decide (one tone map); --auto-score scores every operator (TMQI, "
                                       "about 10 tone maps) and takes the best within "
                                           + fmt_num(kAutoScoreMargin) });
        }
        for (const Decision& d : rec->decisions) {
            char line[512];
            std::snprintf(line, sizeof line, "auto: %-10s %-12s %s", d.name.c_str(), d.value.c_str(), d.reason.c_str());
            info(line);
        }
        const Params t = scored ? scored->pipeline().tone : auto_params(*rec, o.params, o.auto_given);
        pl.tone = t;
        if (scored && !o.display_given)
            pl.display = scored->pipeline().display;
        if (rec->bloom && !pl.bloom) {
            BloomOptions bo = rec->bloom_options;
            bo.progress = step_fraction();
            pl.bloom = bo;
        }
        // Its statistics and setup serve the pipeline where it runs the statistics' pick (the
        // user's options above change neither, but for the gamut policy the setup carries)
        if (!scored || scored->chosen == 0) {
            measured = ToneResult{ {}, rec->stats, rec->setup, rec->calibration, luminance_weights(img.chromaticities) };
            measured->setup.gamut = t.gamut;
        }
        prefix = "auto: ";
    }
    step("tone-mapping " + in);
    const PipelineResult r = run_pipeline(pl, std::move(img), measured ? &*measured : nullptr);
    for (const std::string& line : r.log)
        info(prefix + line);
    display_output(w, pl, r.tone);
    write_output(image_file, r.tone.image, w);
    if (report_file)
        report_file->write(rec->json());
    tx.commit();
    if (o.auto_operator) {
        info("auto (" + operator_info(pl.tone.op).name() + "): " + in + " -> " + out);
        return 0;
    }
    info(operator_info(pl.tone.op).name() + ": " + in + " -> " + out);
    info("  " + r.tone.setup.explain);
    return 0;
}

}  // namespace otm::cli
