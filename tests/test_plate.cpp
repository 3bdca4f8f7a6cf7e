// Plates come out with everything compositing depends on: pixel type, compression, every
// attribute, the windows, the channels that are not the colour layer (bit for bit), the other
// parts and views, the tile layout. Fixtures from tests/plates.h (written by OpenEXR itself);
// outputs are checked attribute by attribute, window by window and channel by channel.
#include "helpers.h"
#include "plates.h"

#include <ImfInputFile.h>
#include <ImfMultiPartInputFile.h>
#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>

namespace fs = std::filesystem;
using namespace otm;
using namespace otm::test;
namespace P = otm::test::plates;

namespace {

// Every subimage's header, by OIIO
std::vector<OIIO::ImageSpec> specs_of(const std::string& path)
{
    std::vector<OIIO::ImageSpec> v;
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in) << path << ": " << OIIO::geterror();
    if (!in)
        return v;
    for (int s = 0; in->seek_subimage(s, 0); ++s)
        v.push_back(in->spec());
    return v;
}

// One channel of one part as bytes: in its own sample type, or in `as` where given
std::vector<unsigned char> channel_bytes(const std::string& path, int part, const std::string& channel,
                                         OIIO::TypeDesc as = OIIO::TypeUnknown)
{
    auto in = OIIO::ImageInput::open(path);
    if (!in || !in->seek_subimage(part, 0))
        return {};
    const OIIO::ImageSpec s = in->spec();
    const int c = s.channelindex(channel);
    if (c < 0)
        return {};
    const OIIO::TypeDesc t = as == OIIO::TypeUnknown ? s.channelformat(c) : as;
    std::vector<unsigned char> b(size_t(s.width) * s.height * t.size());
    if (!in->read_image(part, 0, c, c + 1, t, b.data()))
        return {};
    return b;
}

// One channel of one part as float
std::vector<float> channel_floats(const std::string& path, int part, const std::string& channel)
{
    const std::vector<unsigned char> b = channel_bytes(path, part, channel, OIIO::TypeDesc::FLOAT);
    std::vector<float> f(b.size() / sizeof(float));
    if (!f.empty())
        std::memcpy(f.data(), b.data(), f.size() * sizeof(float));
    return f;
}

// The compressed image stream of a PNG: its IDAT chunks' data, concatenated (the text chunks,
// which hold the command line, left out)
std::string png_idat(const std::string& path)
{
    std::ifstream f(path, std::ios::binary);
    const std::string b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::string idat;
    for (size_t at = 8; at + 12 <= b.size();) {
        const auto* u = reinterpret_cast<const unsigned char*>(b.data() + at);
        const size_t len = (size_t(u[0]) << 24) | (size_t(u[1]) << 16) | (size_t(u[2]) << 8) | size_t(u[3]);
        if (b.compare(at + 4, 4, "IDAT") == 0)
            idat += b.substr(at + 8, len);
        at += 12 + len;
    }
    return idat;
}

// Attributes of `in` the tool updates or removes by design (README, "What is kept")
const std::set<std::string> kRewritten = { "Software", "oiio:ColorSpace", "oiio:subimages", "openexr:chunkCount",
                                           "whiteLuminance", "chromaticities" };

// An attribute of the plate that another format should carry: not one the tool rewrites, not the
// EXR's own encoding (compression, openexr:*, oiio:*)
bool describes_image(const std::string& name)
{
    return !kRewritten.count(name) && name != "compression" && !OIIO::Strutil::istarts_with(name, "openexr:")
           && !OIIO::Strutil::istarts_with(name, "oiio:");
}

// Every attribute of `in` is in `out`, of the same type and value, except kRewritten
void expect_attributes_kept(const OIIO::ImageSpec& in, const OIIO::ImageSpec& out, const std::string& what)
{
    for (const OIIO::ParamValue& p : in.extra_attribs) {
        const std::string name = p.name().string();
        if (kRewritten.count(name))
            continue;
        const OIIO::ParamValue* q = out.find_attribute(name);
        ASSERT_TRUE(q) << what << ": attribute " << name << " dropped";
        EXPECT_EQ(q->type(), p.type()) << what << ": attribute " << name;
        EXPECT_EQ(q->get_string(), p.get_string()) << what << ": attribute " << name;
    }
}

void expect_windows_kept(const OIIO::ImageSpec& in, const OIIO::ImageSpec& out, const std::string& what)
{
    EXPECT_EQ(out.x, in.x) << what;
    EXPECT_EQ(out.y, in.y) << what;
    EXPECT_EQ(out.width, in.width) << what;
    EXPECT_EQ(out.height, in.height) << what;
    EXPECT_EQ(out.full_x, in.full_x) << what;
    EXPECT_EQ(out.full_y, in.full_y) << what;
    EXPECT_EQ(out.full_width, in.full_width) << what;
    EXPECT_EQ(out.full_height, in.full_height) << what;
}

// The same colour pixels in a plain RGB(A) float file at the origin: what the tool must give
// for the colour channels of the plate
std::string plain_twin(const std::string& dir, const std::string& plate, int part, bool alpha)
{
    const std::string path = dir + "/plain_twin.exr";
    const auto specs = specs_of(plate);
    const OIIO::ImageSpec& s = specs.at(part);
    Image img = Image::make(s.width, s.height);
    const char* names[4] = { "R", "G", "B", "A" };
    for (int c = 0; c < (alpha ? 4 : 3); ++c) {
        const std::vector<float> v = channel_floats(plate, part, names[c]);
        for (size_t i = 0; i < v.size(); ++i)
            img.pixel(i)[c] = v[i];
    }
    img.has_alpha = alpha;
    WriteOptions wo;
    wo.depth = PixelDepth::Float;
    wo.chromaticities = read_image(plate).chromaticities;  // the same luminance weights, to the bit
    write_image(path, img, wo);
    return path;
}

// The file's channels other than R, G, B, A, in the file's order
std::vector<std::string> non_color_channels(const std::string& path)
{
    std::vector<std::string> v;
    const std::vector<OIIO::ImageSpec> specs = specs_of(path);
    for (const std::string& c : specs.at(0).channelnames)
        if (c != "R" && c != "G" && c != "B" && c != "A")
            v.push_back(c);
    return v;
}

// The command's stdout alone (its stderr goes to the test's log)
std::string stdout_of(const std::string& args)
{
    std::string out;
    FILE* p = popen((quote(cli()) + " " + args).c_str(), "r");
    char buf[4096];
    for (size_t n; p && (n = fread(buf, 1, sizeof buf, p)) > 0;)
        out.append(buf, n);
    EXPECT_EQ(p ? pclose(p) : -1, 0) << args;
    return out;
}

std::string ok(const std::string& args)
{
    const RunResult r = run(quote(cli()) + " " + args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.output;
    return r.output;
}

}  // namespace

TEST(Plate, AttributesWindowsChannelsTypeAndCompressionSurviveApply)
{
    const std::string dir = temp_dir("plate_vfx");
    const std::string in = dir + "/plate.exr", out = dir + "/out.exr";
    P::write(in, { P::vfx_plate() });
    ok("apply " + quote(in) + " -o " + quote(out) + " --key 0.18");
    const auto si = specs_of(in), so = specs_of(out);
    ASSERT_EQ(so.size(), 1u);
    // Pixel type and compression follow the input: half DWAA at level 45
    EXPECT_EQ(so[0].channelformat(0), OIIO::TypeDesc::HALF);
    EXPECT_EQ(so[0].get_string_attribute("compression"), "dwaa");
    EXPECT_EQ(so[0].get_float_attribute("openexr:dwaCompressionLevel"), 45.0f);
    expect_attributes_kept(si[0], so[0], "apply");
    expect_windows_kept(si[0], so[0], "apply");
    // The scene-referred whiteLuminance would be false of display-encoded pixels: removed
    EXPECT_FALSE(so[0].find_attribute("whiteLuminance"));
    // Channels: the same names in the same order, each in its own type
    ASSERT_EQ(so[0].channelnames, si[0].channelnames);
    for (int c = 0; c < si[0].nchannels; ++c)
        EXPECT_EQ(so[0].channelformat(c), si[0].channelformat(c)) << si[0].channelnames[c];
    // Pass-through channels bit for bit (NaN, Inf, denormals and 1e30 among them). DWAA is lossy
    // for half channels named *.R/G/B (OpenEXR's DWA classification), which it re-encodes: of
    // those, the next test checks a lossless plate.
    for (const char* c : { "A", "Z", "id", "mask" })
        EXPECT_EQ(channel_bytes(out, 0, c), channel_bytes(in, 0, c)) << c;
    // Provenance: what made it, with the numbers to re-render it
    EXPECT_EQ(so[0].get_string_attribute("Software").substr(0, 13), "ocio-tonemap ");
    EXPECT_EQ(so[0].get_string_attribute("ocio-tonemap:operator"), "reinhard");
    EXPECT_EQ(so[0].get_float_attribute("ocio-tonemap:key"), 0.18f);
    const double la = so[0].get_float_attribute("ocio-tonemap:log_average");
    const double scale = so[0].get_float_attribute("ocio-tonemap:scale");
    EXPECT_NEAR(scale, 0.18 / la, 1e-6 * scale);  // Reinhard 2002, eq. 2: s = a / L_w
    EXPECT_NEAR(so[0].get_float_attribute("ocio-tonemap:scale_stops"), std::log2(scale), 1e-6);
}

// A rendered file rendered again (or one from 0.2): the previous run's ocio-tonemap:* provenance
// is replaced, not kept beside this run's (a stale :look or 0.2's :exposure_stops would describe
// other pixels); other attributes stay
TEST(Plate, PreviousProvenanceIsReplaced)
{
    const std::string dir = temp_dir("plate_provenance");
    const std::string in = dir + "/in.exr", out = dir + "/out.exr";
    OIIO::ImageSpec spec(8, 4, 3, OIIO::TypeDesc::FLOAT);
    spec.attribute("ocio-tonemap:exposure_stops", 5.0f);
    spec.attribute("ocio-tonemap:look", "Ward 1994");
    spec.attribute("studio:shot", "sh010");
    std::vector<float> px(8 * 4 * 3, 0.25f);
    auto o = OIIO::ImageOutput::create(in);
    ASSERT_TRUE(o && o->open(in, spec) && o->write_image(OIIO::TypeDesc::FLOAT, px.data()) && o->close());
    ok("apply " + quote(in) + " -o " + quote(out));
    const OIIO::ImageSpec so = specs_of(out)[0];
    EXPECT_FALSE(so.find_attribute("ocio-tonemap:exposure_stops"));
    EXPECT_FALSE(so.find_attribute("ocio-tonemap:look"));
    EXPECT_EQ(so.get_string_attribute("studio:shot"), "sh010");
    EXPECT_EQ(so.get_string_attribute("ocio-tonemap:operator"), "reinhard");
    EXPECT_TRUE(so.find_attribute("ocio-tonemap:scale_stops"));
    // bloom records its own command: the same
    ok("bloom " + quote(in) + " -o " + quote(dir + "/bloom.exr") + " --radius 2");
    const OIIO::ImageSpec sb = specs_of(dir + "/bloom.exr")[0];
    EXPECT_FALSE(sb.find_attribute("ocio-tonemap:look"));
    EXPECT_NE(sb.get_string_attribute("ocio-tonemap:command").find(" bloom "), std::string::npos);
    EXPECT_EQ(sb.get_string_attribute("studio:shot"), "sh010");
}

TEST(Plate, PassThroughChannelsBitExactAndColorMatchesPlainFile)
{
    const std::string dir = temp_dir("plate_lossless");
    const std::string in = dir + "/plate.exr", out = dir + "/out.exr", twin_out = dir + "/twin_out.exr";
    P::Part p = P::vfx_plate();
    p.compression = Imf::PIZ_COMPRESSION;
    P::write(in, { p });
    ok("apply " + quote(in) + " -o " + quote(out) + " --depth float");
    for (const char* c : { "Z", "diffuse.R", "diffuse.G", "diffuse.B", "id", "mask" })
        EXPECT_EQ(channel_bytes(out, 0, c), channel_bytes(in, 0, c)) << c;
    EXPECT_EQ(channel_floats(out, 0, "A"), channel_floats(in, 0, "A"));  // alpha is colour: float now
    EXPECT_EQ(specs_of(out)[0].get_string_attribute("compression"), "piz");
    EXPECT_EQ(specs_of(out)[0].channelformat(0), OIIO::TypeDesc::FLOAT);  // --depth overrides
    // The colour channels are what the same pixels give in a plain file: the statistics are of the
    // data window and nothing else
    ok("apply " + quote(plain_twin(dir, in, 0, true)) + " -o " + quote(twin_out) + " --depth float");
    for (const char* c : { "R", "G", "B" })
        EXPECT_EQ(channel_floats(out, 0, c), channel_floats(twin_out, 0, c)) << c;
    // analyze measures the same pixels and reports the windows
    const auto plate = nlohmann::json::parse(stdout_of("analyze " + quote(in) + " --json"));
    const auto twin = nlohmann::json::parse(stdout_of("analyze " + quote(dir + "/plain_twin.exr") + " --json"));
    EXPECT_EQ(plate["log_average"], twin["log_average"]);
    EXPECT_EQ(plate["p99"], twin["p99"]);
    EXPECT_EQ(plate["file"]["data_window"], nlohmann::json({ 10, -5, 64, 48 }));
    EXPECT_EQ(plate["file"]["display_window"], nlohmann::json({ 0, 0, 100, 80 }));
    EXPECT_EQ(plate["file"]["passthrough_channels"], nlohmann::json(non_color_channels(in)));
}

TEST(Plate, EveryCompressionIsKept)
{
    const std::string dir = temp_dir("plate_compression");
    const std::pair<Imf::Compression, const char*> all[] = {
        { Imf::NO_COMPRESSION, "none" }, { Imf::RLE_COMPRESSION, "rle" },     { Imf::ZIPS_COMPRESSION, "zips" },
        { Imf::ZIP_COMPRESSION, "zip" }, { Imf::PIZ_COMPRESSION, "piz" },     { Imf::PXR24_COMPRESSION, "pxr24" },
        { Imf::B44_COMPRESSION, "b44" }, { Imf::B44A_COMPRESSION, "b44a" },   { Imf::DWAA_COMPRESSION, "dwaa" },
        { Imf::DWAB_COMPRESSION, "dwab" },
    };
    for (const auto& [c, name] : all) {
        P::Part p;
        p.compression = c;
        p.channels = { { "R" }, { "G" }, { "B" }, { "Z", Imf::FLOAT } };
        const std::string in = dir + "/" + name + ".exr", out = dir + "/" + name + "_out.exr";
        P::write(in, { p });
        ok("apply " + quote(in) + " -o " + quote(out));
        const auto so = specs_of(out);
        ASSERT_EQ(so.size(), 1u);
        EXPECT_EQ(so[0].get_string_attribute("compression"), std::string(name));
        // Z is float: lossless in every codec but pxr24 (24-bit float)
        if (c != Imf::PXR24_COMPRESSION) {
            EXPECT_EQ(channel_bytes(out, 0, "Z"), channel_bytes(in, 0, "Z")) << name;
        }
    }
    // --compression overrides; a bad name is a usage error naming the option and the choices
    const std::string in = dir + "/zip.exr", out = dir + "/override.exr";
    ok("apply " + quote(in) + " -o " + quote(out) + " --compression dwab:100");
    EXPECT_EQ(specs_of(out)[0].get_string_attribute("compression"), "dwab");
    const RunResult bad = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(dir + "/bad.exr")
                              + " --compression lzma");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.output.find("ocio-tonemap: --compression: 'lzma' is not an EXR compression; expected none, rle, zips, "
                              "zip, piz, pxr24, b44, b44a, dwaa or dwab"),
              std::string::npos)
        << bad.output;
    EXPECT_FALSE(fs::exists(dir + "/bad.exr"));
}

// --compression per output format, checked before any work (an error leaves no file):
//   TIFF none, lzw or zip; PNG none or zip[:0..9] (zlib's level; default zip:2, io/image_io.h
//   kPngZipLevel); JPEG jpeg:1..100; EXR as above; other formats none. PNG is lossless at every
//   level: the same pixels, smaller files at higher levels; the default is zip:2 to the byte.
TEST(Plate, CompressionPerFormat)
{
    const std::string dir = temp_dir("plate_format_compression");
    // Noise, so that the levels differ
    Image img = Image::make_for_overwrite(96, 64);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 4.0f);
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        float* c = img.pixel(i);
        c[0] = u(rng), c[1] = u(rng), c[2] = u(rng), c[3] = 1.0f;
    }
    const std::string in = dir + "/in.exr";
    write_exr(in, img, PixelDepth::Half);
    for (const char* c : { "none", "lzw", "zip" }) {
        const std::string out = dir + "/" + c + ".tif";
        ok("apply " + quote(in) + " -o " + quote(out) + " --depth 16 --compression " + c);
        const auto so = specs_of(out);
        ASSERT_EQ(so.size(), 1u);
        EXPECT_EQ(so[0].get_string_attribute("compression"), std::string(c));
        EXPECT_EQ(so[0].format, OIIO::TypeDesc::UINT16);
    }
    std::map<std::string, size_t> size;  // of the image stream
    std::map<std::string, std::vector<unsigned char>> pixels;
    for (const char* c : { "none", "zip:0", "ZIP:1", "zip:2", "zip:6", "zip:9", "" }) {
        const std::string name = *c ? std::string(c) : "default";
        std::string file = name;
        file.erase(std::remove(file.begin(), file.end(), ':'), file.end());
        const std::string out = dir + "/" + file + ".png";
        ok("apply " + quote(in) + " -o " + quote(out) + (*c ? std::string(" --compression ") + c : std::string()));
        size[name] = png_idat(out).size();
        pixels[name] = channel_bytes(out, 0, "G");
        ASSERT_FALSE(pixels[name].empty()) << out;
    }
    for (const auto& [name, p] : pixels)
        EXPECT_EQ(p, pixels["ZIP:1"]) << name;
    EXPECT_EQ(size["none"], size["zip:0"]);
    EXPECT_GT(size["zip:0"], size["ZIP:1"]);
    EXPECT_GE(size["ZIP:1"], size["zip:6"]);
    EXPECT_GE(size["zip:6"], size["zip:9"]);
    const std::string idat_default = png_idat(dir + "/default.png");
    EXPECT_FALSE(idat_default.empty());
    EXPECT_TRUE(idat_default == png_idat(dir + "/zip2.png"));
    ok("apply " + quote(in) + " -o " + quote(dir + "/q95.jpg") + " --compression jpeg:95");
    ok("apply " + quote(in) + " -o " + quote(dir + "/q30.jpg") + " --compression jpeg:30");
    EXPECT_GT(fs::file_size(dir + "/q95.jpg"), fs::file_size(dir + "/q30.jpg"));
    const struct {
        const char* file;
        const char* value;
        std::string error;
    } bad[] = {
        { "piz.tif", "piz", "--compression: 'piz' is not a TIFF compression (DIR/piz.tif); expected none, lzw or zip" },
        { "zip9.tif", "zip:9", "--compression: 'zip:9' is not a TIFF compression (DIR/zip9.tif); expected none, lzw or zip" },
        { "l10.png", "zip:10", "--compression: 'zip:10' is not a PNG compression (DIR/l10.png); expected none or "
                               "zip[:LEVEL], LEVEL 0..9 (zlib's level) [zip:2]" },
        { "lzw.png", "lzw", "--compression: 'lzw' is not a PNG compression (DIR/lzw.png); expected none or zip[:LEVEL], "
                            "LEVEL 0..9 (zlib's level) [zip:2]" },
        { "q0.jpg", "jpeg:0", "--compression: 'jpeg:0' is not a JPEG compression (DIR/q0.jpg); expected jpeg:QUALITY, "
                              "QUALITY 1..100" },
        { "q.jpg", "jpeg:nan", "--compression: 'jpeg:nan' is not a JPEG compression (DIR/q.jpg); expected "
                               "jpeg:QUALITY, QUALITY 1..100" },
        { "z.bmp", "zip", "--compression: DIR/z.bmp: this format has no compression to choose; EXR, TIFF, PNG and JPEG do" },
        // Levels are digits only: no sign, space or exponent
        { "plus.png", "zip:+3", "--compression: 'zip:+3' is not a PNG compression (DIR/plus.png); expected none or "
                                "zip[:LEVEL], LEVEL 0..9 (zlib's level) [zip:2]" },
        { "space.png", "zip: 3", "--compression: 'zip: 3' is not a PNG compression (DIR/space.png); expected none or "
                                 "zip[:LEVEL], LEVEL 0..9 (zlib's level) [zip:2]" },
        { "plus.jpg", "jpeg:+5", "--compression: 'jpeg:+5' is not a JPEG compression (DIR/plus.jpg); expected "
                                 "jpeg:QUALITY, QUALITY 1..100" },
        { "z0.exr", "zip:0", "--compression: 'zip:0' is not an EXR compression; expected none, rle, zips, zip, piz, "
                             "pxr24, b44, b44a, dwaa or dwab, with :LEVEL for zip and zips (1..9) or dwaa and dwab (e.g. dwaa:45)" },
        { "e.exr", "zip:3e0", "--compression: 'zip:3e0' is not an EXR compression; expected none, rle, zips, zip, piz, "
                              "pxr24, b44, b44a, dwaa or dwab, with :LEVEL for zip and zips (1..9) or dwaa and dwab (e.g. dwaa:45)" },
    };
    for (const auto& b : bad) {
        const std::string out = dir + "/" + b.file;
        const RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(out) + " --compression " + quote(b.value));
        EXPECT_EQ(r.code, 2) << r.output;
        std::string want = b.error;
        if (want.find("DIR") != std::string::npos)
            want.replace(want.find("DIR"), 3, dir);
        EXPECT_NE(r.output.find("ocio-tonemap: " + want), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(out)) << out;
    }
}

TEST(Plate, WindowsOffsetOverscanAndOnePixel)
{
    const std::string dir = temp_dir("plate_windows");
    struct Case {
        const char* name;
        Imath::Box2i data, display;
    };
    const Case cases[] = {
        { "offset", { { 17, 9 }, { 48, 30 } }, { { 0, 0 }, { 63, 47 } } },
        { "negative", { { -20, -12 }, { 11, 3 } }, { { -20, -12 }, { 43, 35 } } },
        { "overscan", { { -8, -8 }, { 71, 55 } }, { { 0, 0 }, { 63, 47 } } },
        { "one_pixel", { { 5, 7 }, { 5, 7 } }, { { 0, 0 }, { 63, 47 } } },
    };
    for (const Case& c : cases) {
        P::Part p;
        p.data = c.data, p.display = c.display;
        const std::string in = dir + "/" + c.name + ".exr";
        P::write(in, { p });
        for (const char* cmd : { "apply", "bloom" }) {
            const std::string out = dir + "/" + c.name + "_" + cmd + ".exr";
            ok(std::string(cmd) + " " + quote(in) + " -o " + quote(out) + (std::string(cmd) == "bloom" ? " --radius 4" : ""));
            // Windows by OpenEXR itself, box by box
            Imf::InputFile fi(in.c_str()), fo(out.c_str());
            EXPECT_EQ(fo.header().dataWindow(), fi.header().dataWindow()) << c.name << " " << cmd;
            EXPECT_EQ(fo.header().displayWindow(), fi.header().displayWindow()) << c.name << " " << cmd;
        }
        const auto j = nlohmann::json::parse(stdout_of("analyze " + quote(in) + " --json"));
        EXPECT_EQ(j["pixel_count"], (c.data.max.x - c.data.min.x + 1) * (c.data.max.y - c.data.min.y + 1)) << c.name;
        EXPECT_EQ(j["file"]["data_window"][0], c.data.min.x);
        EXPECT_EQ(j["file"]["data_window"][1], c.data.min.y);
    }
}

TEST(Plate, BloomKeepsSceneReferredAttributes)
{
    const std::string dir = temp_dir("plate_bloom");
    const std::string in = dir + "/plate.exr", out = dir + "/out.exr";
    P::Part p = P::vfx_plate();
    p.compression = Imf::ZIP_COMPRESSION;
    P::write(in, { p });
    ok("bloom " + quote(in) + " -o " + quote(out) + " --radius 6");
    const auto si = specs_of(in), so = specs_of(out);
    expect_attributes_kept(si[0], so[0], "bloom");
    expect_windows_kept(si[0], so[0], "bloom");
    EXPECT_EQ(so[0].get_float_attribute("whiteLuminance"), 100.0f);  // still scene-referred
    EXPECT_EQ(so[0].channelformat(0), OIIO::TypeDesc::HALF);
    for (const char* c : { "A", "Z", "diffuse.R", "id", "mask" })
        EXPECT_EQ(channel_bytes(out, 0, c), channel_bytes(in, 0, c)) << c;
}

TEST(Plate, MultiPartOneColorPartOthersPassThrough)
{
    const std::string dir = temp_dir("plate_multipart");
    const std::string in = dir + "/mp.exr", out = dir + "/out.exr";
    P::Part beauty, depth, aov;
    beauty.name = "beauty";
    beauty.studio_attributes = true;
    depth.name = "depth";
    depth.channels = { { "Z", Imf::FLOAT } };
    depth.tile = 16;
    aov.name = "aov";
    aov.channels = { { "id", Imf::UINT }, { "mask" } };
    P::write(in, { beauty, depth, aov });
    const std::string log = ok("apply " + quote(in) + " -o " + quote(out));
    const auto si = specs_of(in), so = specs_of(out);
    ASSERT_EQ(so.size(), 3u);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(so[i].get_string_attribute("name"), si[i].get_string_attribute("name"));
        EXPECT_EQ(so[i].channelnames, si[i].channelnames);
        expect_windows_kept(si[i], so[i], "part " + std::to_string(i));
    }
    expect_attributes_kept(si[0], so[0], "beauty");
    // OpenImageIO writes one layout per multi-part file, and says so
    EXPECT_NE(log.find(out + ": its parts are written as scanlines"), std::string::npos) << log;
    EXPECT_EQ(channel_bytes(out, 1, "Z"), channel_bytes(in, 1, "Z"));
    EXPECT_EQ(channel_bytes(out, 2, "id"), channel_bytes(in, 2, "id"));
    EXPECT_EQ(channel_bytes(out, 2, "mask"), channel_bytes(in, 2, "mask"));
    EXPECT_NE(channel_bytes(out, 0, "R"), channel_bytes(in, 0, "R"));  // tone-mapped
}

TEST(Plate, StereoPartsAndViewsAreChosenNeverDropped)
{
    const std::string dir = temp_dir("plate_stereo");
    // Multi-part stereo: two colour parts with a view each
    P::Part left, right;
    left.name = "left", left.view = "left";
    right.name = "right", right.view = "right";
    const std::string mp = dir + "/stereo_parts.exr";
    P::write(mp, { left, right });
    RunResult r = run(quote(cli()) + " apply " + quote(mp) + " -o " + quote(dir + "/x.exr"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find(mp + ": 2 parts have colour channels (0 'left', 1 'right'); choose one with --part NAME "
                                 "or --view NAME (the other parts pass through untouched)"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir + "/x.exr"));
    const std::string out = dir + "/right.exr";
    ok("apply " + quote(mp) + " -o " + quote(out) + " --view right");
    ASSERT_EQ(specs_of(out).size(), 2u);
    EXPECT_EQ(channel_bytes(out, 0, "R"), channel_bytes(mp, 0, "R"));  // left passes through
    EXPECT_NE(channel_bytes(out, 1, "R"), channel_bytes(mp, 1, "R"));  // right is tone-mapped
    ok("apply " + quote(mp) + " -o " + quote(dir + "/part0.exr") + " --part 0");
    EXPECT_NE(channel_bytes(dir + "/part0.exr", 0, "R"), channel_bytes(mp, 0, "R"));
    r = run(quote(cli()) + " apply " + quote(mp) + " -o " + quote(dir + "/x.exr") + " --part centre");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find(mp + ": --part centre: no such part; the parts are 0 'left', 1 'right'"), std::string::npos)
        << r.output;

    // Single-part multi-view: R,G,B is the default view (left), right.R,... the other
    P::Part mv;
    mv.channels = { { "R" }, { "G" }, { "B" }, { "right.R" }, { "right.G" }, { "right.B" } };
    mv.multi_view = { "left", "right" };
    const std::string sv = dir + "/stereo_views.exr";
    P::write(sv, { mv });
    r = run(quote(cli()) + " analyze " + quote(sv));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find(sv + ": multi-view file (views left, right); choose one with --view NAME"), std::string::npos)
        << r.output;
    const std::string vo = dir + "/view_right.exr";
    ok("apply " + quote(sv) + " -o " + quote(vo) + " --view right");
    EXPECT_EQ(specs_of(vo)[0].channelnames, specs_of(sv)[0].channelnames);
    for (const char* c : { "R", "G", "B" })
        EXPECT_EQ(channel_bytes(vo, 0, c), channel_bytes(sv, 0, c)) << c;  // left untouched
    EXPECT_NE(channel_bytes(vo, 0, "right.R"), channel_bytes(sv, 0, "right.R"));
    EXPECT_TRUE(specs_of(vo)[0].find_attribute("multiView"));
}

TEST(Plate, LayerChoosesTheColorChannels)
{
    const std::string dir = temp_dir("plate_layer");
    P::Part p;
    p.channels = { { "beauty.R" }, { "beauty.G" }, { "beauty.B" }, { "Z", Imf::FLOAT } };
    const std::string in = dir + "/layered.exr", out = dir + "/out.exr";
    P::write(in, { p });
    RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(out));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("or choose a layer with --layer NAME (beauty)"), std::string::npos) << r.output;
    ok("apply " + quote(in) + " -o " + quote(out) + " --layer beauty");
    EXPECT_EQ(specs_of(out)[0].channelnames, specs_of(in)[0].channelnames);
    EXPECT_EQ(channel_bytes(out, 0, "Z"), channel_bytes(in, 0, "Z"));
}

TEST(Plate, TiledAndMipMappedLayout)
{
    const std::string dir = temp_dir("plate_tiled");
    P::Part tiled;
    tiled.tile = 32;
    const std::string ti = dir + "/tiled.exr", to = dir + "/tiled_out.exr";
    P::write(ti, { tiled });
    ok("apply " + quote(ti) + " -o " + quote(to));
    EXPECT_EQ(specs_of(to)[0].tile_width, 32);
    EXPECT_EQ(specs_of(to)[0].tile_height, 32);

    P::Part mip = tiled;
    mip.levels = Imf::MIPMAP_LEVELS;
    const std::string mi = dir + "/mip.exr", mo = dir + "/mip_out.exr";
    P::write(mi, { mip });
    const std::string log = ok("apply " + quote(mi) + " -o " + quote(mo));
    EXPECT_NE(log.find(mi + ": mip-mapped (7 levels): level 0 is processed and written as one level"), std::string::npos)
        << log;
    EXPECT_EQ(specs_of(mo)[0].tile_width, 32);
    EXPECT_EQ(specs_of(mo)[0].width, 64);
    // Level 0's pixels were the ones processed: the same as the one-level file's
    EXPECT_EQ(channel_floats(mo, 0, "R"), channel_floats(to, 0, "R"));
}

TEST(Plate, DeepIsRefused)
{
    const std::string dir = temp_dir("plate_deep");
    const std::string deep = dir + "/deep.exr";
    P::write_deep(deep, 8, 6);
    const RunResult r = run(quote(cli()) + " apply " + quote(deep) + " -o " + quote(dir + "/x.exr"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find(deep + ": deep image (several samples per pixel) is not supported; flatten it first, "
                                   "e.g. oiiotool " + deep + " --flatten -o flat.exr"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir + "/x.exr"));
}

TEST(Plate, PngOutputSaysWhatItCannotHold)
{
    const std::string dir = temp_dir("plate_png");
    const std::string in = dir + "/plate.exr", out = dir + "/out.png";
    P::write(in, { P::vfx_plate() });
    const std::string log = ok("apply " + quote(in) + " -o " + quote(out));
    EXPECT_NE(log.find("ocio-tonemap: warning: " + out + ": png holds no extra channels: "
                       + OIIO::Strutil::join(non_color_channels(in), ",") + " not written (write .exr to keep them)"),
              std::string::npos)
        << log;
    EXPECT_NE(log.find("has no data and display windows: the data window (64x48 at 10,-5) is written at 0,0"),
              std::string::npos)
        << log;
    EXPECT_EQ(specs_of(out)[0].get_string_attribute("studio:shot"), "sh010");
    // PNG holds text attributes only: every other attribute is there as its exact text (numbers
    // as the shortest decimals that read back as the same float or double)
    const OIIO::ImageSpec si = specs_of(in)[0], so = specs_of(out)[0];
    for (const OIIO::ParamValue& p : si.extra_attribs) {
        const std::string name = p.name().string();
        if (!describes_image(name))
            continue;
        const OIIO::ParamValue* q = so.find_attribute(name);
        ASSERT_TRUE(q) << name << " dropped";
        ASSERT_EQ(q->type(), OIIO::TypeString) << name;
        const std::string text = q->get_string(), want = p.get_string();
        if (p.type().basetype == OIIO::TypeDesc::FLOAT || p.type().basetype == OIIO::TypeDesc::DOUBLE) {
            const bool is_float = p.type().basetype == OIIO::TypeDesc::FLOAT;
            const size_t n = size_t(p.nvalues()) * p.type().numelements() * size_t(p.type().aggregate);
            const std::vector<std::string> items = OIIO::Strutil::splits(text, ", ");
            ASSERT_EQ(items.size(), n) << name << ": " << text;
            for (size_t i = 0; i < n; ++i) {
                const double v = is_float ? double(static_cast<const float*>(p.data())[i])
                                          : static_cast<const double*>(p.data())[i];
                EXPECT_EQ(is_float ? double(std::strtof(items[i].c_str(), nullptr)) : std::strtod(items[i].c_str(), nullptr), v)
                    << name << "[" << i << "]: " << text;
            }
        } else {
            EXPECT_EQ(text, want) << name;  // integers, rationals, time codes: OIIO's own text
        }
    }
    // This run's numbers: exactly the doubles an EXR of the same run holds
    const std::string exr = dir + "/out.exr";
    ok("apply " + quote(in) + " -o " + quote(exr));
    const OIIO::ImageSpec se = specs_of(exr)[0];
    for (const char* name : { "ocio-tonemap:scale", "ocio-tonemap:scale_stops", "ocio-tonemap:log_average", "ocio-tonemap:key" }) {
        const OIIO::ParamValue* d = se.find_attribute(name, OIIO::TypeDesc::DOUBLE);
        ASSERT_TRUE(d) << name;
        EXPECT_EQ(std::strtod(so.get_string_attribute(name).c_str(), nullptr), d->get<double>()) << name;
    }
}

// TIFF and JPEG keep only the attributes they know: the others are named in one warning, none
// is lost silently (and the ones kept are not named)
TEST(Plate, TiffAndJpegNameTheAttributesTheyCannotHold)
{
    const std::string dir = temp_dir("plate_tif_jpg");
    const std::string in = dir + "/plate.exr";
    P::write(in, { P::vfx_plate() });
    const OIIO::ImageSpec si = specs_of(in)[0];
    for (const char* ext : { "tif", "jpg" }) {
        const std::string out = dir + "/out." + ext;
        const std::string log = ok("apply " + quote(in) + " -o " + quote(out));
        const std::string head = "ocio-tonemap: warning: " + out + ": " + (std::string(ext) == "tif" ? "tiff" : "jpeg")
                                 + " holds no attribute ";
        const size_t at = log.find(head);
        ASSERT_NE(at, std::string::npos) << log;
        const size_t end = log.find(": not written (write .exr, or .png as text, to keep them)", at);
        ASSERT_NE(end, std::string::npos) << log;
        const std::vector<std::string> named = OIIO::Strutil::splits(log.substr(at + head.size(), end - at - head.size()), ", ");
        const std::set<std::string> lost(named.begin(), named.end());
        const OIIO::ImageSpec so = specs_of(out)[0];
        for (const std::string& n : named)
            EXPECT_FALSE(so.find_attribute(n)) << ext << ": " << n << " is named but was written";
        for (const OIIO::ParamValue& p : si.extra_attribs) {
            const std::string name = p.name().string();
            if (!describes_image(name))
                continue;
            if (name == "PixelAspectRatio" && p.get<float>() == 1.0f)
                continue;  // square pixels: what a file without the attribute means
            EXPECT_TRUE(so.find_attribute(name) || lost.count(name)) << ext << ": " << name << " lost silently";
        }
        // Our own provenance, which these formats cannot hold either, is named too; square pixels,
        // which JPEG keeps as its density and reads back as nothing, are not
        EXPECT_TRUE(lost.count("ocio-tonemap:scale")) << log;
        EXPECT_FALSE(lost.count("PixelAspectRatio")) << log;
    }
}

TEST(Cli, VersionHelpVerbosityAndExitCodes)
{
    std::string v = ok("--version");
    EXPECT_NE(v.find("ocio-tonemap 0."), std::string::npos);
    EXPECT_NE(v.find(std::string("OpenColorIO ") + OCIO_NAMESPACE::GetVersion()), std::string::npos) << v;
    EXPECT_NE(v.find("OpenImageIO 2."), std::string::npos);
    EXPECT_NE(v.find("OpenEXR 3."), std::string::npos);
    // Each command's own options, with -h, --help and help COMMAND alike
    for (const char* cmd : { "analyze", "apply", "bloom", "scenes", "demo", "make-config", "list", "score", "plan" }) {
        const std::string h1 = ok(std::string(cmd) + " --help"), h2 = ok(std::string(cmd) + " -h"),
                          h3 = ok(std::string("help ") + cmd);
        EXPECT_EQ(h1, h2);
        EXPECT_EQ(h1, h3);
        EXPECT_EQ(h1.rfind(std::string("usage: ocio-tonemap ") + cmd, 0), 0u) << h1;
    }
    const std::string apply_help = ok("apply --help");
    EXPECT_NE(apply_help.find("--bloom-radius"), std::string::npos);
    EXPECT_EQ(apply_help.find("--json"), std::string::npos);  // analyze's, not apply's
    EXPECT_NE(ok("analyze --help").find("--json"), std::string::npos);
    // A bare command: the commands in a screenful, how to get more, exit 2
    const RunResult bare = run(quote(cli()));
    EXPECT_EQ(bare.code, 2);
    EXPECT_LT(std::count(bare.output.begin(), bare.output.end(), '\n'), 40) << bare.output;
    EXPECT_NE(bare.output.find("one command's options: ocio-tonemap COMMAND --help; every option: ocio-tonemap help"),
              std::string::npos)
        << bare.output;
    EXPECT_NE(bare.output.find("--rename"), std::string::npos) << bare.output;
    EXPECT_NE(ok("make-config --help").find("grades/"), std::string::npos);
    // Exit codes: 2 for usage, 1 for runtime
    const std::string dir = temp_dir("cli_codes");
    EXPECT_EQ(run(quote(cli()) + " apply x.exr -o y.png --no-such-option").code, 2);
    EXPECT_EQ(run(quote(cli()) + " apply x.exr -o y.png --key -1").code, 2);
    EXPECT_EQ(run(quote(cli()) + " frobnicate").code, 2);
    EXPECT_EQ(run(quote(cli()) + " help frobnicate").code, 2);
    EXPECT_EQ(run(quote(cli()) + " apply " + quote(dir + "/missing.exr") + " -o " + quote(dir + "/y.png")).code, 1);
    // -q: nothing on success; -v: the layout
    const std::string in = dir + "/plate.exr";
    P::write(in, { P::vfx_plate() });
    EXPECT_EQ(ok("-q apply " + quote(in) + " -o " + quote(dir + "/q.exr")), "");
    EXPECT_EQ(ok("apply " + quote(in) + " -o " + quote(dir + "/q2.exr") + " --quiet"), "");
    const std::string verbose = ok("apply " + quote(in) + " -o " + quote(dir + "/v.exr") + " -v");
    EXPECT_NE(verbose.find(in + ": data window   64x48 at 10,-5"), std::string::npos) << verbose;
}

TEST(Cli, ProgressOnLongSteps)
{
    // Direct bloom of 300x200 at r = 200 px (O(N r^2)) takes 5 to 12 s on the machines this
    // runs on: more than twice the first report's 2 s on the fastest (240x160 took 2.1 s there)
    const std::string dir = temp_dir("cli_progress");
    P::Part p;
    p.data = p.display = { { 0, 0 }, { 299, 199 } };
    const std::string in = dir + "/in.exr";
    P::write(in, { p });
    const std::string base = quote(cli()) + " bloom " + quote(in) + " --radius 200 --method direct -o ";
    const RunResult forced = run(base + quote(dir + "/a.exr") + " --progress");
    ASSERT_EQ(forced.code, 0) << forced.output;
    const size_t at = forced.output.find("ocio-tonemap: bloom " + in + ": ");
    EXPECT_NE(at, std::string::npos) << forced.output;
    EXPECT_NE(forced.output.find("% ("), std::string::npos) << forced.output;
    // Not a terminal, no --progress: none; -q wins over --progress
    EXPECT_EQ(run(base + quote(dir + "/b.exr")).output.find("% ("), std::string::npos);
    const RunResult quiet = run(base + quote(dir + "/c.exr") + " --progress -q");
    EXPECT_EQ(quiet.code, 0);
    EXPECT_EQ(quiet.output, "");
}

// A frame above --max-memory is read twice in bands (statistics, then tone map) and written
// band by band: the file is the one the whole frame gives, channel by channel, attribute by
// attribute, window by window, for scanline and tiled plates with pass-through channels
TEST(Plate, AboveMaxMemoryToneMappedInBandsBitIdentical)
{
    const std::string dir = temp_dir("plate_bands");
    P::Part scan = P::vfx_plate();
    scan.compression = Imf::PIZ_COMPRESSION;
    scan.data = { { 10, -5 }, { 209, 194 } };  // 200 x 200: 4 bands of 64 rows, the last of 8
    scan.display = { { 0, 0 }, { 219, 199 } };
    P::Part tiled = scan;
    tiled.tile = 48;  // bands of lcm(64, 48) = 192 rows
    struct Case {
        std::string name;
        P::Part part;
        std::string options;
    };
    const std::vector<Case> cases = { { "scan", scan, "--key 0.18" },
                                      { "scan_normalize", scan, "--operator normalize --depth float" },
                                      { "tiled", tiled, "--operator ward94" },
                                      { "tiled_white", tiled, "--key 0.5 --white auto -o-png" } };
    for (const Case& c : cases) {
        const std::string in = dir + "/" + c.name + ".exr";
        P::write(in, { c.part });
        std::string options = c.options;
        std::string ext = ".exr";
        if (const size_t k = options.find(" -o-png"); k != std::string::npos) {
            options.erase(k);
            ext = ".png";
        }
        const std::string whole = dir + "/" + c.name + "_whole" + ext, bands = dir + "/" + c.name + "_bands" + ext;
        ok("apply " + quote(in) + " -o " + quote(whole) + " " + options);
        const std::string log = ok("apply " + quote(in) + " -o " + quote(bands) + " " + options + " --max-memory 4M");
        EXPECT_NE(log.find("whole is above --max-memory 4.0 MB: read twice in bands of " + std::string(c.part.tile ? "192" : "64")
                           + " rows"),
                  std::string::npos)
            << c.name << ": " << log;
        const auto sw = specs_of(whole), sb = specs_of(bands);
        ASSERT_EQ(sw.size(), 1u);
        ASSERT_EQ(sb.size(), 1u);
        EXPECT_EQ(sb[0].channelnames, sw[0].channelnames) << c.name;
        for (int ch = 0; ch < sw[0].nchannels; ++ch) {
            EXPECT_EQ(sb[0].channelformat(ch), sw[0].channelformat(ch)) << c.name << " " << sw[0].channelnames[ch];
            EXPECT_EQ(channel_bytes(bands, 0, sw[0].channelnames[ch]), channel_bytes(whole, 0, sw[0].channelnames[ch]))
                << c.name << " " << sw[0].channelnames[ch];
        }
        expect_windows_kept(sw[0], sb[0], c.name);
        EXPECT_EQ(sb[0].tile_width, sw[0].tile_width) << c.name;
        EXPECT_EQ(sb[0].tile_height, sw[0].tile_height) << c.name;
        // Every attribute but the command line, which names --max-memory
        OIIO::ImageSpec a = sw[0], b = sb[0];
        a.erase_attribute("ocio-tonemap:command");
        b.erase_attribute("ocio-tonemap:command");
        expect_attributes_kept(a, b, c.name);
        expect_attributes_kept(b, a, c.name);
    }
}

// Where a step needs the whole frame, the limit is a one-line error naming that option
TEST(Plate, AboveMaxMemoryWithWholeFrameStepsIsRefused)
{
    const std::string dir = temp_dir("plate_bands_refused");
    P::Part p = P::vfx_plate();
    p.data = { { 0, 0 }, { 199, 199 } };
    p.display = p.data;
    const std::string in = dir + "/p.exr", out = dir + "/o.exr";
    P::write(in, { p });
    const struct {
        std::string options, why;
    } cases[] = { { "--bloom-radius 4", "--bloom-radius (bloom spreads light across the frame)" },
                  { "--local", "--local (local adaptation blurs across the frame)" },
                  { "--operator night", "--operator night (it measures the whole image, not only its statistics)" },
                  { "--operator ward97", "--operator ward97 (it measures the whole image, not only its statistics)" },
                  { "--operator auto", "--operator auto (its policy measures the whole frame)" } };
    for (const auto& c : cases) {
        const auto r = run(cli() + " apply " + quote(in) + " -o " + quote(out) + " --max-memory 2M " + c.options);
        EXPECT_EQ(r.code, 1) << c.options;
        const std::string expected_end =
            "; a frame above the limit is tone-mapped in bands, but not with " + c.why + "\n";
        ASSERT_GE(r.output.size(), expected_end.size()) << r.output;
        EXPECT_EQ(r.output.substr(r.output.size() - expected_end.size()), expected_end) << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
        EXPECT_NE(r.output.find(in + ": 200 x 200 pixels need about "), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(out));
    }
}

// Reading and writing report their fraction done (the --progress line of a long read or write),
// in chunks of scanlines: monotone, ending at 1, and the file is the one written in one call
TEST(Plate, ReadAndWriteReportTheirProgress)
{
    const std::string dir = temp_dir("plate_progress");
    Image img = Image::make(64, 600);  // 600 rows: three chunks of at most 256
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            img.pixel(i)[c] = float(1e-3 * double(i % 997) * (c + 1));
    for (const char* ext : { "exr", "tif", "png" }) {
        std::vector<double> wrote, read;
        WriteOptions w;
        w.progress = [&](double f) { wrote.push_back(f); };
        const std::string a = dir + "/a." + ext, b = dir + "/b." + ext;
        write_image(a, img, w);
        write_image(b, img, WriteOptions{});
        ASSERT_FALSE(wrote.empty()) << ext;
        EXPECT_EQ(wrote.back(), 1.0) << ext;
        EXPECT_TRUE(std::is_sorted(wrote.begin(), wrote.end())) << ext;
        EXPECT_GE(wrote.size(), 3u) << ext;
        ReadOptions r;
        r.progress = [&](double f) { read.push_back(f); };
        const Image ra = read_image(a, r), rb = read_image(b);
        EXPECT_EQ(std::vector<float>(ra.rgba.begin(), ra.rgba.end()), std::vector<float>(rb.rgba.begin(), rb.rgba.end()))
            << ext;
        ASSERT_FALSE(read.empty()) << ext;
        EXPECT_EQ(read.back(), 1.0) << ext;
        EXPECT_TRUE(std::is_sorted(read.begin(), read.end())) << ext;
    }
    // A plate with pass-through channels of their own types (written from the native bytes): every
    // channel the same, chunk by chunk, as written in one call
    P::Part p = P::vfx_plate();
    p.data = p.display = { { 0, 0 }, { 47, 599 } };
    const std::string in = dir + "/plate.exr";
    P::write(in, { p });
    const Image plate = read_image(in);
    std::vector<double> wrote;
    WriteOptions w;
    w.progress = [&](double f) { wrote.push_back(f); };
    write_image(dir + "/plate_a.exr", plate, w);
    write_image(dir + "/plate_b.exr", plate, WriteOptions{});
    EXPECT_GE(wrote.size(), 3u);
    for (const std::string& c : non_color_channels(in))
        EXPECT_EQ(channel_bytes(dir + "/plate_a.exr", 0, c), channel_bytes(dir + "/plate_b.exr", 0, c)) << c;
    for (const char* c : { "R", "G", "B" })
        EXPECT_EQ(channel_bytes(dir + "/plate_a.exr", 0, c), channel_bytes(dir + "/plate_b.exr", 0, c)) << c;
}
