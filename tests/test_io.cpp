// Reading every file layout the CLI promises, on the real images and on files written here.
#include "core/image.h"
#include "core/stats.h"
#include "helpers.h"
#include "scenes/scenes.h"

#include <ImfRgbaFile.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

using namespace otm;
using namespace otm::test;

TEST(RealFiles, ScanlineTiledMultiResolutionAndMultiView)
{
    OTM_REQUIRE_SHARED_HDR();
    const std::string d = shared_hdr();
    const Image desk = read_image(d + "/ScanLines/Desk.exr");
    EXPECT_EQ(desk.width, 644);
    EXPECT_EQ(desk.height, 874);
    EXPECT_TRUE(desk.has_alpha);
    const Image gg = read_image(d + "/Tiles/GoldenGate.exr");
    EXPECT_EQ(gg.width, 1262);
    EXPECT_EQ(gg.height, 860);
    const Image bonita = read_image(d + "/MultiResolution/Bonita.exr");  // first mip level
    EXPECT_GT(bonita.width, 0);
    // Multi-view: the view is chosen, never guessed; the default (first) view is unprefixed R,G,B
    try {
        read_image(d + "/MultiView/Adjuster.exr");
        ADD_FAILURE() << "a multi-view file needs a view";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), d + "/MultiView/Adjuster.exr: multi-view file (views center, left, right); "
                                             "choose one with --view NAME (the other views pass through untouched)");
    }
    ReadOptions centre;
    centre.view = "center";
    const Image adj = read_image(d + "/MultiView/Adjuster.exr", centre);
    EXPECT_FALSE(adj.luminance_only);
    ReadOptions left, right;
    left.view = "left", right.view = "right";
    const Image fog = read_image(d + "/MultiView/Fog.exr", left);  // Y, right.Y
    EXPECT_TRUE(fog.luminance_only);
    EXPECT_EQ(fog.pixel(1234)[0], fog.pixel(1234)[2]);
    const Image fog_right = read_image(d + "/MultiView/Fog.exr", right);
    ASSERT_TRUE(file_info(fog_right));
    EXPECT_EQ(file_info(fog_right)->color_channels, std::vector<std::string>{ "right.Y" });
    EXPECT_EQ(file_info(fog_right)->passthrough_channels, std::vector<std::string>{ "Y" });
}

TEST(RealFiles, ChromaticitiesAndWhiteLuminanceAttributes)
{
    OTM_REQUIRE_SHARED_HDR();
    const Image tree = read_image(shared_hdr() + "/ScanLines/Tree.exr");
    EXPECT_TRUE(tree.chromaticities_from_file);
    EXPECT_NEAR(tree.chromaticities.rx, 0.62955, 1e-5);  // iinfo: 0.62955, 0.341, ...
    EXPECT_NEAR(tree.chromaticities.wy, 0.33165, 1e-5);
    ASSERT_TRUE(tree.white_luminance.has_value());
    EXPECT_NEAR(*tree.white_luminance, 621.0, 1e-3);
    const Image carrots = read_image(shared_hdr() + "/ScanLines/Carrots.exr");
    EXPECT_TRUE(carrots.chromaticities.approx_equal(ap0_chromaticities(), 1e-4));
}

TEST(RealFiles, LuminanceChromaThroughOpenEXR)
{
    OTM_REQUIRE_SHARED_HDR();
    // OIIO 2.4 refuses these (subsampled RY/BY); OpenEXR's RgbaInputFile reconstructs RGB
    for (const char* f : { "CrissyField.exr", "Flowers.exr", "MtTamNorth.exr", "StarField.exr", "Garden.exr" }) {
        const std::string path = shared_hdr() + "/LuminanceChroma/" + f;
        const Image img = read_image(path);
        Imf::RgbaInputFile ref(path.c_str());
        const auto dw = ref.dataWindow();
        EXPECT_EQ(img.width, dw.max.x - dw.min.x + 1) << f;
        const ImageStats s = compute_stats(img, luminance_weights(img.chromaticities));
        EXPECT_GT(s.positive_count, img.pixel_count() / 2) << f;
    }
    EXPECT_TRUE(read_image(shared_hdr() + "/LuminanceChroma/Garden.exr").luminance_only);
}

TEST(RealFiles, SingleChannelIsLuminance)
{
    OTM_REQUIRE_SHARED_HDR();
    const Image w = read_image(shared_hdr() + "/TestImages/WideFloatRange.exr");  // G only
    EXPECT_TRUE(w.luminance_only);
    EXPECT_EQ(w.width, 500);
}

// Files written here: Radiance, PFM, float TIFF and EXR round trips
TEST(Formats, RoundTripEveryFloatFormat)
{
    const std::string dir = temp_dir("formats");
    Image img = make_scene("sunlit_interior", 64, 48);
    for (const char* ext : { ".exr", ".hdr", ".pfm", ".tif" }) {
        const std::string path = dir + "/scene" + ext;
        if (std::string(ext) == ".pfm") {
            // OIIO 2.4 reads PFM but has no writer: write it by the format's definition
            // (header "PF", width height, -1 = little-endian; rows bottom to top)
            std::ofstream f(path, std::ios::binary);
            f << "PF\n" << img.width << " " << img.height << "\n-1.0\n";
            for (int y = img.height - 1; y >= 0; --y)
                for (int x = 0; x < img.width; ++x)
                    f.write(reinterpret_cast<const char*>(img.pixel(size_t(y) * img.width + x)), 3 * sizeof(float));
        } else {
            WriteOptions o;
            o.depth = PixelDepth::Float;
            o.write_alpha = false;
            write_image(path, img, o);
        }
        const Image back = read_image(path);
        ASSERT_EQ(back.width, 64) << ext;
        // RGBE shares one exponent and keeps 8 mantissa bits: error < 2^-6 of the largest
        // channel (OIIO rounds down); the other formats hold exact floats
        const bool rgbe = std::string(ext) == ".hdr";
        for (size_t i = 0; i < img.pixel_count(); i += 97) {
            const float* p = img.pixel(i);
            const double peak = std::max({ p[0], p[1], p[2] });
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(back.pixel(i)[c], p[c], rgbe ? peak / 64 : 1e-7 * std::fabs(p[c]))
                    << ext << " pixel " << i;
        }
        if (rgbe) {
            EXPECT_EQ(back.source_format, "hdr");
        }
    }
}

// Half EXRs take a native path (read as half, widened on all threads; written from a half
// buffer narrowed on all threads): bit for bit what OpenImageIO's own conversion gives, for every
// one of the 65536 half values (read) and for floats across and beyond the half range (write)
TEST(Formats, HalfPathsMatchOpenImageIOBitForBit)
{
    const std::string dir = temp_dir("half_paths");
    for (int nc : { 3, 4 }) {
        // Every half bit pattern, as RGB(A) channels of a 128 x 128 (x nc / 3) image
        const int w = 128, h = 65536 * 1 / (128 * nc) + 1;
        std::vector<uint16_t> bits(size_t(w) * h * nc);
        for (size_t i = 0; i < bits.size(); ++i)
            bits[i] = uint16_t(i & 0xffff);
        const std::string path = dir + "/all_half_" + std::to_string(nc) + ".exr";
        {
            auto o = OIIO::ImageOutput::create(path);
            OIIO::ImageSpec spec(w, h, nc, OIIO::TypeDesc::HALF);
            ASSERT_TRUE(o->open(path, spec));
            ASSERT_TRUE(o->write_image(OIIO::TypeDesc::HALF, bits.data()));
            o->close();
        }
        const Image ours = read_image(path);
        auto in = OIIO::ImageInput::open(path);
        ASSERT_TRUE(in);
        std::vector<float> ref(size_t(w) * h * nc);
        ASSERT_TRUE(in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, ref.data()));
        size_t mismatches = 0;
        for (size_t i = 0; i < ours.pixel_count(); ++i)
            for (int c = 0; c < 4; ++c) {
                const float expect = c < nc ? ref[i * nc + c] : 1.0f;  // alpha 1 without A
                if (std::memcmp(&ours.pixel(i)[c], &expect, 4) != 0 && !(std::isnan(expect) && std::isnan(ours.pixel(i)[c])))
                    ++mismatches;
            }
        EXPECT_EQ(mismatches, 0u) << nc << " channels";
    }
    // Write: floats from denormal to beyond the half range, signed zeros, Inf and NaN
    Image img = Image::make(256, 64);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 4; ++c) {
            const double e = -30.0 + 50.0 * double((i * 4 + size_t(c)) % 9973) / 9973.0;  // 2^-30 .. 2^20
            img.pixel(i)[c] = float((i % 2 ? -1.0 : 1.0) * std::exp2(e));
        }
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    const float special[6] = { 0.0f, -0.0f, inf, -inf, nan, 65520.0f };
    for (int k = 0; k < 6; ++k)
        img.pixel(size_t(k))[0] = special[k];
    img.has_alpha = true;
    WriteOptions wo;
    wo.depth = PixelDepth::Half;
    write_image(dir + "/ours.exr", img, wo);
    const std::string ref_path = dir + "/oiio.exr";
    {
        auto o = OIIO::ImageOutput::create(ref_path);
        OIIO::ImageSpec spec(img.width, img.height, 4, OIIO::TypeDesc::HALF);
        ASSERT_TRUE(o->open(ref_path, spec));
        ASSERT_TRUE(o->write_image(OIIO::TypeDesc::FLOAT, img.rgba.data()));
        o->close();
    }
    std::vector<uint16_t> a(img.rgba.size()), b(img.rgba.size());
    auto ia = OIIO::ImageInput::open(dir + "/ours.exr"), ib = OIIO::ImageInput::open(ref_path);
    ASSERT_TRUE(ia && ib);
    ASSERT_TRUE(ia->read_image(0, 0, 0, 4, OIIO::TypeDesc::HALF, a.data()));
    ASSERT_TRUE(ib->read_image(0, 0, 0, 4, OIIO::TypeDesc::HALF, b.data()));
    EXPECT_EQ(a, b);
}

TEST(Formats, UninterpretableChannelsGiveOneLineError)
{
    const std::string dir = temp_dir("channels");
    const std::string path = dir + "/zdepth.exr";
    OIIO::ImageSpec spec(4, 4, 2, OIIO::TypeDesc::FLOAT);
    spec.channelnames = { "Z", "foo" };
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out->open(path, spec));
    std::vector<float> px(32, 1.0f);
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out->close();
    try {
        read_image(path);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  path + ": cannot interpret channels (Z,foo); expected R,G,B[,A] or a single luminance channel Y[,A]");
    }
}

TEST(Formats, WriteLeavesNothingBehindOnFailure)
{
    const std::string dir = temp_dir("atomic");
    Image img = Image::make(4, 4);
    WriteOptions o;
    EXPECT_THROW(write_image(dir + "/missing/sub/out.png", img, o), Error);
    EXPECT_THROW(write_image(dir + "/out.unknownext", img, o), Error);
    int n = 0;
    for (auto& e : std::filesystem::directory_iterator(dir))
        (void)e, ++n;
    EXPECT_EQ(n, 0);
}

TEST(Io, DegenerateChromaticitiesAreAOneLineError)
{
    // Red and green at the same xy: no triangle, so no RGB -> XYZ matrix
    const std::string dir = temp_dir("io_chroma");
    const std::string path = dir + "/degenerate.exr";
    Image img = Image::make(4, 2);
    WriteOptions w;
    w.depth = PixelDepth::Half;
    w.chromaticities = Chromaticities{ 0.64, 0.33, 0.64, 0.33, 0.15, 0.06, 0.3127, 0.329 };
    write_image(path, img, w);
    try {
        read_image(path);
        ADD_FAILURE() << "degenerate chromaticities were accepted";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), path + ": chromaticities attribute (0.64 0.33 0.64 0.33 0.15 0.06 0.3127 0.329) "
                                                "is degenerate; expected finite xy, y != 0 (white y > 0) and primaries that span a triangle");
    }
    EXPECT_TRUE(rec709_chromaticities().valid());
    EXPECT_TRUE(acescg_chromaticities().valid());
    EXPECT_TRUE(ap0_chromaticities().valid());  // blue y = -0.077: imaginary, but a triangle
    EXPECT_FALSE((Chromaticities{ 0.64, 0.0, 0.3, 0.6, 0.15, 0.06, 0.3127, 0.329 }.valid()));  // y = 0
    EXPECT_FALSE((Chromaticities{ 0.64, 0.33, 0.3, NAN, 0.15, 0.06, 0.3127, 0.329 }.valid()));
}
