#include "io/image_io.h"
#include "io/bands.h"
#include "core/stats.h"
#include "io/preflight.h"
#include "io/write_to.h"

#include "util/format.h"
#include "util/parallel.h"

#include <ImfArray.h>
#include <ImfChromaticitiesAttribute.h>
#include <ImfHeader.h>
#include <ImfRgbaFile.h>
#include <ImfStandardAttributes.h>
#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/parallel.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cctype>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <numeric>
#include <random>
#include <system_error>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace fs = std::filesystem;

namespace otm {


bool is_integer_format(const std::string& path)
{
    const std::string e = file_extension(path);
    return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tga" || e == ".tif"
           || e == ".tiff" || e == ".ppm";
}

// OpenEXR's RGBA interface reconstructs luminance/chroma (Y, RY, BY) files that OIIO 2.4 rejects.
// A file's primaries must make an invertible RGB -> XYZ matrix
static void check_chromaticities(const std::string& path, const Chromaticities& c)
{
    if (c.valid())
        return;
    std::string xy;
    for (double v : { c.rx, c.ry, c.gx, c.gy, c.bx, c.by, c.wx, c.wy })
        xy += (xy.empty() ? "" : " ") + fmt_num(v);
    throw Error(path + ": chromaticities attribute (" + xy
                + ") is degenerate; expected finite xy, y != 0 (white y > 0) and primaries that span a triangle");
}

static Image read_exr_rgba(const std::string& path)
{
    try {
        Imf::RgbaInputFile file(path.c_str());
        const Imath::Box2i dw = file.dataWindow();
        const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
        Imf::Array2D<Imf::Rgba> px(h, w);
        file.setFrameBuffer(&px[0][0] - dw.min.x - size_t(dw.min.y) * w, 1, w);
        file.readPixels(dw.min.y, dw.max.y);
        Image img = Image::make(w, h);
        img.has_alpha = (file.channels() & Imf::WRITE_A) != 0;
        img.luminance_only = (file.channels() & (Imf::WRITE_C | Imf::WRITE_R)) == 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                float* p = img.pixel(size_t(y) * w + x);
                const Imf::Rgba& s = px[y][x];
                p[0] = s.r;
                p[1] = s.g;
                p[2] = s.b;
                p[3] = img.has_alpha ? float(s.a) : 1.0f;
            }
        const Imf::Header& hd = file.header();
        if (Imf::hasChromaticities(hd)) {
            const Imf::Chromaticities& c = Imf::chromaticities(hd);
            img.chromaticities = { c.red.x, c.red.y, c.green.x, c.green.y, c.blue.x, c.blue.y, c.white.x, c.white.y };
            img.chromaticities_from_file = true;
            check_chromaticities(path, img.chromaticities);
        }
        if (Imf::hasWhiteLuminance(hd))
            img.white_luminance = Imf::whiteLuminance(hd);
        img.source_format = "openexr";
        return img;
    } catch (const std::exception& e) {
        throw Error(path + ": cannot read OpenEXR file (" + e.what() + ")");
    }
}

namespace {

// nc-channel (3 or 4) interleaved half rows := the first nc channels of img, rounded to nearest
std::vector<Imath::half> narrow_to_half_rows(const Image& img, int nc)
{
    const size_t w = size_t(img.width);
    std::vector<Imath::half> out(w * img.height * nc);
    OIIO::parallel_for(int64_t(0), int64_t(img.height), [&](int64_t y) {
        const float* s = img.pixel(size_t(y) * w);
        Imath::half* d = out.data() + size_t(y) * w * nc;
        for (size_t x = 0; x < w; ++x)
            for (int c = 0; c < nc; ++c)
                d[nc * x + c] = Imath::half(s[4 * x + c]);
    }, par(0));
    return out;
}

}  // namespace

static bool needs_exr_rgba(const OIIO::ImageSpec& spec)
{
    for (const auto& n : spec.channelnames)
        if (n == "RY" || n == "BY")
            return true;
    return false;
}

// One part of a file in its own per-channel sample types, as read (pixels packed per pixel)
struct RawPart {
    OIIO::ImageSpec spec;
    std::vector<unsigned char> pixels;
};

struct FileLayout final : FileAttachment {
    std::string path;
    OIIO::ImageSpec spec;            // the part read: windows, attributes, tiles, channel names and types
    int part = 0;
    std::string view;                // the view read, of a multi-view file
    std::vector<int> color;         // file channel indices of R, G, B (all three Y's for luminance)
    int alpha = -1;                  // file channel index of alpha
    bool luminance = false;
    std::string prefix;              // of the color layer's channel names: "", "right.", "beauty."
    std::vector<int> passthrough;    // file channel indices, in file order
    std::vector<unsigned char> passthrough_pixels;  // per pixel, those channels packed in their own types
    size_t passthrough_bytes = 0;    // per pixel
    int mip_levels = 1;
    std::vector<RawPart> parts;      // every part of the file; the one read has no pixels here
    std::vector<std::string> notes;
};

// The layout read_image attached to an image (nullptr for an image made in memory)
const FileLayout* layout_of(const Image& img) { return dynamic_cast<const FileLayout*>(img.file.get()); }

namespace {

std::string str_attr(const OIIO::ImageSpec& s, const char* name) { return std::string(s.get_string_attribute(name)); }

std::string part_name(const OIIO::ImageSpec& s)
{
    const std::string n = str_attr(s, "oiio:subimagename");
    return n.empty() ? str_attr(s, "name") : n;
}

std::string describe_part(const OIIO::ImageSpec& s, int i)
{
    const std::string n = part_name(s);
    return std::to_string(i) + (n.empty() ? "" : " '" + n + "'");
}

std::vector<std::string> views_of(const OIIO::ImageSpec& s)
{
    std::vector<std::string> v;
    if (const OIIO::ParamValue* p = s.find_attribute("multiView"); p && p->type().basetype == OIIO::TypeDesc::STRING)
        for (int i = 0; i < int(p->type().numelements()) * p->nvalues(); ++i)
            v.emplace_back(static_cast<const OIIO::ustring*>(p->data())[i].string());
    return v;
}

// Byte offset of each channel within a native pixel
std::vector<size_t> channel_offsets(const OIIO::ImageSpec& s)
{
    std::vector<size_t> off(size_t(s.nchannels) + 1, 0);
    for (int c = 0; c < s.nchannels; ++c)
        off[c + 1] = off[c] + s.channelformat(c).size();
    return off;
}

struct ColorLayer {
    int r = -1, g = -1, b = -1, a = -1;
    bool luminance = false;
};

// The color channels named PREFIX + R, G, B[, A], or PREFIX + Y[, A], or one color channel
std::optional<ColorLayer> find_color(const OIIO::ImageSpec& spec, const std::string& prefix)
{
    auto find = [&](std::initializer_list<const char*> names) -> int {
        for (const char* n : names)
            for (int c = 0; c < spec.nchannels; ++c)
                if (spec.channelnames[c] == prefix + n)
                    return c;
        return -1;
    };
    ColorLayer L;
    L.r = find({ "R", "r", "red" }), L.g = find({ "G", "g", "green" }), L.b = find({ "B", "b", "blue" });
    L.a = find({ "A", "a", "alpha" });
    if (L.r >= 0 && L.g >= 0 && L.b >= 0)
        return L;
    int y = find({ "Y", "y" });
    if (y < 0 && (L.r >= 0) + (L.g >= 0) + (L.b >= 0) == 1)
        y = L.r >= 0 ? L.r : (L.g >= 0 ? L.g : L.b);
    if (y < 0)
        return std::nullopt;
    L.r = L.g = L.b = y;
    L.luminance = true;
    return L;
}

// The layer names of channels "LAYER.X", for the hint of an error
std::vector<std::string> layer_names(const OIIO::ImageSpec& spec)
{
    std::vector<std::string> v;
    for (const auto& n : spec.channelnames) {
        const size_t dot = n.rfind('.');
        if (dot != std::string::npos && dot > 0) {
            const std::string l = n.substr(0, dot);
            if (std::find(v.begin(), v.end(), l) == v.end())
                v.push_back(l);
        }
    }
    return v;
}

// Rows y0 .. y0 + rows - 1 (of the data window) of the current subimage, every channel in its
// own sample type. Scanline files go through read_native_scanlines: ImageInput::read_image
// allocates a buffer of at least 256 scanlines whatever the image's height (8 GB for a fuzzed
// 2.7M-pixel-wide float file). Tiled files: y0 and rows on tile boundaries (or the last row).
// Scanlines per read when progress is reported: 256 rows of a 4K float RGBA frame are 16 MB
constexpr int kProgressRows = 256;

// OpenImageIO's progress callback over a std::function<void(double)> (never aborts)
bool oiio_progress(void* fn, float done)
{
    (*static_cast<const std::function<void(double)>*>(fn))(double(done));
    return false;
}

// `progress` (may be null or empty): the fraction of the rows read, after each chunk of scanlines
std::unique_ptr<unsigned char[]> read_native_rows(OIIO::ImageInput& in, int subimage, const OIIO::ImageSpec& spec,
                                                  int y0, int rows, const std::string& path,
                                                  const std::function<void(double)>* progress = nullptr)
{
    const size_t row_bytes = spec.pixel_bytes(true) * size_t(spec.width);
    const size_t bytes = row_bytes * size_t(rows);
    std::unique_ptr<unsigned char[]> buf(new unsigned char[std::max<size_t>(bytes, 1)]);  // every byte read below
    const int yb = spec.y + y0, ye = yb + rows;
    const bool report = progress && *progress;
    bool ok = true;
    if (spec.tile_width == 0) {
        // In chunks of scanlines when progress is reported (each read is multi-threaded by the reader)
        const int chunk = report ? kProgressRows : rows;
        for (int y = yb; ok && y < ye; y += chunk) {
            const int e = std::min(ye, y + chunk);
            ok = in.read_native_scanlines(subimage, 0, y, e, spec.z, 0, spec.nchannels, buf.get() + size_t(y - yb) * row_bytes);
            if (report)
                (*progress)(double(e - yb) / double(rows));
        }
    } else if (rows == spec.height) {
        ok = in.read_image(subimage, 0, 0, spec.nchannels, OIIO::TypeUnknown, buf.get(), OIIO::AutoStride, OIIO::AutoStride,
                           OIIO::AutoStride, report ? &oiio_progress : nullptr,
                           report ? const_cast<std::function<void(double)>*>(progress) : nullptr);
    } else {
        ok = in.read_tiles(subimage, 0, spec.x, spec.x + spec.width, yb, ye, spec.z, spec.z + 1, 0, spec.nchannels,
                           OIIO::TypeUnknown, buf.get());
    }
    if (!ok) {
        std::string err = in.geterror();
        std::replace(err.begin(), err.end(), '\n', ' ');
        throw Error(path + ": cannot read pixels (" + err + ")");
    }
    return buf;
}

std::unique_ptr<unsigned char[]> read_native(OIIO::ImageInput& in, int subimage, const OIIO::ImageSpec& spec,
                                             const std::string& path, const std::function<void(double)>* progress = nullptr)
{
    return read_native_rows(in, subimage, spec, 0, spec.height, path, progress);
}

void check_size(const OIIO::ImageSpec& spec, const std::string& path)
{
    if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1)
        throw Error(path + ": unsupported image size " + std::to_string(spec.width) + "x"
                    + std::to_string(spec.height) + "x" + std::to_string(spec.depth));
}

}  // namespace

namespace {

// A file opened on the part, view and layer to read: every part's header, the color layer's
// channels, and the layout write_image restores (without pixels)
struct OpenPart {
    std::unique_ptr<OIIO::ImageInput> in;
    std::vector<OIIO::ImageSpec> specs;
    int chosen = 0;
    ColorLayer cl;
    std::shared_ptr<FileLayout> layout;
};

// nullopt: a luminance/chroma (RY, BY) EXR, which only OpenEXR's RGBA interface reads
std::optional<OpenPart> open_part(const std::string& path, const ReadOptions& ro)
{
    OIIO::ImageSpec config;
    if (ro.unassociated_alpha)
        config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
        std::string err = OIIO::geterror();
        // OIIO 2.4 refuses subsampled luminance/chroma EXRs; OpenEXR itself reads them
        if (file_extension(path) == ".exr" && err.find("ubsampled") != std::string::npos)
            return std::nullopt;
        std::replace(err.begin(), err.end(), '\n', ' ');
        throw Error(path + ": cannot read image (" + (err.empty() ? "unknown format" : err) + ")");
    }
    // Every part's header
    std::vector<OIIO::ImageSpec> specs;
    for (int s = 0; s < 4096 && in->seek_subimage(s, 0); ++s)
        specs.push_back(in->spec());
    if (specs.empty())
        specs.push_back(in->spec());
    if (specs.size() == 1 && needs_exr_rgba(specs[0])) {
        in->close();
        return std::nullopt;
    }
    for (size_t i = 0; i < specs.size(); ++i)
        if (specs[i].deep)
            throw Error(path + ": " + (specs.size() > 1 ? "part " + describe_part(specs[i], int(i)) + " is " : "")
                        + "deep OpenEXR, which is not supported; flatten it first (oiiotool " + path
                        + " --flatten -o FLAT.exr)");

    // The color layer's channel prefix in part i: the view's (multi-view files) and the layer's
    const std::string layer = ro.layer.empty() ? "" : ro.layer + ".";
    auto prefix_of = [&](int i) -> std::string {
        const std::vector<std::string> views = views_of(specs[i]);
        if (views.size() < 2)
            return layer;
        if (ro.view.empty())
            throw Error(path + ": multi-view file (views " + OIIO::Strutil::join(views, ", ")
                        + "); choose one with --view NAME (the other views pass through untouched)");
        if (std::find(views.begin(), views.end(), ro.view) == views.end())
            throw Error(path + ": --view " + ro.view + ": no such view; expected one of "
                        + OIIO::Strutil::join(views, ", "));
        // The first view is the default one, whose channels carry no view prefix
        return (ro.view == views[0] ? "" : ro.view + ".") + layer;
    };

    // Choose the part: by --part, or by --view among parts that carry one, or the only color part
    int chosen = 0;
    if (!ro.part.empty()) {
        chosen = -1;
        for (size_t i = 0; i < specs.size(); ++i)
            if (part_name(specs[i]) == ro.part || std::to_string(i) == ro.part)
                chosen = int(i);
        if (chosen < 0) {
            std::vector<std::string> list;
            for (size_t i = 0; i < specs.size(); ++i)
                list.push_back(describe_part(specs[i], int(i)));
            throw Error(path + ": --part " + ro.part + ": no such part; the parts are " + OIIO::Strutil::join(list, ", "));
        }
    } else if (specs.size() > 1) {
        std::vector<int> candidates;
        for (size_t i = 0; i < specs.size(); ++i) {
            const std::string v = str_attr(specs[i], "view");
            if (!ro.view.empty() && v != ro.view)
                continue;
            if (views_of(specs[i]).size() < 2 && find_color(specs[i], layer))
                candidates.push_back(int(i));
            else if (views_of(specs[i]).size() >= 2 && find_color(specs[i], prefix_of(int(i))))
                candidates.push_back(int(i));
        }
        std::vector<std::string> list;
        for (int i : candidates)
            list.push_back(describe_part(specs[i], i));
        if (candidates.empty())
            throw Error(path + ": none of its " + std::to_string(specs.size()) + " parts has colour channels "
                        + layer + "R,G,B or " + layer + "Y" + (ro.view.empty() ? "" : " in view " + ro.view)
                        + "; choose one with --part NAME and --layer NAME");
        if (candidates.size() > 1)
            throw Error(path + ": " + std::to_string(candidates.size()) + " parts have colour channels ("
                        + OIIO::Strutil::join(list, ", ")
                        + "); choose one with --part NAME or --view NAME (the other parts pass through untouched)");
        chosen = candidates[0];
    }
    if (!ro.view.empty() && views_of(specs[chosen]).size() < 2 && str_attr(specs[chosen], "view") != ro.view)
        throw Error(path + ": --view " + ro.view + ": the file has no such view"
                    + (str_attr(specs[chosen], "view").empty()
                           ? std::string(" (it is not multi-view)")
                           : "; part " + describe_part(specs[chosen], chosen) + " is view "
                                 + str_attr(specs[chosen], "view")));
    const OIIO::ImageSpec& spec = specs[chosen];
    check_size(spec, path);
    const std::string prefix = prefix_of(chosen);
    const std::optional<ColorLayer> found = find_color(spec, prefix);
    if (!found) {
        const std::vector<std::string> layers = layer_names(spec);
        throw Error(path + ": cannot interpret channels (" + OIIO::Strutil::join(spec.channelnames, ",")
                    + "); expected " + prefix + "R," + prefix + "G," + prefix + "B[," + prefix
                    + "A] or a single luminance channel " + prefix + "Y[," + prefix + "A]"
                    + (layers.empty() ? "" : "; or choose a layer with --layer NAME (" + OIIO::Strutil::join(layers, ", ") + ")"));
    }
    const ColorLayer cl = *found;

    auto layout = std::make_shared<FileLayout>();
    layout->path = path;
    layout->spec = spec;
    layout->part = chosen;
    layout->prefix = prefix;
    layout->view = views_of(spec).size() >= 2 ? ro.view : str_attr(spec, "view");
    layout->color = { cl.r, cl.g, cl.b };
    layout->alpha = cl.a;
    layout->luminance = cl.luminance;
    while (layout->mip_levels < 64 && in->seek_subimage(chosen, layout->mip_levels))
        ++layout->mip_levels;
    if (layout->mip_levels > 1)
        layout->notes.push_back(path + ": mip-mapped (" + std::to_string(layout->mip_levels)
                                + " levels): level 0 is processed and written as one level (make a texture of the "
                                  "output with maketx)");
    if (!in->seek_subimage(chosen, 0))
        throw Error(path + ": cannot read part " + describe_part(spec, chosen) + " (" + in->geterror() + ")");
    for (int c = 0; c < spec.nchannels; ++c)
        if (c != cl.r && c != cl.g && c != cl.b && c != cl.a) {
            layout->passthrough.push_back(c);
            layout->passthrough_bytes += spec.channelformat(c).size();
        }
    OpenPart op;
    op.in = std::move(in);
    op.specs = std::move(specs);
    op.chosen = chosen;
    op.cl = cl;
    op.layout = std::move(layout);
    return op;
}

// Native rows (read_native_rows) to the color layer as RGBA float in `img` (width x rows) and
// the pass-through channels packed per pixel in `pt` (rows x width x passthrough_bytes)
void unpack_rows(const unsigned char* buf, int rows, const OIIO::ImageSpec& spec, const ColorLayer& cl,
                 const FileLayout& L, Image& img, unsigned char* pt)
{
    const size_t w = size_t(spec.width), h = size_t(rows), pixel_bytes = spec.pixel_bytes(true);
    const std::vector<size_t> off = channel_offsets(spec);
    // Colour to RGBA float, by OIIO's conversion on all threads: R, G, B[, A] in order in one
    // pass where the file has one type, other layouts one channel at a time
    auto convert = [&](int src_channel, int count, int dst_channel) {
        OIIO::parallel_convert_image(count, spec.width, rows, 1, buf + off[src_channel],
                                     spec.channelformat(src_channel), OIIO::stride_t(pixel_bytes),
                                     OIIO::stride_t(pixel_bytes * w), OIIO::AutoStride, img.rgba.data() + dst_channel,
                                     OIIO::TypeDesc::FLOAT, 4 * sizeof(float), OIIO::stride_t(4 * sizeof(float) * w),
                                     OIIO::AutoStride);
    };
    if (spec.channelformats.empty() && cl.r == 0 && cl.g == 1 && cl.b == 2 && (cl.a < 0 || cl.a == 3)) {
        convert(0, cl.a == 3 ? 4 : 3, 0);
    } else {
        convert(cl.r, 1, 0);
        convert(cl.g, 1, 1);
        convert(cl.b, 1, 2);
        if (cl.a >= 0)
            convert(cl.a, 1, 3);
    }
    if (cl.a < 0)
        OIIO::parallel_for(int64_t(0), int64_t(h), [&](int64_t y) {
            float* p = img.pixel(size_t(y) * w);
            for (size_t x = 0; x < w; ++x)
                p[4 * x + 3] = 1.0f;
        }, par(0));

    // The other channels, bit for bit in their own types
    if (!L.passthrough.empty()) {
        const size_t pb = L.passthrough_bytes;
        OIIO::parallel_for(int64_t(0), int64_t(h), [&](int64_t y) {
            for (size_t x = 0; x < w; ++x) {
                const unsigned char* s = buf + (size_t(y) * w + x) * pixel_bytes;
                unsigned char* d = pt + (size_t(y) * w + x) * pb;
                for (int c : L.passthrough) {
                    const size_t n = off[c + 1] - off[c];
                    std::memcpy(d, s + off[c], n);
                    d += n;
                }
            }
        }, par(0));
    }
}

// The image's description of itself from the part's header: format, primaries, white
void read_metadata(Image& img, const OpenPart& op, const std::string& path)
{
    const OIIO::ImageSpec& spec = op.specs[op.chosen];
    img.has_alpha = op.cl.a >= 0;
    img.luminance_only = op.cl.luminance;
    img.source_format = op.in->format_name();
    if (const OIIO::ParamValue* c = spec.find_attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8))) {
        const float* v = static_cast<const float*>(c->data());
        img.chromaticities = { v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7] };
        img.chromaticities_from_file = true;
        check_chromaticities(path, img.chromaticities);
    }
    if (const OIIO::ParamValue* wl = spec.find_attribute("whiteLuminance", OIIO::TypeDesc::FLOAT))
        img.white_luminance = *static_cast<const float*>(wl->data());
}

}  // namespace

Image read_image(const std::string& path, const ReadOptions& ro)
{
    preflight_input(path);  // io/preflight.h: not a regular file, PFM header, working memory
    return read_preflighted_image(path, ro);
}

Image read_preflighted_image(const std::string& path, const ReadOptions& ro)
{
    std::optional<OpenPart> opened = open_part(path, ro);
    if (!opened)
        return read_exr_rgba(path);
    OpenPart& op = *opened;
    OIIO::ImageInput* in = op.in.get();
    const int chosen = op.chosen;
    const OIIO::ImageSpec& spec = op.specs[chosen];
    FileLayout& layout = *op.layout;

    // Pixels of the chosen part, every channel in its own type
    Image img = Image::make_for_overwrite(spec.width, spec.height);
    {
        const std::unique_ptr<unsigned char[]> buf = read_native(*in, chosen, spec, path, &ro.progress);
        layout.passthrough_pixels.resize(layout.passthrough_bytes * size_t(spec.width) * size_t(spec.height));
        unpack_rows(buf.get(), spec.height, spec, op.cl, layout, img, layout.passthrough_pixels.data());
    }

    // The other parts, as they are
    for (size_t i = 0; i < op.specs.size(); ++i) {
        RawPart rp;
        rp.spec = op.specs[i];
        if (int(i) != chosen) {
            check_size(op.specs[i], path);
            if (!in->seek_subimage(int(i), 0))
                throw Error(path + ": cannot read part " + describe_part(op.specs[i], int(i)) + " (" + in->geterror() + ")");
            const size_t bytes = op.specs[i].pixel_bytes(true) * size_t(op.specs[i].width) * size_t(op.specs[i].height);
            auto pb = read_native(*in, int(i), op.specs[i], path);
            rp.pixels.assign(pb.get(), pb.get() + bytes);
        }
        layout.parts.push_back(std::move(rp));
    }
    read_metadata(img, op, path);
    img.file = std::move(op.layout);
    return img;
}

std::optional<FileInfo> file_info(const Image& img)
{
    const FileLayout* layout = layout_of(img);
    if (!layout)
        return std::nullopt;
    const FileLayout& L = *layout;
    const OIIO::ImageSpec& s = L.spec;
    FileInfo f;
    f.part = L.part;
    f.parts = int(L.parts.size());
    f.part_name = part_name(s);
    f.view = L.view;
    if (L.luminance)
        f.color_channels = { s.channelnames[L.color[0]] };
    else
        for (int c : L.color)
            f.color_channels.push_back(s.channelnames[c]);
    if (L.alpha >= 0)
        f.color_channels.push_back(s.channelnames[L.alpha]);
    for (int c : L.passthrough)
        f.passthrough_channels.push_back(s.channelnames[c]);
    f.data_x = s.x, f.data_y = s.y, f.data_width = s.width, f.data_height = s.height;
    f.display_x = s.full_x, f.display_y = s.full_y, f.display_width = s.full_width, f.display_height = s.full_height;
    f.pixel_type = s.channelformat(L.color[0]).c_str();
    f.compression = str_attr(s, "compression");
    f.tile_width = s.tile_width, f.tile_height = s.tile_height;
    f.mip_levels = L.mip_levels;
    f.attribute_count = s.extra_attribs.size();
    f.notes = L.notes;
    return f;
}

const std::vector<std::string>& rewritten_attributes()
{
    static const std::vector<std::string> v = { "oiio:BitsPerSample", "openexr:chunkCount", "oiio:subimages" };
    return v;
}

namespace {

// A level after "name:": digits only (no sign, space or exponent), then for `fraction` an
// optional ".digits"; in [lo, hi]. nullopt otherwise.
std::optional<double> compression_level(const std::string& text, double lo, double hi, bool fraction = false)
{
    size_t k = 0, digits = 0;
    while (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k])))
        ++k, ++digits;
    if (fraction && k < text.size() && text[k] == '.') {
        size_t f = 0;
        for (++k; k < text.size() && std::isdigit(static_cast<unsigned char>(text[k])); ++k)
            ++f;
        if (f == 0)
            return std::nullopt;
    }
    if (digits == 0 || digits > 9 || k != text.size())
        return std::nullopt;
    const double v = std::strtod(text.c_str(), nullptr);
    if (v < lo || v > hi)
        return std::nullopt;
    return v;
}

// The format OpenImageIO writes for this path ("openexr", "tiff", "png", "jpeg", ...), "" if none
std::string output_format(const std::string& path)
{
    const auto o = OIIO::ImageOutput::create(path);
    return o ? std::string(o->format_name()) : std::string();
}

// parse_compression for an output of OpenImageIO's `format` (path names it in errors)
std::string parse_compression_for(const std::string& value, const std::string& format, const std::string& path)
{
    const size_t colon = value.find(':');
    const std::string name = OIIO::Strutil::lower(value.substr(0, colon));
    const bool has_level = colon != std::string::npos;
    const std::string level = has_level ? value.substr(colon + 1) : "";
    if (format == "tiff") {
        if (has_level || (name != "none" && name != "lzw" && name != "zip"))
            throw Error("--compression: '" + value + "' is not a TIFF compression (" + path
                        + "); expected none, lzw or zip");
        return name;
    }
    if (format == "png") {
        if (name == "none" && !has_level)
            return "zip:0";
        const std::optional<double> l = has_level ? compression_level(level, 0, 9) : std::optional<double>(kPngZipLevel);
        if (name != "zip" || !l)
            throw Error("--compression: '" + value + "' is not a PNG compression (" + path
                        + "); expected none or zip[:LEVEL], LEVEL 0..9 (zlib's level) [zip:"
                        + std::to_string(kPngZipLevel) + "]");
        return "zip:" + std::to_string(int(*l));
    }
    if (format == "jpeg") {
        const std::optional<double> q = has_level ? compression_level(level, 1, 100) : std::nullopt;
        if (name != "jpeg" || !q)
            throw Error("--compression: '" + value + "' is not a JPEG compression (" + path
                        + "); expected jpeg:QUALITY, QUALITY 1..100");
        return "jpeg:" + std::to_string(int(*q));
    }
    if (format != "openexr")
        throw Error("--compression: " + path + ": this format has no compression to choose; EXR, TIFF, PNG and JPEG do");
    static const char* names[] = { "none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab" };
    const bool known = std::any_of(std::begin(names), std::end(names), [&](const char* n) { return name == n; });
    const bool zip = name == "zip" || name == "zips", dwa = name == "dwaa" || name == "dwab";
    std::optional<double> l;
    if (has_level && zip)
        l = compression_level(level, 1, 9);
    else if (has_level && dwa)
        l = compression_level(level, 0, 1e6, true);
    if (!known || (has_level && !l))
        throw Error("--compression: '" + value
                    + "' is not an EXR compression; expected none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa or "
                      "dwab, with :LEVEL for zip and zips (1..9) or dwaa and dwab (e.g. dwaa:45)");
    // Canonical: the name in lower case, the level as written (digits, checked above)
    return name + (has_level ? ":" + level : "");
}

}  // namespace

std::string parse_compression(const std::string& value, const std::string& path)
{
    return parse_compression_for(value, output_format(path), path);
}

namespace {

OIIO::TypeDesc depth_type(PixelDepth d, const std::string& path, const FileLayout* L)
{
    switch (d) {
    case PixelDepth::UInt8: return OIIO::TypeDesc::UINT8;
    case PixelDepth::UInt16: return OIIO::TypeDesc::UINT16;
    case PixelDepth::Half: return OIIO::TypeDesc::HALF;
    case PixelDepth::Float: return OIIO::TypeDesc::FLOAT;
    case PixelDepth::Auto: break;
    }
    const std::string e = file_extension(path);
    if (e == ".tif" || e == ".tiff")
        return OIIO::TypeDesc::UINT16;
    if (is_integer_format(path))
        return OIIO::TypeDesc::UINT8;
    // EXR follows an EXR input's color type (half in, half out), as oiiotool does
    if (e == ".exr" && L && L->spec.channelformat(L->color[0]) == OIIO::TypeDesc::HALF)
        return OIIO::TypeDesc::HALF;
    return OIIO::TypeDesc::FLOAT;
}

// A channel of the output: color channel `color` (0..3) of the RGBA buffer, or pass-through
// bytes at `offset` of each pass-through pixel
struct OutChannel {
    std::string name;
    OIIO::TypeDesc type;
    int color = -1;
    size_t offset = 0;
};

// Rows y0 .. y0 + img.height - 1 of the part `spec` from the RGBA buffer `img` and the
// pass-through bytes `pt` (img's pixels, packed per pixel as read; nullptr when there are none).
// The whole part at once goes through write_image; bands through write_scanlines or, for tiled
// parts, write_tiles (y0 and the height on tile boundaries, but the last band's).
void write_rows(OIIO::ImageOutput& o, const OIIO::ImageSpec& spec, const Image& img,
                const std::vector<OutChannel>& chans, const unsigned char* pt, size_t pb, int y0,
                const std::function<void(double)>* progress = nullptr)
{
    const size_t w = size_t(img.width), h = size_t(img.height);
    const bool report = progress && *progress;
    auto put = [&](OIIO::TypeDesc type, const void* data, OIIO::stride_t xstride) {
        bool ok = true;
        if (report && !spec.tile_width && y0 == 0 && img.height == spec.height) {
            // In chunks of scanlines, reporting each (OpenImageIO's own callback comes once per
            // call: the writers compress the whole frame in one)
            // Bytes per pixel of `data`: the stride given, else the type's (TypeUnknown: the
            // file's native channel types, pass-through channels included)
            const size_t px = xstride != OIIO::AutoStride ? size_t(xstride)
                              : type == OIIO::TypeUnknown ? spec.pixel_bytes(true)
                                                          : type.size() * size_t(spec.nchannels);
            const size_t row = px * size_t(spec.width);
            for (int y = 0; ok && y < spec.height; y += kProgressRows) {
                const int e = std::min(spec.height, y + kProgressRows);
                ok = o.write_scanlines(spec.y + y, spec.y + e, spec.z, type,
                                       static_cast<const unsigned char*>(data) + size_t(y) * row, xstride);
                (*progress)(double(e) / double(spec.height));
            }
        } else if (y0 == 0 && img.height == spec.height)
            ok = o.write_image(type, data, xstride, OIIO::AutoStride, OIIO::AutoStride, report ? &oiio_progress : nullptr,
                               report ? const_cast<std::function<void(double)>*>(progress) : nullptr);
        else if (spec.tile_width)
            ok = o.write_tiles(spec.x, spec.x + spec.width, spec.y + y0, spec.y + y0 + img.height, spec.z, spec.z + 1,
                               type, data, xstride);
        else
            ok = o.write_scanlines(spec.y + y0, spec.y + y0 + img.height, spec.z, type, data, xstride);
        if (!ok)
            throw std::runtime_error(o.geterror());
    };
    bool plain = spec.channelformats.empty();
    for (size_t k = 0; k < chans.size(); ++k)
        plain = plain && chans[k].color == int(k);
    if (plain && spec.format == OIIO::TypeDesc::HALF) {
        // Narrow to half on all threads; OIIO then writes without converting
        const std::vector<Imath::half> hbuf = narrow_to_half_rows(img, int(chans.size()));
        put(OIIO::TypeDesc::HALF, hbuf.data(), OIIO::AutoStride);
        return;
    }
    if (plain) {
        // The first channels of the RGBA buffer, by stride (no copy)
        put(OIIO::TypeDesc::FLOAT, img.rgba.data(), 4 * sizeof(float));
        return;
    }
    // Native per-channel pixels: color converted by OIIO, pass-through channels copied as read
    size_t pixel_bytes = 0;
    std::vector<size_t> off;
    for (const OutChannel& c : chans) {
        off.push_back(pixel_bytes);
        pixel_bytes += c.type.size();
    }
    std::vector<unsigned char> native(pixel_bytes * w * h);
    for (size_t k = 0; k < chans.size(); ++k)
        if (chans[k].color >= 0)
            OIIO::parallel_convert_image(1, img.width, img.height, 1, img.rgba.data() + chans[k].color,
                                         OIIO::TypeDesc::FLOAT, 4 * sizeof(float), OIIO::stride_t(4 * sizeof(float) * w),
                                         OIIO::AutoStride, native.data() + off[k], chans[k].type,
                                         OIIO::stride_t(pixel_bytes), OIIO::stride_t(pixel_bytes * w), OIIO::AutoStride);
    if (pt && pb) {
        OIIO::parallel_for(int64_t(0), int64_t(h), [&](int64_t y) {
            for (size_t x = 0; x < w; ++x) {
                const unsigned char* s = pt + (size_t(y) * w + x) * pb;
                unsigned char* d = native.data() + (size_t(y) * w + x) * pixel_bytes;
                for (size_t k = 0; k < chans.size(); ++k)
                    if (chans[k].color < 0)
                        std::memcpy(d + off[k], s + chans[k].offset, chans[k].type.size());
            }
        }, par(0));
    }
    put(OIIO::TypeUnknown, native.data(), OIIO::AutoStride);
}

// What write_image writes: the format's writer, every part's header (the color part's
// rebuilt from the file it came from and the options), the color part's channels, and notes
struct OutputPlan {
    std::unique_ptr<OIIO::ImageOutput> o;
    std::vector<OIIO::ImageSpec> specs;
    int self = 0;  // the color part
    std::vector<OutChannel> chans;
    const FileLayout* L = nullptr;
    std::vector<std::string> notes;
};

OutputPlan plan_output(const std::string& path, const Image& img, const WriteOptions& opt);

// Attributes that steer a writer rather than describe the image: never read back, never noted
bool write_control(const std::string& name)
{
    static const char* prefixes[] = { "oiio:", "png:", "tiff:", "jpeg:", "openexr:" };
    for (const char* p : prefixes)
        if (OIIO::Strutil::istarts_with(name, p))
            return true;
    return OIIO::Strutil::iequals(name, "compression") || OIIO::Strutil::iequals(name, "planarconfig");
}

// PNG keeps string attributes only (as text chunks): every other described one becomes its text,
// exact (the shortest decimal that reads back as the same float or double, fmt's "{}": 0.18, not
// 0.17999999999999999): whiteLuminance 100 -> "100",
// chromaticities -> "0.64, 0.33, ...", screenWindowCenter -> "0, 0", framesPerSecond -> "24/1"
void textify_attributes(OIIO::ImageSpec& spec)
{
    static const char* native[] = { "XResolution", "YResolution", "ResolutionUnit", "ICCProfile" };
    for (OIIO::ParamValue& p : spec.extra_attribs) {
        const std::string name = p.name().string();
        if (p.type() == OIIO::TypeString || write_control(name)
            || std::any_of(std::begin(native), std::end(native), [&](const char* n) { return name == n; }))
            continue;
        const OIIO::TypeDesc t = p.type();
        std::string text;
        if (t.basetype == OIIO::TypeDesc::FLOAT || t.basetype == OIIO::TypeDesc::DOUBLE) {
            const size_t n = size_t(p.nvalues()) * t.numelements() * size_t(t.aggregate);
            for (size_t i = 0; i < n; ++i)
                text += (i ? ", " : "")
                        + (t.basetype == OIIO::TypeDesc::FLOAT
                               ? OIIO::Strutil::fmt::format("{}", static_cast<const float*>(p.data())[i])
                               : OIIO::Strutil::fmt::format("{}", static_cast<const double*>(p.data())[i]));
        } else {
            text = p.get_string(1 << 20);  // integers, rationals ("24/1"), string arrays
        }
        p = OIIO::ParamValue(name, text);
    }
}

// Opens `plan` on the guarded output's temporary file
void open_output(OutputPlan& plan, const std::string& tmp)
{
    OIIO::ImageOutput& o = *plan.o;
    const bool ok = plan.specs.size() > 1 ? o.open(tmp, int(plan.specs.size()), plan.specs.data())
                                          : o.open(tmp, plan.specs[0]);
    if (!ok)
        throw std::runtime_error(o.geterror());
}

// A writer's failure as one line naming the output; the temporary file removed
[[noreturn]] void fail_output(OutputPlan& plan, OutputFile& file, std::string err)
{
    if (err.empty())
        err = std::strerror(errno);
    std::replace(err.begin(), err.end(), '\n', ' ');
    plan.o.reset();
    file.discard();
    throw Error(file.name() + ": cannot write (" + err + ")");
}

}  // namespace

std::vector<std::string> write_image(const std::string& path, const Image& img, const WriteOptions& opt,
                                     const std::string& input_path)
{
    OutputFile file(path, { input_path }, opt.force);
    std::vector<std::string> notes = write_image(file, img, opt);
    file.commit();
    return notes;
}

namespace {

OutputPlan plan_output(const std::string& path, const Image& img, const WriteOptions& opt)
{
    auto o = OIIO::ImageOutput::create(path);
    if (!o)
        throw Error(path + ": cannot write this format (" + file_extension(path) + ")");
    const bool exr = file_extension(path) == ".exr";
    const std::string format = o->format_name();
    std::vector<std::string> notes;
    // The file the pixels came from, where they still fill its data window
    const FileLayout* L = layout_of(img);
    if (L && (L->spec.width != img.width || L->spec.height != img.height))
        L = nullptr;

    // Channels: the color layer where the file had it, the others where the format holds them
    const OIIO::TypeDesc color_type = depth_type(opt.depth, path, L);
    const bool alpha = opt.write_alpha && img.has_alpha && format_holds_alpha(path);
    std::vector<OutChannel> chans;
    auto push_color = [&]() {
        static const char* rgb[3] = { "R", "G", "B" };
        for (int c = 0; c < 3; ++c)
            chans.push_back({ L && !L->luminance ? L->spec.channelnames[L->color[c]] : (L ? L->prefix : "") + rgb[c],
                              color_type, c, 0 });
    };
    std::vector<std::string> dropped;
    if (L) {
        const OIIO::ImageSpec& s = L->spec;
        bool color_done = false;
        size_t pt_offset = 0;
        for (int c = 0; c < s.nchannels; ++c) {
            if (c == L->color[0] || c == L->color[1] || c == L->color[2]) {
                if (!color_done)
                    push_color();
                color_done = true;
            } else if (c == L->alpha) {
                if (alpha)
                    chans.push_back({ s.channelnames[c], color_type, 3, 0 });
            } else {
                if (exr)
                    chans.push_back({ s.channelnames[c], s.channelformat(c), -1, pt_offset });
                else
                    dropped.push_back(s.channelnames[c]);
                pt_offset += s.channelformat(c).size();
            }
        }
    } else {
        push_color();
        if (alpha)
            chans.push_back({ "A", color_type, 3, 0 });
    }
    if (!dropped.empty())
        notes.push_back(path + ": " + format + " holds no extra channels: " + OIIO::Strutil::join(dropped, ",")
                        + " not written (write .exr to keep them)");

    OIIO::ImageSpec spec(img.width, img.height, int(chans.size()), color_type);
    if (L) {
        // The part's header: windows, attributes, tile size
        spec = L->spec;
        spec.nchannels = int(chans.size());
        spec.format = color_type;
        spec.channelnames.clear();
        spec.channelformats.clear();
        for (const std::string& a : rewritten_attributes())
            spec.erase_attribute(a);
        // A previous run's provenance goes where this write adds its own: a stale value (0.2's
        // ocio-tonemap:exposure_stops, another run's :look) would describe other pixels
        if (std::any_of(opt.attributes.begin(), opt.attributes.end(),
                        [](const auto& kv) { return kv.first.rfind(kProvenancePrefix, 0) == 0; }))
            spec.erase_attribute(std::string(kProvenancePrefix) + ".*");
        if (opt.display_referred)
            spec.erase_attribute("whiteLuminance");
        if (!opt.color_space.empty())
            spec.erase_attribute("oiio:Gamma");
        if (!exr) {
            spec.erase_attribute("compression");
            spec.erase_attribute("openexr:.*");
            if (spec.x || spec.y || spec.full_x != spec.x || spec.full_y != spec.y || spec.full_width != spec.width
                || spec.full_height != spec.height)
                notes.push_back(path + ": " + format + " has no data and display windows: the data window ("
                                + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " at "
                                + std::to_string(spec.x) + "," + std::to_string(spec.y) + ") is written at 0,0");
            spec.x = spec.y = 0;
            spec.full_x = spec.full_y = 0;
            spec.full_width = spec.width, spec.full_height = spec.height;
        }
        if (spec.tile_width && !o->supports("tiles"))
            spec.tile_width = spec.tile_height = spec.tile_depth = 0;
    }
    bool mixed = false;
    for (const OutChannel& c : chans) {
        spec.channelnames.push_back(c.name);
        mixed = mixed || c.type != color_type;
    }
    if (mixed)
        for (const OutChannel& c : chans)
            spec.channelformats.push_back(c.type);
    spec.alpha_channel = spec.z_channel = -1;
    for (size_t k = 0; k < chans.size(); ++k) {
        if (chans[k].color == 3)
            spec.alpha_channel = int(k);
        if (chans[k].name == "Z" || chans[k].name == "z")
            spec.z_channel = int(k);
    }
    // The format's compression, checked for this path's format (the CLI checked it before the work)
    const std::string comp = opt.compression.empty() ? std::string() : parse_compression_for(opt.compression, format, path);
    if ((format == "tiff" || format == "jpeg") && !comp.empty())
        spec.attribute("compression", comp);
    if (format == "png")  // "zip:N"
        spec.attribute("png:compressionLevel", comp.empty() ? kPngZipLevel : std::atoi(comp.c_str() + 4));
    if (exr) {
        if (!comp.empty())
            spec.attribute("compression", comp);
        else if (!L || spec.get_string_attribute("compression").empty())
            spec.attribute("compression", "zip");
        if (opt.chromaticities) {
            const auto& c = *opt.chromaticities;
            const float v[8] = { float(c.rx), float(c.ry), float(c.gx), float(c.gy),
                                 float(c.bx), float(c.by), float(c.wx), float(c.wy) };
            spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), v);
        }
        if (opt.white_luminance)
            spec.attribute("whiteLuminance", float(*opt.white_luminance));
    }
    if (!opt.color_space.empty())
        spec.attribute("oiio:ColorSpace", opt.color_space);
    for (const auto& [name, value] : opt.attributes) {
        if (const std::string* s = std::get_if<std::string>(&value))
            spec.attribute(name, *s);
        else if (exr || format == "png")  // PNG: as its text, every digit
            spec.attribute(name, OIIO::TypeDesc::DOUBLE, &std::get<double>(value));
        else
            spec.attribute(name, float(std::get<double>(value)));
    }
    if (format == "png")
        textify_attributes(spec);

    // The file's other parts, where the format holds several
    std::vector<OIIO::ImageSpec> specs = { spec };
    int self = 0;
    if (L && L->parts.size() > 1) {
        if (exr && o->supports("multiimage")) {
            specs.clear();
            for (size_t i = 0; i < L->parts.size(); ++i)
                specs.push_back(int(i) == L->part ? spec : L->parts[i].spec);
            self = L->part;
            // OpenEXR: the parts of a file share one chromaticities attribute
            for (OIIO::ImageSpec& s : specs)
                if (const OIIO::ParamValue* c = spec.find_attribute("chromaticities"))
                    s.attribute("chromaticities", c->type(), c->data());
            // OpenImageIO writes one layout per multi-part file: mixed tiled and scanline parts go scanline
            bool tiled = false, scanline = false;
            for (const OIIO::ImageSpec& s : specs)
                (s.tile_width ? tiled : scanline) = true;
            if (tiled && scanline) {
                notes.push_back(path + ": its parts are written as scanlines (OpenImageIO cannot write tiled and "
                                       "scanline parts in one file)");
                for (OIIO::ImageSpec& s : specs)
                    s.tile_width = s.tile_height = s.tile_depth = 0;
            }
        } else {
            notes.push_back(path + ": " + format + " holds one part: the other " + std::to_string(L->parts.size() - 1)
                            + " parts of " + L->path + " are not written (write .exr to keep them)");
        }
    }

    OutputPlan plan;
    plan.o = std::move(o);
    plan.specs = std::move(specs);
    plan.self = self;
    plan.chans = std::move(chans);
    plan.L = L;
    plan.notes = std::move(notes);
    return plan;
}

// After the write: the attributes the format did not keep (TIFF and JPEG keep only the ones they
// know), read back from the file's header, go into the notes, so that none is lost silently
void note_lost_attributes(OutputPlan& plan, const std::string& tmp, const std::string& path)
{
    const std::string format = plan.o->format_name();
    if (format == "openexr")
        return;
    auto in = OIIO::ImageInput::create(format);
    OIIO::ImageSpec back;
    if (!in || !in->open(tmp, back))
        return;
    in->close();
    // Where a writer keeps an attribute under another name (PNG's Title and Description chunks),
    // or a reader drops one equal to another (TIFF: IPTC:Caption = ImageDescription)
    static const std::pair<const char*, const char*> kAliases[] = {
        { "name", "DocumentName" }, { "description", "ImageDescription" }, { "Description", "ImageDescription" },
        { "IPTC:Caption", "ImageDescription" }, { "IPTC:OriginatingProgram", "Software" } };
    const OIIO::ImageSpec& wrote = plan.specs[size_t(plan.self)];
    std::vector<std::string> lost;
    for (const OIIO::ParamValue& p : wrote.extra_attribs) {
        const std::string name = p.name().string();
        if (name == "oiio:ColorSpace") {  // the encoding's tag: kept only where it reads back the same
            if (back.get_string_attribute(name) != wrote.get_string_attribute(name))
                lost.push_back(name + " '" + std::string(wrote.get_string_attribute(name)) + "'");
            continue;
        }
        if (write_control(name) || back.find_attribute(name))
            continue;
        const auto alias = std::find_if(std::begin(kAliases), std::end(kAliases),
                                        [&](const auto& a) { return name == a.first; });
        if (alias != std::end(kAliases) && back.find_attribute(alias->second))
            continue;
        // Defaults a reader leaves out: square pixels, JPEG's density of 1 (no resolution)
        const float v = wrote.get_float_attribute(name, -1.0f);
        if ((name == "PixelAspectRatio" && v == 1.0f)
            || ((name == "XResolution" || name == "YResolution") && v >= 0.0f && v <= 1.0f)
            || (name == "ResolutionUnit" && !back.find_attribute("XResolution")))
            continue;
        lost.push_back(name);
    }
    if (!lost.empty())
        plan.notes.push_back(path + ": " + format + " holds no attribute " + OIIO::Strutil::join(lost, ", ")
                             + ": not written (write .exr" + (format == "png" ? "" : ", or .png as text,")
                             + " to keep them)");
}

}  // namespace

std::vector<std::string> write_image(OutputFile& file, const Image& img, const WriteOptions& opt)
{
    OutputPlan plan = plan_output(file.target(), img, opt);
    const FileLayout* L = plan.L;
    // Into the guarded output's temporary file (beside the target); the caller commits
    const std::string tmp = file.temp_path();
    try {
        open_output(plan, tmp);
        OIIO::ImageOutput& o = *plan.o;
        for (size_t i = 0; i < plan.specs.size(); ++i) {
            if (i > 0 && !o.open(tmp, plan.specs[i], OIIO::ImageOutput::AppendSubimage))
                throw std::runtime_error(o.geterror());
            if (int(i) == plan.self)
                write_rows(o, plan.specs[i], img, plan.chans, L ? L->passthrough_pixels.data() : nullptr,
                           L ? L->passthrough_bytes : 0, 0, &opt.progress);
            else if (!o.write_image(OIIO::TypeUnknown, L->parts[i].pixels.data()))
                throw std::runtime_error(o.geterror());
        }
        if (!o.close())
            throw std::runtime_error(o.geterror());
    } catch (const std::exception& e) {
        fail_output(plan, file, e.what());
    }
    note_lost_attributes(plan, tmp, file.target());
    return plan.notes;
}

}  // namespace otm

// --- Frames in bands (io/bands.h) ---

namespace otm {

struct BandReader::State {
    std::string path;
    OpenPart op;
    Image header;
};

BandReader::BandReader(const std::string& path, const ReadOptions& ro) : s_(std::make_unique<State>())
{
    s_->path = path;
    std::optional<OpenPart> opened = open_part(path, ro);
    if (!opened)
        throw Error(path + ": a luminance/chroma (RY, BY) OpenEXR is read whole, and this one is above --max-memory; "
                           "pass a larger --max-memory");
    if (opened->specs.size() > 1)
        throw Error(path + ": a file of " + std::to_string(opened->specs.size())
                    + " parts is read whole, and this one is above --max-memory; pass a larger --max-memory, or "
                      "split the colour part out first (oiiotool " + path + " --subimage NAME -o PART.exr)");
    s_->op = std::move(*opened);
    const OIIO::ImageSpec& spec = s_->op.specs[0];
    check_size(spec, path);
    s_->op.layout->parts.push_back(RawPart{ spec, {} });
    Image& h = s_->header;
    h.width = spec.width;
    h.height = spec.height;
    read_metadata(h, s_->op, path);
    h.file = s_->op.layout;
}

BandReader::~BandReader() = default;

const Image& BandReader::header() const { return s_->header; }

int BandReader::band_rows(int target) const
{
    const OIIO::ImageSpec& spec = s_->op.specs[0];
    int unit = kStatsBandRows;
    if (spec.tile_height > 0)
        unit = std::lcm(unit, spec.tile_height);
    return std::max(1, target / unit) * unit;
}

size_t BandReader::bytes_per_pixel() const
{
    const OIIO::ImageSpec& spec = s_->op.specs[0];
    // The file's samples, RGBA float, pass-through; the writer's native copy (at most as much again)
    return spec.pixel_bytes(true) + 2 * (4 * sizeof(float) + s_->op.layout->passthrough_bytes);
}

void BandReader::read(int y0, int rows, Image& band, std::vector<unsigned char>& passthrough)
{
    const OIIO::ImageSpec& spec = s_->op.specs[0];
    rows = std::min(rows, spec.height - y0);
    band.width = spec.width;
    band.height = rows;
    band.rgba.resize(size_t(spec.width) * size_t(rows) * 4);
    copy_description(s_->header, band);
    passthrough.resize(s_->op.layout->passthrough_bytes * size_t(spec.width) * size_t(rows));
    const std::unique_ptr<unsigned char[]> buf = read_native_rows(*s_->op.in, 0, spec, y0, rows, s_->path);
    unpack_rows(buf.get(), rows, spec, s_->op.cl, *s_->op.layout, band, passthrough.data());
}

struct BandWriter::State {
    OutputFile* file = nullptr;
    OutputPlan plan;
    bool open = false;
};

BandWriter::BandWriter(OutputFile& file, const Image& header, const WriteOptions& opt) : s_(std::make_unique<State>())
{
    s_->file = &file;
    s_->plan = plan_output(file.target(), header, opt);
    if (s_->plan.specs.size() != 1)
        throw Error(file.name() + ": cannot write a file of several parts in bands");
    try {
        open_output(s_->plan, file.temp_path());
    } catch (const std::exception& e) {
        fail_output(s_->plan, file, e.what());
    }
    s_->open = true;
}

BandWriter::~BandWriter()
{
    if (s_ && s_->open) {
        s_->plan.o.reset();
        s_->file->discard();
    }
}

void BandWriter::write(int y0, const Image& band, const std::vector<unsigned char>& passthrough)
{
    const FileLayout* L = s_->plan.L;
    try {
        write_rows(*s_->plan.o, s_->plan.specs[0], band, s_->plan.chans, passthrough.data(),
                   L ? L->passthrough_bytes : 0, y0);
    } catch (const std::exception& e) {
        s_->open = false;
        fail_output(s_->plan, *s_->file, e.what());
    }
}

std::vector<std::string> BandWriter::close()
{
    s_->open = false;
    if (!s_->plan.o->close())
        fail_output(s_->plan, *s_->file, s_->plan.o->geterror());
    note_lost_attributes(s_->plan, s_->file->temp_path(), s_->file->target());
    return s_->plan.notes;
}

const Names<PixelDepth>& depth_names()
{
    static const Names<PixelDepth> names{ { PixelDepth::UInt8, "8" }, { PixelDepth::UInt16, "16" },
                                          { PixelDepth::Half, "half" }, { PixelDepth::Float, "float" } };
    return names;
}

}  // namespace otm
