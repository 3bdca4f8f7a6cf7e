// ocio-tonemap: Command demo: every built-in scene through every operator, and a contact sheet.
#include "cli/cli.h"

namespace otm::cli {

// Label a tile; returns false where no font is installed
bool label(OIIO::ImageBuf& buf, int x, int y, const std::string& text)
{
    const float white[3] = { 1, 1, 1 };
    return OIIO::ImageBufAlgo::render_text(buf, x, y, text, 14, "DejaVuSans", white,
                                           OIIO::ImageBufAlgo::TextAlignX::Left,
                                           OIIO::ImageBufAlgo::TextAlignY::Top, 1);
}

// Pastes the RGB of `tile`, resized to tw x th, into `sheet` with its top-left corner at (x, y)
void paste_tile(OIIO::ImageBuf& sheet, const Image& tile, int x, int y, int tw, int th)
{
    const OIIO::ImageBuf src(OIIO::ImageSpec(tile.width, tile.height, 4, OIIO::TypeDesc::FLOAT),
                             const_cast<float*>(tile.rgba.data()));
    OIIO::ImageBuf small;
    const bool resize = tw != tile.width || th != tile.height;
    if (resize && !OIIO::ImageBufAlgo::resize(small, src, "", 0, OIIO::ROI(0, tw, 0, th, 0, 1, 0, 4)))
        throw Error("contact sheet: cannot resize a tile (" + small.geterror() + ")");
    if (!OIIO::ImageBufAlgo::paste(sheet, x, y, 0, 0, resize ? small : src, OIIO::ROI(0, tw, 0, th, 0, 1, 0, 3)))
        throw Error("contact sheet: cannot paste a tile (" + sheet.geterror() + ")");
}

// The contact sheet's tile for a w x h frame: the frame itself up to 640 x 480, else scaled to fit
std::pair<int, int> sheet_tile(int w, int h)
{
    const double s = std::min({ 1.0, 640.0 / w, 480.0 / h });
    return { std::max(1, int(std::lround(w * s))), std::max(1, int(std::lround(h * s))) };
}

int cmd_demo(int argc, char** argv)
{
    Args a(argc, argv, 2, kDemoOwn, "demo");
    const std::string dir = a.str("--out").value_or("out");
    auto [w, h] = parse_size(a, 320, 240);
    check_frame_memory(a, w, h);
    make_folder("--out", dir);
    const auto [tw, th] = sheet_tile(w, h);
    const std::vector<LookDef> looks = all_looks();
    // The operators without an OCIO look (histogram adjustment: its curve is per image), at
    // their defaults after the looks
    std::vector<const Operator*> lookless;
    for (const Operator* op : operators())
        if (std::none_of(looks.begin(), looks.end(), [&](const LookDef& l) { return l.params.op == op->name(); }))
            lookless.push_back(op);
    const int pad = 22;
    // One row per scene and look, a row with the lecture's bloom on the lights scene, and a row
    // of global against local adaptation on the sunlit interior
    OIIO::ImageBuf sheet(OIIO::ImageSpec(int(looks.size() + lookless.size()) * tw, int(scene_list().size() + 2) * (th + pad), 3,
                                         OIIO::TypeDesc::FLOAT));
    OIIO::ImageBufAlgo::zero(sheet);
    bool labelled = true;
    int row = 0;
    for (const auto& scene : scene_list()) {
        const Image img = make_scene(scene.name, w, h);
        const Calibration cal = resolve_calibration(img, std::nullopt);
        int col = 0;
        for (const LookDef& look : looks) {
            const Display d = look.display_encoded ? Display::Gamma : Display::SRGB;
            ToneResult r = tonemap_image(img, look.params, d, cal);
            const std::string path = (fs::path(dir) / (scene.name + "_" + look.id + ".png")).string();
            WriteOptions wo;
            wo.write_alpha = false;
            write_image(path, r.image, wo);
            paste_tile(sheet, r.image, col * tw, row * (th + pad) + pad, tw, th);
            labelled = label(sheet, col * tw + 4, row * (th + pad) + 3, scene.name + " / " + look.name) && labelled;
            ++col;
        }
        for (const Operator* op : lookless) {
            const ToneResult r = tonemap_image(img, op->defaults(), Display::SRGB, cal);
            WriteOptions wo;
            wo.write_alpha = false;
            write_image((fs::path(dir) / (scene.name + "_" + op->name() + ".png")).string(), r.image, wo);
            paste_tile(sheet, r.image, col * tw, row * (th + pad) + pad, tw, th);
            labelled = label(sheet, col * tw + 4, row * (th + pad) + 3, scene.name + " / " + op->name()) && labelled;
            ++col;
        }
        ++row;
    }
    {
        const Image img = make_scene("lights", w, h);
        const LookDef& look = find_look("Photographic key 0.18");
        const Vec3 wts = luminance_weights(img.chromaticities);
        const ToneSetup setup = measure(img, look.params).setup;
        int col = 0;
        for (double r : { 0.0, 8.0, 32.0 }) {
            Image bloomed = img, out;
            if (r > 0) {
                BloomOptions bo;
                bo.radius = r;
                bo.mix = 0.3;  // the practical form: 30 % bloom over the image
                bloom(bloomed, img, bo, display_to_scene(setup));
            }
            apply_setup(out, bloomed, setup, wts, Display::SRGB, look.params.gamma);
            const std::string name = r > 0 ? "bloom_r" + fmt_num(r) : "bloom_none";
            WriteOptions wo;
            wo.write_alpha = false;
            write_image((fs::path(dir) / ("lights_" + name + ".png")).string(), out, wo);
            paste_tile(sheet, out, col * tw, row * (th + pad) + pad, tw, th);
            labelled = label(sheet, col * tw + 4, row * (th + pad) + 3,
                             "lights / " + (r > 0 ? "bloom r = " + fmt_num(r) + " px, mix 0.3" : std::string("no bloom")))
                       && labelled;
            ++col;
        }
    }
    ++row;
    {
        const Image img = make_scene("sunlit_interior", w, h);
        int col = 0;
        // Every operator with a local variant, global and local
        for (const Operator* op : operators())
            for (bool local : { false, true }) {
                if (!op->has_local())
                    continue;
                Pipeline pl;
                pl.tone = op->defaults();
                pl.tone.local = local;
                const PipelineResult r = run_pipeline(pl, Image(img));
                const std::string name = op->name() + (local ? "_local" : "_global");
                WriteOptions wo;
                wo.write_alpha = false;
                write_image((fs::path(dir) / ("sunlit_interior_" + name + ".png")).string(), r.tone.image, wo);
                paste_tile(sheet, r.tone.image, col * tw, row * (th + pad) + pad, tw, th);
                // An operator that is spatial by default (fattal) names its global form instead
                const bool spatial = op->spatial_by_default();
                labelled = label(sheet, col * tw + 4, row * (th + pad) + 3,
                                 "sunlit_interior / " + op->name()
                                     + (local ? (spatial ? "" : " --local") : (spatial ? " --global" : " global")))
                           && labelled;
                ++col;
            }
    }
    const std::string sheet_path = (fs::path(dir) / "contact_sheet.png").string();
    Image sheet_img = Image::make(sheet.spec().width, sheet.spec().height);
    if (!sheet.get_pixels(OIIO::ROI(0, sheet.spec().width, 0, sheet.spec().height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT,
                          sheet_img.rgba.data(), 4 * sizeof(float)))
        throw Error(sheet_path + ": cannot assemble the contact sheet (" + sheet.geterror() + ")");
    WriteOptions wo;
    wo.write_alpha = false;
    write_image(sheet_path, sheet_img, wo);
    std::printf("wrote %zu tone-mapped PNGs (%zu scenes x %zu looks and %zu %s without a look, 3 bloom radii, "
                "global and local adaptation) and the contact sheet:\n  %s\n",
                scene_list().size() * (looks.size() + lookless.size()) + 3
                    + 2 * size_t(std::count_if(operators().begin(), operators().end(),
                                               [](const Operator* op) { return op->has_local(); })),
                scene_list().size(), looks.size(), lookless.size(), lookless.size() == 1 ? "operator" : "operators",
                fs::absolute(sheet_path).string().c_str());
    if (!labelled)
        std::printf("  (no labels: install fonts-dejavu-core for them)\n");
    return 0;
}

}  // namespace otm::cli
