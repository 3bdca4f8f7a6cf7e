// Shared test helpers: paths, the CLI runner, and the real-image set in ../shared/hdr.
#pragma once

#include "io/image_io.h"
#include "core/image.h"
#include "core/stats.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace otm::test {

inline std::string source_dir() { return OTM_SOURCE_DIR; }
inline std::string cli() { return OTM_CLI; }
inline std::string config_path() { return source_dir() + "/ocio/config.ocio"; }

// ../shared/hdr/openexr-images beside the project, or "" when absent (a user's checkout).
inline std::string shared_hdr()
{
    const std::filesystem::path p = std::filesystem::path(source_dir()) / ".." / "shared" / "hdr" / "openexr-images";
    return std::filesystem::is_directory(p) ? p.lexically_normal().string() : std::string();
}

#define OTM_REQUIRE_SHARED_HDR()                                                                     \
    do {                                                                                              \
        if (otm::test::shared_hdr().empty())                                                          \
            GTEST_SKIP() << "../shared/hdr is absent (as on a user's machine): real-image test skipped"; \
    } while (0)

// Real HDR photographs used by several tests (relative to shared_hdr()).
inline const std::vector<std::string>& real_images()
{
    static const std::vector<std::string> v = {
        "ScanLines/Desk.exr",      "ScanLines/StillLife.exr", "ScanLines/CandleGlass.exr",
        "ScanLines/Tree.exr",      "ScanLines/MtTamWest.exr", "ScanLines/Carrots.exr",
        "ScanLines/Cannon.exr",    "Tiles/GoldenGate.exr",    "MultiResolution/Bonita.exr",
        "MultiResolution/StageEnvLatLong.exr",
    };
    return v;
}

// The real images pfstools' operators take as they are: no non-positive, NaN or Inf pixel (pfstmo
// divides by Y), Rec.709 (no chromaticities attribute), one resolution
inline std::vector<std::string> pfs_clean_images()
{
    std::vector<std::string> out;
    for (const std::string& rel : real_images()) {
        const Image src = read_image(shared_hdr() + "/" + rel);
        const ImageStats s = compute_stats(src, luminance_weights(src.chromaticities));
        if (!(s.nonpositive_count || s.nan_count || s.inf_count || s.negative_channel_count
              || src.chromaticities_from_file || rel.find("MultiResolution") != std::string::npos))
            out.push_back(rel);
    }
    return out;
}

struct RunResult {
    int code;
    std::string output;  // stdout and stderr together
};

inline RunResult run(const std::string& cmd)
{
    RunResult r{ -1, {} };
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    if (!p)
        return r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0)
        r.output.append(buf, n);
    const int st = pclose(p);
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

// A file's bytes ("" where it cannot be read)
inline std::string slurp(const std::filesystem::path& p)
{
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

inline std::string quote(const std::string& s) { return "'" + s + "'"; }

// A grey image (R = G = B = Y, alpha 1) one pixel high, of the given luminances
inline Image grey_row(const std::vector<float>& Y)
{
    Image img = Image::make(int(Y.size()), 1);
    for (size_t i = 0; i < Y.size(); ++i) {
        float* p = img.pixel(i);
        p[0] = p[1] = p[2] = Y[i];
        p[3] = 1;
    }
    return img;
}

// Writes the RGB of `img` to an EXR of sample type `depth`, without alpha.
inline void write_exr(const std::string& path, const Image& img, PixelDepth depth)
{
    WriteOptions wo;
    wo.depth = depth;
    wo.write_alpha = false;
    write_image(path, img, wo);
}

// A fresh empty directory under the build tree for one test.
inline std::string temp_dir(const std::string& name)
{
    const auto p = std::filesystem::path(OTM_BINARY_DIR) / "test-tmp" / name;
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p.string();
}

}  // namespace otm::test
