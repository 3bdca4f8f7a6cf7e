// The host API (<ocio_tonemap/ocio_tonemap.h>), linked as a host links it: the ocio_tonemap
// library only (no layer target, no internal header). Numbers against the formulas:
// Reinhard 2002 eq. 1-3, Rec.709 luminance (SMPTE RP 177).
#include <ocio_tonemap/ocio_tonemap.h>

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <sys/stat.h>

namespace OCIO = OCIO_NAMESPACE;

namespace {

const char* const kPhoto = "Photographic key 0.18";
constexpr double kW[3] = { 0.2126390, 0.7151687, 0.0721923 };  // Rec.709 luminance (README "Operators")
constexpr double kDelta = 1e-5;  // the photographic looks' delta (Reinhard 2002 eq. 1; pfstools)

OCIO::ConstConfigRcPtr config() { return OCIO::Config::CreateFromFile(OTM_SOURCE_DIR "/ocio/config.ocio"); }

// 48 x 20 RGB: luminance 1e-3 .. 1e3 in x, colour in y, interleaved float
std::vector<float> scene(long& w, long& h)
{
    w = 48, h = 20;
    std::vector<float> v(size_t(w * h * 3));
    for (long y = 0; y < h; ++y)
        for (long x = 0; x < w; ++x) {
            const double lum = std::pow(10.0, -3.0 + 6.0 * double(x) / double(w - 1));
            const double c[3] = { 1.0 + 0.1 * double(y % 4), 1.0, 1.0 + 0.05 * double(y % 3) };
            const double yc = kW[0] * c[0] + kW[1] * c[1] + kW[2] * c[2];
            for (int k = 0; k < 3; ++k)
                v[size_t((y * w + x) * 3 + k)] = float(lum * c[k] / yc);
        }
    return v;
}

double log_average(const std::vector<float>& rgb)
{
    double s = 0;
    const size_t n = rgb.size() / 3;
    for (size_t i = 0; i < n; ++i)
        s += std::log(kDelta + std::max(0.0, kW[0] * rgb[3 * i] + kW[1] * rgb[3 * i + 1] + kW[2] * rgb[3 * i + 2]));
    return std::exp(s / double(n));
}

OCIO::ConstProcessorRcPtr look_processor(const OCIO::ConstConfigRcPtr& cfg, const std::string& look)
{
    auto own = cfg->createEditableCopy();
    own->setProcessorCacheFlags(OCIO::PROCESSOR_CACHE_OFF);
    auto lt = OCIO::LookTransform::Create();
    lt->setSrc("Linear Rec.709");
    lt->setDst("Display Linear");
    lt->setLooks(look.c_str());
    return own->getProcessor(lt);
}

double exposure_of(const OCIO::ConstCPUProcessorRcPtr& cpu)
{
    auto dp = cpu->getDynamicProperty(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY);
    return OCIO::DynamicPropertyValue::AsGradingPrimary(dp)->getValue().m_exposure.m_master;
}

}  // namespace

TEST(Host, VersionFromOnePlace)
{
    EXPECT_STREQ(otm::version(), OCIO_TONEMAP_VERSION_STRING);
    EXPECT_EQ(OCIO_TONEMAP_VERSION, OCIO_TONEMAP_VERSION_MAJOR * 10000 + OCIO_TONEMAP_VERSION_MINOR * 100
                                        + OCIO_TONEMAP_VERSION_PATCH);
    EXPECT_EQ(std::string(config()->getName()), "ocio-tonemap-config-v" OCIO_TONEMAP_VERSION_STRING "_ocio-v2.1");
}

TEST(Host, ExposureIsLog2KeyOverLogAverage)
{
    long w, h;
    std::vector<float> rgb = scene(w, h);
    OCIO::PackedImageDesc img(rgb.data(), w, h, 3);
    const double stops = otm::look_exposure(config(), kPhoto, img);
    // Reinhard 2002 eq. 2: scale a / L~w, a = 0.18; float statistics: 1e-6 of the log-average
    EXPECT_NEAR(stops, std::log2(0.18 / log_average(rgb)), 1.5e-6);
    // The dynamic property adds to the look's neutral grade, its scale for a log-average of 0.18
    // (grades/photographic_key_0p5_grade.clf: 0.5 / 0.18): the stops to set are the rest
    EXPECT_NEAR(otm::look_exposure(config(), "Photographic key 0.5", img),
                std::log2(0.5 / log_average(rgb)) - std::log2(0.5 / 0.18), 1.5e-6);
}

TEST(Host, EveryLayoutAndHalfGiveTheSameStops)
{
    long w, h;
    std::vector<float> rgb = scene(w, h);
    const auto cfg = config();
    OCIO::PackedImageDesc packed(rgb.data(), w, h, 3);
    const double ref = otm::look_exposure(cfg, kPhoto, packed);

    // BGRA, with a padded pixel (6 floats) and a padded row
    const long xs = 6, row = w * xs + 5;
    std::vector<float> bgra(size_t(row * h), -7.0f);
    for (long y = 0; y < h; ++y)
        for (long x = 0; x < w; ++x) {
            float* p = &bgra[size_t(y * row + x * xs)];
            const float* q = &rgb[size_t((y * w + x) * 3)];
            p[0] = q[2], p[1] = q[1], p[2] = q[0], p[3] = 0.25f;
        }
    OCIO::PackedImageDesc strided(bgra.data(), w, h, OCIO::CHANNEL_ORDERING_BGRA, OCIO::BIT_DEPTH_F32,
                                  sizeof(float), xs * sizeof(float), row * sizeof(float));
    EXPECT_EQ(otm::look_exposure(cfg, kPhoto, strided), ref);

    // planar float
    std::vector<float> R(size_t(w * h)), G(R.size()), B(R.size());
    for (size_t i = 0; i < R.size(); ++i)
        R[i] = rgb[3 * i], G[i] = rgb[3 * i + 1], B[i] = rgb[3 * i + 2];
    OCIO::PlanarImageDesc planar(R.data(), G.data(), B.data(), nullptr, w, h);
    EXPECT_EQ(otm::look_exposure(cfg, kPhoto, planar), ref);

    // half, packed RGBA and planar: the stops of the float image of the same (half) values
    std::vector<Imath::half> hrgba(size_t(w * h * 4)), hR(R.size()), hG(R.size()), hB(R.size());
    std::vector<float> rounded(rgb.size());
    for (size_t i = 0; i < R.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const Imath::half v(rgb[3 * i + c]);
            hrgba[4 * i + c] = v;
            (c == 0 ? hR : c == 1 ? hG : hB)[i] = v;
            rounded[3 * i + c] = float(v);
        }
    for (size_t i = 0; i < R.size(); ++i)
        hrgba[4 * i + 3] = Imath::half(1.0f);
    OCIO::PackedImageDesc rounded_desc(rounded.data(), w, h, 3);
    const double ref_half = otm::look_exposure(cfg, kPhoto, rounded_desc);
    OCIO::PackedImageDesc half_packed(hrgba.data(), w, h, OCIO::CHANNEL_ORDERING_RGBA, OCIO::BIT_DEPTH_F16,
                                      OCIO::AutoStride, OCIO::AutoStride, OCIO::AutoStride);
    OCIO::PlanarImageDesc half_planar(hR.data(), hG.data(), hB.data(), nullptr, w, h, OCIO::BIT_DEPTH_F16,
                                      OCIO::AutoStride, OCIO::AutoStride);
    EXPECT_EQ(otm::look_exposure(cfg, kPhoto, half_packed), ref_half);
    EXPECT_EQ(otm::look_exposure(cfg, kPhoto, half_planar), ref_half);
    EXPECT_NEAR(ref_half, ref, 1e-3);  // half rounding: 2^-11 relative per value

    // 8-bit input: one line naming the bit depth
    std::vector<uint8_t> u8(size_t(w * h * 3), 100);
    OCIO::PackedImageDesc bytes(u8.data(), w, h, OCIO::CHANNEL_ORDERING_RGB, OCIO::BIT_DEPTH_UINT8,
                                OCIO::AutoStride, OCIO::AutoStride, OCIO::AutoStride);
    try {
        otm::look_exposure(cfg, kPhoto, bytes);
        ADD_FAILURE() << "8-bit input accepted";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("bit depth 8ui"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
}

TEST(Host, UnknownLookIsOneLine)
{
    long w, h;
    std::vector<float> rgb = scene(w, h);
    OCIO::PackedImageDesc img(rgb.data(), w, h, 3);
    try {
        otm::look_exposure(config(), "Not ours", img);
        ADD_FAILURE() << "unknown look accepted";
    } catch (const std::runtime_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'Not ours'"), std::string::npos) << m;
        EXPECT_NE(m.find("Photographic key 0.18"), std::string::npos) << m;  // the valid ones
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
}

TEST(Host, RenamedLookIsRecognisedByItsTag)
{
    long w, h;
    std::vector<float> rgb = scene(w, h);
    OCIO::PackedImageDesc img(rgb.data(), w, h, 3);
    const auto cfg = config();
    auto studio = cfg->createEditableCopy();
    auto renamed = cfg->getLook(kPhoto)->createEditableCopy();
    renamed->setName("Studio grade A");
    studio->addLook(renamed);
    EXPECT_EQ(otm::look_exposure(studio, "Studio grade A", img), otm::look_exposure(cfg, kPhoto, img));
    EXPECT_TRUE(otm::look_is_adaptive(studio, "Studio grade A"));

    // A look of the studio's own (no ocio-tonemap tag): one line naming it
    auto foreign = OCIO::Look::Create();
    foreign->setName("Studio warm");
    foreign->setProcessSpace("Linear Rec.709");
    foreign->setTransform(OCIO::MatrixTransform::Create());
    studio->addLook(foreign);
    try {
        otm::look_exposure(studio, "Studio warm", img);
        ADD_FAILURE() << "a foreign look was measured";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("'Studio warm'"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
}

TEST(Host, SetOnCpuProcessorAndPixels)
{
    const auto cfg = config();
    auto cpu = look_processor(cfg, kPhoto)->getDefaultCPUProcessor();
    otm::set_look_exposure(cpu, 1.25);
    EXPECT_EQ(exposure_of(cpu), 1.25);
    // Grey 0.18 at exposure e: L = 0.18 2^e, Ld = L / (1 + L) (eq. 3), grey stays grey; within the
    // config's published 3e-5 display-linear
    float px[3] = { 0.18f, 0.18f, 0.18f };
    cpu->applyRGB(px);
    const double L = 0.18 * std::exp2(1.25);
    for (float v : px)
        EXPECT_NEAR(v, L / (1 + L), 3e-5);
    EXPECT_THROW(otm::set_look_exposure(cpu, std::nan("")), std::runtime_error);
}

TEST(Host, ProcessorWithoutThePropertyThrows)
{
    const auto cfg = config();
    EXPECT_FALSE(otm::look_is_adaptive(cfg, "Gamma 2.2"));
    long w, h;
    std::vector<float> rgb = scene(w, h);
    OCIO::PackedImageDesc img(rgb.data(), w, h, 3);
    EXPECT_EQ(otm::look_exposure(cfg, "Gamma 2.2", img), 0.0);
    for (auto cpu : { look_processor(cfg, "Gamma 2.2")->getDefaultCPUProcessor(),
                      look_processor(cfg, kPhoto)->getOptimizedCPUProcessor(OCIO::OPTIMIZATION_DRAFT) }) {
        try {
            otm::set_look_exposure(cpu, 1.0);
            ADD_FAILURE() << "no dynamic property, no error";
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find("OPTIMIZATION_DRAFT"), std::string::npos) << e.what();
        }
    }
}

TEST(Host, SetOnGpuShaderDesc)
{
    auto desc = OCIO::GpuShaderDesc::CreateShaderDesc();
    look_processor(config(), kPhoto)->getDefaultGPUProcessor()->extractGpuShaderInfo(desc);
    otm::set_look_exposure(desc, -0.75);
    auto dp = desc->getDynamicProperty(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY);
    EXPECT_EQ(OCIO::DynamicPropertyValue::AsGradingPrimary(dp)->getValue().m_exposure.m_master, -0.75);
    auto gamma = OCIO::GpuShaderDesc::CreateShaderDesc();
    look_processor(config(), "Gamma 2.2")->getDefaultGPUProcessor()->extractGpuShaderInfo(gamma);
    EXPECT_THROW(otm::set_look_exposure(gamma, 1.0), std::runtime_error);
}

TEST(Host, DistinctProcessorsOnThreads)
{
    const auto cfg = config();
    long w, h;
    std::vector<float> rgb = scene(w, h);
    OCIO::PackedImageDesc img(rgb.data(), w, h, 3);
    const double ref = otm::look_exposure(cfg, kPhoto, img);
    std::vector<std::thread> threads;
    std::vector<double> got(4), set(4);
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            OCIO::PackedImageDesc mine(rgb.data(), w, h, 3);
            got[size_t(t)] = otm::look_exposure(cfg, kPhoto, mine, { std::nullopt, 1 });
            auto cpu = look_processor(cfg, kPhoto)->getDefaultCPUProcessor();
            for (int k = 0; k < 200; ++k)
                otm::set_look_exposure(cpu, 0.5 * t + 0.001 * k);
            set[size_t(t)] = exposure_of(cpu);
        });
    for (auto& th : threads)
        th.join();
    for (int t = 0; t < 4; ++t) {
        EXPECT_EQ(got[size_t(t)], ref);
        EXPECT_DOUBLE_EQ(set[size_t(t)], 0.5 * t + 0.199);
    }
}

// The dynamic exposure is bounded (plugin.h, kMaxDynamicStops): 1000 stops would turn grey into
// NaN; 126 still gives finite pixels. An image that needs more than 126 (1e-40 through
// Normalize) is refused by look_exposure
TEST(Host, ExposureBeyond126StopsIsRefused)
{
    auto cpu = look_processor(config(), kPhoto)->getDefaultCPUProcessor();
    for (double bad : { 1000.0, -126.5, std::nan(""), std::numeric_limits<double>::infinity() }) {
        try {
            otm::set_look_exposure(cpu, bad);
            ADD_FAILURE() << bad << " accepted";
        } catch (const std::runtime_error& e) {
            char v[32];
            std::snprintf(v, sizeof v, "%.6g", bad);
            EXPECT_EQ(std::string(e.what()), std::string("stops: ") + v
                                                 + " is out of range; expected -126 <= stops <= 126 (2^126: beyond it "
                                                   "the float scale overflows or flushes to 0)");
        }
    }
    otm::set_look_exposure(cpu, 126.0);
    float px[3] = { 0.18f, 0.18f, 0.18f };
    cpu->applyRGB(px);
    for (float v : px)
        EXPECT_TRUE(std::isfinite(v) && v >= 0 && v <= 1) << v;
    std::vector<float> tiny(16 * 16 * 3, 1e-40f);
    OCIO::PackedImageDesc img(tiny.data(), 16, 16, 3);
    try {
        otm::look_exposure(config(), "Normalize", img);
        ADD_FAILURE() << "a 1e-40 image through Normalize was measured";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("look 'Normalize': the image needs an exposure of 132.877 stops, beyond the "
                                             "126 a float OCIO chain applies"),
                  std::string::npos)
            << e.what();
    }
}

// A frame with nothing to measure (all NaN, all +Inf, all 0) keeps the look's grade: 0 stops,
// not the 14 stops that the log-average's delta alone would give
TEST(Host, NothingToMeasureKeepsTheGrade)
{
    const auto cfg = config();
    for (float v : { std::nanf(""), std::numeric_limits<float>::infinity(), 0.0f }) {
        std::vector<float> rgb(16 * 16 * 3, v);
        OCIO::PackedImageDesc img(rgb.data(), 16, 16, 3);
        for (const char* look : { kPhoto, "Normalize", "Ward 1994" })
            EXPECT_EQ(otm::look_exposure(cfg, look, img), 0.0) << look << " on " << v;
    }
}

// A file's calibration, as analyze reads it: OpenEXR whiteLuminance, Radiance's 179 lm/W, or none
TEST(Host, CalibrationOfAFile)
{
    const std::string dir = OTM_BINARY_DIR "/test-tmp/host_calibration";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const float px[3] = { 0.18f, 0.18f, 0.18f };
    auto write = [&](const std::string& path, std::optional<float> white) {
        OIIO::ImageSpec spec(1, 1, 3, OIIO::TypeDesc::FLOAT);
        if (white)
            spec.attribute("whiteLuminance", *white);
        auto out = OIIO::ImageOutput::create(path);
        ASSERT_TRUE(out && out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, px) && out->close()) << path;
    };
    write(dir + "/white.exr", 250.0f);
    write(dir + "/plain.exr", std::nullopt);
    write(dir + "/radiance.hdr", std::nullopt);
    otm::FileCalibration c = otm::read_calibration(dir + "/white.exr");
    EXPECT_EQ(c.nits_per_unit, std::optional<double>(250.0));
    EXPECT_EQ(c.source, "whiteLuminance 250 cd/m^2");
    c = otm::read_calibration(dir + "/radiance.hdr");
    EXPECT_EQ(c.nits_per_unit, std::optional<double>(179.0));  // Radiance's luminous efficacy, lm/W
    EXPECT_EQ(c.source, "Radiance 179 lm/W");
    c = otm::read_calibration(dir + "/plain.exr");
    EXPECT_FALSE(c.nits_per_unit);
    EXPECT_EQ(c.source, "none in " + dir + "/plain.exr");
    // Errors name the file; a FIFO is refused before anything opens it (it would block)
    std::filesystem::remove(dir + "/fifo", ec);
    ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0644), 0);
    std::ofstream(dir + "/text.exr") << "not an image";
    for (const auto& [file, why] : { std::pair<std::string, std::string>{ "/absent.exr", ": no such file" },
                                     { "/fifo", ": is a FIFO (named pipe), not a regular file; expected an image file" },
                                     { "/text.exr", ": not an image OpenImageIO reads" } }) {
        try {
            otm::read_calibration(dir + file);
            FAIL() << "no error for " << file;
        } catch (const std::runtime_error& e) {
            EXPECT_EQ(std::string(e.what()).rfind("read_calibration: " + dir + file + why, 0), 0u) << e.what();
        }
    }
}

// Ward 1994 works in cd/m^2: with a file's calibration the stops follow eq. 6 at that calibration;
// with none given the default is used and the measurement says it was assumed. A photographic
// look (relative) says nothing of it.
TEST(Host, CalibrationIsAnInputAndAnAssumptionIsSaid)
{
    const auto cfg = config();
    long w = 0, h = 0;
    std::vector<float> rgb = scene(w, h);
    OCIO::PackedImageDesc img(rgb.data(), w, h, 3);
    auto ward_stops = [&](double nits) {  // Ward 1994 eq. 6 by hand: s = m nits, Ld_max 100 cd/m^2
        const double lwa = log_average(rgb) * nits, lda = 50.0;
        const double m = (1.0 / 100.0) * std::pow((1.219 + std::pow(lda, 0.4)) / (1.219 + std::pow(lwa, 0.4)), 2.5);
        return std::log2(m * nits);
    };
    otm::MeasureOptions given;
    given.nits_per_unit = 179.0;
    const otm::LookMeasurement a = otm::measure_look(cfg, "Ward 1994", img, given);
    EXPECT_TRUE(a.uses_absolute_luminance);
    EXPECT_NEAR(a.scale_stops, ward_stops(179.0), 2e-6);
    EXPECT_EQ(a.nits_per_unit, 179.0);
    EXPECT_EQ(a.calibration, "nits_per_unit 179 cd/m^2 (given)");
    EXPECT_NEAR(a.viewer_exposure_stops, a.scale_stops - a.grade_scale_stops, 1e-12);
    EXPECT_EQ(otm::look_exposure(cfg, "Ward 1994", img, given), a.viewer_exposure_stops);
    const otm::LookMeasurement d = otm::measure_look(cfg, "Ward 1994", img);
    EXPECT_NEAR(d.scale_stops, ward_stops(100.0), 2e-6);
    EXPECT_GT(std::fabs(d.scale_stops - a.scale_stops), 0.1);  // the calibration decides the picture
    EXPECT_EQ(d.calibration, "default 100 cd/m^2 per unit, assumed: 'Ward 1994' works in absolute luminance (cd/m^2) "
                             "and nothing gave this image's calibration (nits per unit; a file's: OpenEXR "
                             "whiteLuminance, Radiance 179 lm/W)");
    const otm::LookMeasurement p = otm::measure_look(cfg, kPhoto, img);
    EXPECT_FALSE(p.uses_absolute_luminance);
    EXPECT_EQ(p.calibration, "default 100 cd/m^2 per unit");
    EXPECT_NEAR(p.scale_stops, std::log2(0.18 / log_average(rgb)), 2e-6);
    // Not measured (all NaN): nothing to set, the grade stays
    std::vector<float> nan(16 * 16 * 3, std::nanf(""));
    OCIO::PackedImageDesc none(nan.data(), 16, 16, 3);
    const otm::LookMeasurement n = otm::measure_look(cfg, "Ward 1994", none, given);
    EXPECT_FALSE(n.measured);
    EXPECT_TRUE(std::isnan(n.scale_stops));
    EXPECT_EQ(n.viewer_exposure_stops, 0.0);
}

// The image in another colour space of the config (a studio config's ACEScg) is converted with the
// config to the look's process space first: the same stops as the Rec.709 image
TEST(Host, SourceColourSpaceIsConvertedWithTheConfig)
{
    const auto cfg = config();
    long w = 0, h = 0;
    std::vector<float> rgb = scene(w, h);
    std::vector<float> ap1 = rgb;
    OCIO::PackedImageDesc ap1_desc(ap1.data(), w, h, 3);
    cfg->getProcessor("Linear Rec.709", "ACEScg")->getDefaultCPUProcessor()->apply(ap1_desc);
    double moved = 0;  // other numbers (grey stays grey: the coloured rows move)
    for (size_t i = 0; i < rgb.size(); ++i)
        moved = std::max(moved, std::fabs(double(ap1[i]) - double(rgb[i])) / double(rgb[i]));
    ASSERT_GT(moved, 0.01);
    OCIO::PackedImageDesc rec709(rgb.data(), w, h, 3);
    otm::MeasureOptions acescg;
    acescg.source_colorspace = "ACEScg";
    for (const char* look : { kPhoto, "Normalize", "Ward 1994" }) {
        const double want = otm::measure_look(cfg, look, rec709).scale_stops;
        EXPECT_NEAR(otm::measure_look(cfg, look, ap1_desc, acescg).scale_stops, want, 1e-5) << look;
        // Taken as Rec.709, the ACEScg numbers measure otherwise
        EXPECT_GT(std::fabs(otm::measure_look(cfg, look, ap1_desc).scale_stops - want), 1e-4) << look;
    }
    otm::MeasureOptions same;
    same.source_colorspace = "Linear Rec.709";
    EXPECT_EQ(otm::measure_look(cfg, kPhoto, rec709, same).scale_stops, otm::measure_look(cfg, kPhoto, rec709).scale_stops);
    otm::MeasureOptions bad;
    bad.source_colorspace = "Nope";
    try {
        otm::measure_look(cfg, kPhoto, rec709, bad);
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "source_colorspace: 'Nope' is not a colour space of the config");
    }
}

// A look whose curve is the image's own, with no files: config_with_image_curve() gives a config
// whose look reads the image's curve from memory; with look_exposure() set on its processor it
// equals the exact engine (`apply --operator ward97`, double) within the config's 3e-5
TEST(Host, ImageCurveWithoutFilesEqualsTheExactEngine)
{
    const auto cfg = config();
    const std::string look = "Histogram adjustment";
    EXPECT_TRUE(otm::look_has_curve(cfg, look));
    EXPECT_FALSE(otm::look_has_curve(cfg, kPhoto));
    long w = 0, h = 0;
    const std::vector<float> rgb = scene(w, h);
    const std::string dir = std::string(OTM_BINARY_DIR) + "/test-tmp/host_curve";
    std::filesystem::create_directories(dir);
    const std::string in = dir + "/in.exr", exact = dir + "/exact.exr";
    {
        auto out = OIIO::ImageOutput::create(in);
        ASSERT_TRUE(out && out->open(in, OIIO::ImageSpec(int(w), int(h), 3, OIIO::TypeDesc::FLOAT)));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()));
        out->close();
    }
    const std::string cmd = std::string("env -u OTM_GRADES -u OCIO ") + OTM_CLI + " apply '" + in + "' -o '" + exact
                            + "' --operator ward97 --display linear --depth float 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::vector<float> want(rgb.size());
    {
        auto inp = OIIO::ImageInput::open(exact);
        ASSERT_TRUE(inp);
        ASSERT_TRUE(inp->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, want.data()));
    }
    std::vector<float> px = rgb;
    OCIO::PackedImageDesc image(px.data(), w, h, 3);
    const double stops = otm::look_exposure(cfg, look, image);
    auto own = otm::config_with_image_curve(cfg, look, image);
    auto cpu = look_processor(own, look)->getDefaultCPUProcessor();
    otm::set_look_exposure(cpu, stops);
    cpu->apply(image);
    // The same exposure with the config's own (neutral) curve: the paper's linear scale
    std::vector<float> neutral = rgb;
    OCIO::PackedImageDesc nimage(neutral.data(), w, h, 3);
    auto plain = look_processor(cfg, look)->getDefaultCPUProcessor();
    otm::set_look_exposure(plain, stops);
    plain->apply(nimage);
    double worst = 0, moved = 0;
    for (size_t i = 0; i < px.size(); ++i) {
        worst = std::max(worst, std::fabs(std::clamp(double(px[i]), 0.0, 1.0) - want[i]));
        moved = std::max(moved, std::fabs(std::clamp(double(neutral[i]), 0.0, 1.0) - want[i]));
    }
    EXPECT_LE(worst, 3e-5);
    EXPECT_GT(moved, 1e-2);
    // The GPU shader of the same processor keeps the dynamic exposure
    auto shader = OCIO::GpuShaderDesc::CreateShaderDesc();
    look_processor(own, look)->getDefaultGPUProcessor()->extractGpuShaderInfo(shader);
    EXPECT_NO_THROW(otm::set_look_exposure(shader, stops));
    // Errors: one line naming the look
    try {
        otm::config_with_image_curve(cfg, "Nope", image);
        ADD_FAILURE() << "no throw";
    } catch (const std::runtime_error& e) {
        // the API's words, without the CLI's flag name
        EXPECT_EQ(std::string(e.what()).rfind("look: unknown look 'Nope'; expected one of ", 0), 0u) << e.what();
    }
    // The look in a config whose curve file was edited out: named, without the CLI's flag
    OCIO::ConfigRcPtr edited = cfg->createEditableCopy();
    auto l = edited->getLook(look.c_str())->createEditableCopy();
    l->setTransform(OCIO::ExposureContrastTransform::Create());
    edited->addLook(l);
    try {
        otm::config_with_image_curve(edited, look, image);
        ADD_FAILURE() << "no throw";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "look 'Histogram adjustment': its transform is not a group with a curve file");
    }
}
