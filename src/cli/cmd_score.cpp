// ocio-tonemap: Command score, the tone-mapped image quality index (metrics/tmqi.h).
#include "cli/cli.h"

namespace otm::cli {

int cmd_score(int argc, char** argv)
{
    Args a(argc, argv, 2, kScoreOwn, "score");
    if (a.positional.size() != 2)
        throw UsageError("score: expected HDR and LDR (the scene and its tone-mapped image), got "
                         + std::to_string(a.positional.size()) + " files");
    const std::string& hdr_path = a.positional[0];
    const std::string& ldr_path = a.positional[1];
    WorkingSpace ws = WorkingSpace::Rec709;
    if (auto t = a.str("--working-space")) {
        const auto w = parse_working_space(*t);
        if (!w)
            throw UsageError("--working-space: unknown space '" + *t + "'; expected " + working_space_names().list());
        ws = *w;
    }
    // Step 1: the scene, as every command reads it (its primaries give its luminance)
    const Image hdr = load(hdr_path, ws, a.has("--working-space"), read_options(a));
    // Step 2: the tone-mapped image's code values, not decoded: TMQI scores what the display shows
    step("reading " + ldr_path);
    const InputInfo li = preflight_input(ldr_path);
    if (!li.integer_samples)
        throw Error(ldr_path + ": TMQI scores a display-encoded image of 8- or 16-bit samples (PNG, TIFF, JPEG, ...); "
                    "this file holds floating-point samples");
    // The colour as the file holds it, not multiplied by its alpha: the scores ignore alpha, as
    // the authors' code does
    ReadOptions lro;
    lro.unassociated_alpha = true;
    const Image ldr = read_preflighted_image(ldr_path, lro);
    if (ldr.width != hdr.width || ldr.height != hdr.height)
        throw Error(ldr_path + ": " + std::to_string(ldr.width) + " x " + std::to_string(ldr.height)
                    + " pixels, but " + hdr_path + " has " + std::to_string(hdr.width) + " x "
                    + std::to_string(hdr.height) + "; TMQI compares images of one size");
    if (hdr.width < kTmqiWindow || hdr.height < kTmqiWindow)
        throw Error(hdr_path + ": " + std::to_string(hdr.width) + " x " + std::to_string(hdr.height)
                    + " pixels; TMQI needs at least " + std::to_string(kTmqiWindow) + " x "
                    + std::to_string(kTmqiWindow) + " (its window)");
    // Step 3: the index
    step("scoring " + ldr_path);
    const TmqiResult r = tmqi(hdr, ldr);
    if (r.nan_count || r.inf_count)
        warn(hdr_path + ": " + std::to_string(r.nan_count) + " NaN and " + std::to_string(r.inf_count)
             + " infinite pixels scored as the engine takes them (NaN as 0, +Inf as the brightest finite luminance)");
    if (a.flag("--json")) {
        nlohmann::ordered_json j;
        j["hdr"] = hdr_path;
        j["ldr"] = ldr_path;
        j["width"] = r.width;
        j["height"] = r.height;
        merge_json(j, tmqi_json(r, true));
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    std::printf("%s against %s (%d x %d)\n", ldr_path.c_str(), hdr_path.c_str(), r.width, r.height);
    std::printf("  TMQI Q                 %.6f  (Yeganeh & Wang 2013; 0..1, higher is better)\n", r.q);
    std::printf("  structural fidelity S  %.6f  (scales, fine to coarse: %.4f %.4f %.4f %.4f %.4f)\n", r.s,
                r.s_local[0], r.s_local[1], r.s_local[2], r.s_local[3], r.s_local[4]);
    std::printf("  naturalness N          %.6f  (mean brightness %.2f of 255, mean block contrast %.2f)\n", r.n,
                r.brightness, r.contrast);
    return 0;
}

}  // namespace otm::cli
