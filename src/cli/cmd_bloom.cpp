// ocio-tonemap: Command bloom.
#include "cli/cli.h"

namespace otm::cli {

int cmd_bloom(int argc, char** argv)
{
    Args a(argc, argv, 2, bloom_table(), "bloom");
    const auto [in, out] = input_and_output(a, "bloom");
    if (!a.has("--radius"))
        throw UsageError("--radius: required; expected 0 <= radius <= 4096 pixels (the lecture uses 8 and 32)");
    const BloomOptions bo = parse_bloom(a, "--");
    Options o = parse_options(a);
    if (is_integer_format(out))
        throw UsageError(out + ": bloom writes scene-linear HDR; use .exr or .hdr");
    if (const std::string d = depth_problem(out, o.depth); !d.empty())
        throw UsageError(d);
    WriteOptions w = write_options(a, o.depth, out);
    OutputFile out_file(out, { in }, a.flag("--force"));
    const Image img = load(in, o.ws, o.ws_given, read_options(a));
    ToneSetup setup;
    if (bo.threshold)
        setup = measure(img, o.params).setup;
    Image result;
    BloomReport rep;
    step("bloom " + in);
    bloom(result, img, bo, display_to_scene(setup), &rep);
    w.chromaticities = img.chromaticities;
    w.white_luminance = img.white_luminance;
    w.attributes.push_back({ "Software", "ocio-tonemap " + project_version() });
    w.attributes.push_back({ "ocio-tonemap:command", g_command_line });
    write_output(out_file, result, w);
    out_file.commit();
    info(rep.reason + ": " + in + " -> " + out);
    return 0;
}

}  // namespace otm::cli
