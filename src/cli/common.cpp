// ocio-tonemap: What the commands share: output levels, progress, option parsing, reading inputs, writing outputs.
#include "cli/cli.h"

namespace otm::cli {

// Global output level and progress (-v, -q, --progress)
int g_verbosity = 1;  // 0 quiet, 1 normal, 2 verbose
bool g_progress_forced = false;

// Informational lines on stderr (not with -q)
void info(const std::string& line)
{
    if (g_verbosity >= 1)
        std::fprintf(stderr, "%s\n", line.c_str());
}
// Warnings: always
void warn(const std::string& line) { std::fprintf(stderr, "ocio-tonemap: warning: %s\n", line.c_str()); }

bool progress_enabled() { return g_verbosity >= 1 && (g_progress_forced || isatty(2)); }



Options parse_options_unchecked(const Args& a)
{
    Options o;
    Params& p = o.params;
    if (auto op = a.str("--operator")) {
        const Operator* info = find_operator(*op);
        if (*op == "auto")
            o.auto_operator = true;
        else if (!info)
            throw UsageError("--operator: unknown operator '" + *op + "'; expected " + operator_names(", ") + " or auto");
        else
            p = info->defaults();
    }
    if (auto d = a.str("--display")) {
        o.display_given = true;
        const std::optional<Display> v = display_names().parse(*d);
        if (!v)
            throw UsageError("--display: unknown display '" + *d + "'; expected " + display_names().list());
        o.display = *v;
    }
    if (!o.display_given)
        o.display = default_display(p);
    if (auto e = a.str("--engine"); e && *e != "exact" && *e != "ocio")
        throw UsageError("--engine: unknown engine '" + *e + "'; expected exact or ocio");
    if (auto ws = a.str("--working-space")) {
        auto w = parse_working_space(*ws);
        if (!w)
            throw UsageError("--working-space: unknown space '" + *ws + "'; expected " + working_space_names().list());
        o.ws = *w;
        o.ws_given = true;
    }
    if (auto g = a.str("--gamut")) {
        const std::optional<GamutPolicy> v = gamut_names().parse(*g);
        if (!v)
            throw UsageError("--gamut: unknown policy '" + *g + "'; expected " + gamut_names().list());
        p.gamut = *v;
    }
    if (auto d = a.str("--depth")) {
        const std::optional<PixelDepth> v = depth_names().parse(*d);
        if (!v)
            throw UsageError("--depth: unknown depth '" + *d + "'; expected " + depth_names().list());
        o.depth = *v;
    }
    // The shared options and the operator's own, each read by the code that uses it; under
    // auto, every operator reads the command line (for its validation and keep_under_auto)
    const ArgValues values(a);
    set_options(values, p);
    validate(p);
    std::vector<std::string> read = values.read();
    if (o.auto_operator) {
        const ArgValues mine(a);
        o.auto_given = auto_given_params(mine);
        read.insert(read.end(), mine.read().begin(), mine.read().end());
    }
    // An operator option that no one read belongs to another operator
    try {
        refuse_unread_options(values, read, operator_info(p.op).name());
    } catch (const Error& e) {
        throw UsageError(std::string(e.what()) + "; see 'ocio-tonemap help'");
    }
    if (auto m = a.str("--max-memory")) {
        const auto bytes = parse_memory_size(*m);
        if (!bytes)
            throw Error("--max-memory: '" + *m + "' is not a size; expected a positive number of bytes with an optional "
                        "K, M, G or T suffix, e.g. 16G");
        set_max_memory(*bytes);
    }
    return o;
}

Options parse_options(const Args& a)
{
    return as_usage([&] { return parse_options_unchecked(a); });
}

std::unique_ptr<Progress> g_progress;  // set by main
std::string g_command_line;            // for the output's ocio-tonemap:command

// Starts a step of the progress report
void step(const std::string& what)
{
    if (g_progress)
        g_progress->step(what);
}

// The current step's fraction done (bloom, reading, writing), for the progress report
std::function<void(double)> step_fraction()
{
    // None when nothing is reported: readers and writers then work in one call
    return g_progress && g_progress->enabled() ? g_progress->fraction() : std::function<void(double)>{};
}

BloomOptions parse_bloom(const Args& a, const std::string& prefix)
{
    BloomOptions b;
    if (auto r = a.num(prefix + "radius"))
        b.radius = *r;
    if (auto m = a.str(prefix + "method")) {
        auto pm = parse_bloom_method(*m);
        if (!pm)
            throw UsageError(prefix + "method: unknown method '" + *m + "'; expected " + bloom_method_names().list());
        b.method = *pm;
    }
    if (auto m = a.num(prefix + "mix"))
        b.mix = *m;
    if (auto t = a.num(prefix + "threshold"))
        b.threshold = *t;
    b.progress = step_fraction();
    try {
        validate(b);
    } catch (const Error& e) {
        // validate() names the bloom command's options; apply's are --bloom-*
        std::string m = e.what();
        if (prefix != "--" && m.rfind("--", 0) == 0)
            m = prefix + m.substr(2);
        throw UsageError(m);
    }
    return b;
}

ReadOptions read_options(const Args& a)
{
    ReadOptions r;
    r.part = a.str("--part").value_or("");
    r.view = a.str("--view").value_or("");
    r.layer = a.str("--layer").value_or("");
    r.progress = step_fraction();
    return r;
}

// One line per fact of the file's layout, for analyze and -v
std::vector<std::string> layout_lines(const FileInfo& f)
{
    std::vector<std::string> v;
    auto window = [](int x, int y, int w, int h) {
        return std::to_string(w) + "x" + std::to_string(h) + " at " + std::to_string(x) + "," + std::to_string(y);
    };
    v.push_back("data window   " + window(f.data_x, f.data_y, f.data_width, f.data_height)
                + " (the statistics are of these pixels)");
    v.push_back("display window " + window(f.display_x, f.display_y, f.display_width, f.display_height));
    v.push_back("colour        " + OIIO::Strutil::join(f.color_channels, ",") + " " + f.pixel_type
                + (f.compression.empty() ? "" : ", " + f.compression)
                + (f.tile_width ? ", tiles " + std::to_string(f.tile_width) + "x" + std::to_string(f.tile_height) : "")
                + (f.mip_levels > 1 ? ", " + std::to_string(f.mip_levels) + " mip levels" : ""));
    if (f.parts > 1)
        v.push_back("part          " + std::to_string(f.part) + (f.part_name.empty() ? "" : " '" + f.part_name + "'")
                    + " of " + std::to_string(f.parts));
    if (!f.view.empty())
        v.push_back("view          " + f.view);
    if (!f.passthrough_channels.empty())
        v.push_back("pass-through  " + OIIO::Strutil::join(f.passthrough_channels, ",") + " (untouched)");
    if (f.parts > 1)
        v.push_back("other parts   " + std::to_string(f.parts - 1) + " (untouched)");
    v.push_back("attributes    " + std::to_string(f.attribute_count));
    for (const std::string& n : f.notes)
        v.push_back("note          " + n);
    return v;
}

// The file's primaries win; otherwise the declared working space.
// The input policy of an image read from `path` (`header`: the image, or a banded frame's
// header): warns once about its primaries and its samples, and returns what every band of it
// (or the whole image) gets before any step
BandPrepare input_policy(const std::string& path, const InputInfo& input, const Image& header, WorkingSpace ws,
                         bool ws_given)
{
    std::fputs(primaries_warning(path, header, ws_given ? std::optional<WorkingSpace>(ws) : std::nullopt, false).c_str(),
               stderr);
    // Integer samples (PNG, JPEG, 8/16-bit TIFF) are display-encoded: decoded with the sRGB curve
    // (IEC 61966-2-1) to linear [0, 1], unless the file says it is linear
    const std::string cs = OIIO::Strutil::lower(input.color_space);
    const bool decode =
        input.integer_samples && cs != "linear" && cs.find("lin") != 0 && cs.find("scene_linear") == std::string::npos;
    if (decode)
        warn(path + ": " + std::to_string(input.bits) + "-bit integer samples, read as sRGB-encoded and decoded to "
             "linear [0, 1]; tone mapping is for scene-linear HDR (EXR, HDR, PFM)");
    const Chromaticities primaries = header.chromaticities_from_file ? header.chromaticities : chromaticities_of(ws);
    return [decode, primaries](Image& img) {
        if (decode)
            for (size_t i = 0; i < img.pixel_count(); ++i)
                for (int c = 0; c < 3; ++c) {
                    float& v = img.pixel(i)[c];
                    v = float(srgb_decode(double(v)));
                }
        img.chromaticities = primaries;
    };
}

// The layout lines (-v) or notes of what was read
void report_layout(const std::string& path, const Image& img)
{
    if (auto f = file_info(img)) {
        if (g_verbosity >= 2)
            for (const std::string& l : layout_lines(*f))
                std::fprintf(stderr, "%s: %s\n", path.c_str(), l.c_str());
        else
            for (const std::string& n : f->notes)
                info(n);
    }
}

Image load(const std::string& path, WorkingSpace ws, bool ws_given, const ReadOptions& ro)
{
    step("reading " + path);
    const InputInfo input = preflight_input(path);
    Image img = read_preflighted_image(path, ro);  // io/preflight.h: the header is probed once
    input_policy(path, input, img, ws, ws_given)(img);
    report_layout(path, img);
    step("working on " + path);
    return img;
}

// -o OUT's sample type, compression (for OUT's format) and same-file rule
WriteOptions write_options(const Args& a, PixelDepth depth, const std::string& out)
{
    WriteOptions w;
    w.depth = depth;
    w.force = a.flag("--force");
    if (auto c = a.str("--compression"))
        w.compression = as_usage([&] { return parse_compression(*c, out); });
    return w;
}

// What made the output, so that a shot can be re-rendered identically
void add_provenance(WriteOptions& w, const ToneResult& t, const Params& p)
{
    w.attributes.push_back({ "Software", "ocio-tonemap " + project_version() });
    w.attributes.push_back({ "ocio-tonemap:command", g_command_line });
    if (!t.setup.op)
        return;
    w.attributes.push_back({ "ocio-tonemap:operator", t.setup.op->name() });
    nlohmann::json j = nlohmann::json::object();
    t.setup.op->params_to_json(p, j);
    w.attributes.push_back({ "ocio-tonemap:params", j.dump() });
    if (j.contains("key") && j["key"].is_number())
        w.attributes.push_back({ "ocio-tonemap:key", j["key"].get<double>() });
    w.attributes.push_back({ "ocio-tonemap:scale", t.setup.scale });
    w.attributes.push_back({ std::string("ocio-tonemap:") + temporal::kScaleStopsKey, std::log2(t.setup.scale) });
    if (std::isfinite(t.stats.log_average))
        w.attributes.push_back({ "ocio-tonemap:log_average", t.stats.log_average });
    if (std::isfinite(t.setup.white))
        w.attributes.push_back({ "ocio-tonemap:white", t.setup.white });
}

// oiio:ColorSpace of a display encoding
std::string display_color_space(Display d, double gamma)
{
    return d == Display::SRGB ? "sRGB" : d == Display::Linear ? "Linear" : "Gamma" + fmt_num(gamma);
}

// Writes OUT (not yet committed) and says what of the input it could not hold
// The pipeline's output is display-referred: Rec.709 primaries, the display's colour space tag,
// and the provenance of `t`
void display_output(WriteOptions& w, const Pipeline& pl, const ToneResult& t)
{
    w.chromaticities = rec709_chromaticities();
    w.display_referred = true;
    w.color_space = display_color_space(pl.display, pl.tone.gamma);
    add_provenance(w, t, pl.tone);
}

void write_output(OutputFile& out, const Image& img, const WriteOptions& w)
{
    step("writing " + out.target());
    WriteOptions with_progress = w;
    with_progress.progress = step_fraction();
    for (const std::string& n : write_image(out, img, with_progress))
        warn(n);
    if (g_progress)
        g_progress->done();
}


// ---- Shots: frame sequences, temporal adaptation, the two-pass farm workflow (docs/shots.md) ----

}  // namespace otm::cli
