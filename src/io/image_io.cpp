#include "ocio_tonemap/image_io.h"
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
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <system_error>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace fs = std::filesystem;

namespace otm {

static std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

static std::string extension(const std::string& path) { return lower(fs::path(path).extension().string()); }

bool is_integer_format(const std::string& path)
{
    const std::string e = extension(path);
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

static bool needs_exr_rgba(const OIIO::ImageSpec& spec)
{
    for (const auto& n : spec.channelnames)
        if (n == "RY" || n == "BY")
            return true;
    return false;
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

Image read_image(const std::string& path)
{
    preflight_input(path);  // io/preflight.h: not a regular file, PFM header, working memory
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::string err = OIIO::geterror();
        // OIIO 2.4 refuses subsampled luminance/chroma EXRs; OpenEXR itself reads them
        if (extension(path) == ".exr" && err.find("ubsampled") != std::string::npos)
            return read_exr_rgba(path);
        std::replace(err.begin(), err.end(), '\n', ' ');
        throw Error(path + ": cannot read image (" + (err.empty() ? "unknown format" : err) + ")");
    }
    const OIIO::ImageSpec spec = in->spec();
    if (needs_exr_rgba(spec)) {
        in->close();
        return read_exr_rgba(path);
    }
    if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1)
        throw Error(path + ": unsupported image size " + std::to_string(spec.width) + "x"
                    + std::to_string(spec.height) + "x" + std::to_string(spec.depth));

    // Map channels by name: unprefixed R,G,B[,A], or Y[,A], or one channel of any colour
    auto find = [&](std::initializer_list<const char*> names) -> int {
        for (const char* n : names)
            for (int c = 0; c < spec.nchannels; ++c)
                if (spec.channelnames[c] == n)
                    return c;
        return -1;
    };
    int r = find({ "R", "r", "red" }), g = find({ "G", "g", "green" }), b = find({ "B", "b", "blue" });
    int y = find({ "Y", "y" }), a = find({ "A", "a", "alpha" });
    bool lum = false;
    if (r < 0 || g < 0 || b < 0) {
        if (y < 0) {
            int colour = r >= 0 ? r : (g >= 0 ? g : b);
            const int colour_count = (r >= 0) + (g >= 0) + (b >= 0);
            if (colour_count == 1)
                y = colour;
        }
        if (y < 0) {
            throw Error(path + ": cannot interpret channels (" + OIIO::Strutil::join(spec.channelnames, ",")
                        + "); expected R,G,B[,A] or a single luminance channel Y[,A]");
        }
        lum = true;
        r = g = b = y;
    }

    // Every channel in the file's own sample type. Scanline files go through
    // read_native_scanlines: ImageInput::read_image allocates a buffer of at least 256
    // scanlines whatever the image's height (8 GB for a fuzzed 2.7M-pixel-wide float file).
    // Tiled files, and files with a type per channel (read as float), take read_image.
    const bool uniform = spec.channelformats.empty();
    const OIIO::TypeDesc native = uniform ? spec.format : OIIO::TypeDesc(OIIO::TypeDesc::FLOAT);
    const int nc = spec.nchannels;
    const size_t w = size_t(spec.width), h = size_t(spec.height), pixel_bytes = native.size() * size_t(nc);
    std::unique_ptr<unsigned char[]> buf(new unsigned char[pixel_bytes * w * h]);  // every byte read below
    const bool ok = uniform && spec.tile_width == 0
                        ? in->read_native_scanlines(0, 0, spec.y, spec.y + spec.height, spec.z, 0, nc, buf.get())
                        : in->read_image(0, 0, 0, nc, native, buf.get());
    if (!ok) {
        std::string err = in->geterror();
        std::replace(err.begin(), err.end(), '\n', ' ');
        throw Error(path + ": cannot read pixels (" + err + ")");
    }
    // To RGBA float, by OIIO's conversion on all threads: R, G, B[, A] in order in one pass,
    // other layouts one channel at a time
    Image img = Image::make_for_overwrite(spec.width, spec.height);
    img.has_alpha = a >= 0;
    img.luminance_only = lum;
    auto convert = [&](int src_channel, int count, int dst_channel) {
        OIIO::parallel_convert_image(count, spec.width, spec.height, 1, buf.get() + size_t(src_channel) * native.size(),
                                     native, OIIO::stride_t(pixel_bytes), OIIO::stride_t(pixel_bytes * w),
                                     OIIO::AutoStride, img.rgba.data() + dst_channel, OIIO::TypeDesc::FLOAT,
                                     4 * sizeof(float), OIIO::stride_t(4 * sizeof(float) * w), OIIO::AutoStride);
    };
    if (r == 0 && g == 1 && b == 2 && (a < 0 || a == 3)) {
        convert(0, a == 3 ? 4 : 3, 0);
    } else {
        convert(r, 1, 0);
        convert(g, 1, 1);
        convert(b, 1, 2);
        if (a >= 0)
            convert(a, 1, 3);
    }
    if (a < 0)
        OIIO::parallel_for(int64_t(0), int64_t(h), [&](int64_t y) {
            float* p = img.pixel(size_t(y) * w);
            for (size_t x = 0; x < w; ++x)
                p[4 * x + 3] = 1.0f;
        }, par(0));
    img.source_format = in->format_name();
    if (const OIIO::ParamValue* c = spec.find_attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8))) {
        const float* v = static_cast<const float*>(c->data());
        img.chromaticities = { v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7] };
        img.chromaticities_from_file = true;
        check_chromaticities(path, img.chromaticities);
    }
    if (const OIIO::ParamValue* wl = spec.find_attribute("whiteLuminance", OIIO::TypeDesc::FLOAT))
        img.white_luminance = *static_cast<const float*>(wl->data());
    return img;
}

static OIIO::TypeDesc depth_type(PixelDepth d, const std::string& path)
{
    switch (d) {
    case PixelDepth::UInt8: return OIIO::TypeDesc::UINT8;
    case PixelDepth::UInt16: return OIIO::TypeDesc::UINT16;
    case PixelDepth::Half: return OIIO::TypeDesc::HALF;
    case PixelDepth::Float: return OIIO::TypeDesc::FLOAT;
    case PixelDepth::Auto: break;
    }
    const std::string e = extension(path);
    if (e == ".tif" || e == ".tiff")
        return OIIO::TypeDesc::UINT16;
    if (is_integer_format(path))
        return OIIO::TypeDesc::UINT8;
    return OIIO::TypeDesc::FLOAT;
}

void write_image(const std::string& path, const Image& img, const WriteOptions& opt,
                 const std::string& input_path)
{
    OutputFile file(path, { input_path }, opt.force);
    write_image(file, img, opt);
    file.commit();
}

void write_image(OutputFile& file, const Image& img, const WriteOptions& opt)
{
    const std::string& path = file.target();
    auto probe = OIIO::ImageOutput::create(path);
    if (!probe)
        throw Error(path + ": cannot write this format (" + extension(path) + ")");

    const int nc = (opt.write_alpha && img.has_alpha && format_holds_alpha(path)) ? 4 : 3;
    OIIO::ImageSpec spec(img.width, img.height, nc, depth_type(opt.depth, path));
    if (nc == 4)
        spec.alpha_channel = 3;
    if (extension(path) == ".exr") {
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

    // Into the guarded output's temporary file (beside the target); the caller commits
    const std::string tmp = file.temp_path();
    auto o = OIIO::ImageOutput::create(path);
    bool ok = o->open(tmp, spec);
    if (ok) {
        if (spec.format == OIIO::TypeDesc::HALF) {
            // Narrow to half on all threads; OIIO then writes without converting
            const std::vector<Imath::half> h = narrow_to_half_rows(img, nc);
            ok = o->write_image(OIIO::TypeDesc::HALF, h.data());
        } else {
            // The first nc channels of the RGBA buffer, by stride (no copy)
            ok = o->write_image(OIIO::TypeDesc::FLOAT, img.rgba.data(), 4 * sizeof(float));
        }
        ok = o->close() && ok;
    }
    if (!ok) {
        std::string err = o->geterror();
        std::replace(err.begin(), err.end(), '\n', ' ');
        o.reset();
        file.discard();
        throw Error(file.name() + ": cannot write (" + (err.empty() ? std::string(std::strerror(errno)) : err) + ")");
    }
}

}  // namespace otm
