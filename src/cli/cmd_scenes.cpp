// ocio-tonemap: Commands list and scenes.
#include "cli/cli.h"

namespace otm::cli {

int cmd_list(int, char**)
{
    for (const Operator* op : operators()) {
        std::printf("%-10s %s\n", op->name().c_str(), op->summary().c_str());
        for (const auto& o : op->options())
            std::printf("    %-26s default %-10s range %-20s %s\n", o.usage().c_str(), o.default_value.c_str(),
                        o.range.c_str(), o.help.c_str());
    }
    std::printf("\nlooks in the OCIO config (%s):\n", config_name().c_str());
    for (const auto& l : all_looks())
        std::printf("    %s\n", l.name.c_str());
    return 0;
}

std::pair<int, int> parse_size(const Args& a, int w, int h)
{
    if (auto s = a.str("--size")) {
        int W = 0, H = 0;
        char x = 0, extra = 0;
        if (std::sscanf(s->c_str(), "%d%c%d%c", &W, &x, &H, &extra) != 3 || x != 'x' || W < 1 || H < 1
            || W > 16384 || H > 16384)
            throw UsageError("--size: '" + *s + "' is out of range; expected WxH with 1 <= W, H <= 16384");
        return { W, H };
    }
    return { w, h };
}

// The output folder of scenes and demo, created where missing
void make_folder(const std::string& option, const std::string& dir)
{
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw Error(option + ": " + dir + ": cannot create the folder (" + (ec ? ec.message() : "not a directory") + ")");
}

// --max-memory for scenes and demo, and the frames' working memory against it (the scene, the
// tone-mapped frame, the bloom's buffers: estimate_working_bytes)
void check_frame_memory(const Args& a, int w, int h)
{
    if (auto m = a.str("--max-memory")) {
        const auto bytes = parse_memory_size(*m);
        if (!bytes)
            throw UsageError("--max-memory: '" + *m + "' is not a size; expected a positive number of bytes with an optional "
                        "K, M, G or T suffix, e.g. 16G");
        set_max_memory(*bytes);
    }
    const uint64_t need = estimate_working_bytes(uint64_t(w), uint64_t(h), 16);
    if (need > max_memory())
        throw Error("--size: " + std::to_string(w) + "x" + std::to_string(h) + " frames need about " + format_bytes(need)
                    + " of working memory, above the limit of " + format_bytes(max_memory())
                    + "; pass a smaller --size, or --max-memory " + format_size_option(need) + " to allow it");
}

int cmd_scenes(int argc, char** argv)
{
    Args a(argc, argv, 2, kScenesOwn, "scenes");
    auto dir = a.str("-o");
    if (!dir)
        throw UsageError("scenes: -o DIR is required");
    auto [w, h] = parse_size(a, 640, 480);
    check_frame_memory(a, w, h);
    make_folder("-o", *dir);
    for (const auto& s : scene_list()) {
        const Image img = make_scene(s.name, w, h);
        WriteOptions wo;
        wo.depth = PixelDepth::Float;
        wo.white_luminance = img.white_luminance;
        wo.chromaticities = rec709_chromaticities();
        const std::string path = (fs::path(*dir) / (s.name + ".exr")).string();
        write_image(path, img, wo);
        std::printf("%s  (%s)\n", path.c_str(), s.description.c_str());
    }
    return 0;
}

}  // namespace otm::cli
