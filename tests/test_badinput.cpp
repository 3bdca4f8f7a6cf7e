// Bad input: a catalogue of cases, each giving a one-line error that names the file or
// parameter, a non-zero exit code, no output file left behind, and an unchanged input.
#include "helpers.h"

#include "fs/output_file.h"
#include "io/preflight.h"

#include <ImfChannelList.h>
#include <ImfDeepFrameBuffer.h>
#include <ImfDeepScanLineOutputFile.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfRgbaFile.h>
#include <ImfPartType.h>
#include <OpenColorIO/OpenColorIO.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <chrono>
#include <csignal>
#include <cstring>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace otm;
using namespace otm::test;
namespace fs = std::filesystem;
namespace OCIO = OCIO_NAMESPACE;

namespace {

void spit(const std::string& p, const std::string& data)
{
    std::ofstream f(p, std::ios::binary);
    f << data;
}

size_t files_in(const std::string& dir)
{
    size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        n += e.is_regular_file();
    return n;
}

// A little-endian RGB PFM of w x h samples `v`, with the given scale line; `keep` bytes of the samples
void write_pfm(const std::string& p, int w, int h, const std::string& scale, float v, size_t keep = size_t(-1))
{
    std::string d = "PF\n" + std::to_string(w) + " " + std::to_string(h) + "\n" + scale + "\n";
    std::string px(size_t(w) * h * 3 * 4, '\0');
    for (size_t i = 0; i < px.size(); i += 4)
        std::memcpy(&px[i], &v, 4);
    spit(p, d + px.substr(0, std::min(keep, px.size())));
}

// A deep scanline EXR (one sample per pixel)
void write_deep_exr(const std::string& p)
{
    const int w = 4, h = 4;
    Imf::Header hd(w, h);
    hd.channels().insert("R", Imf::Channel(Imf::FLOAT));
    hd.setType(Imf::DEEPSCANLINE);
    hd.compression() = Imf::ZIPS_COMPRESSION;
    Imf::DeepScanLineOutputFile f(p.c_str(), hd);
    std::vector<unsigned> counts(w * h, 1);
    std::vector<float> vals(w * h, 1.0f);
    std::vector<float*> ptrs(w * h);
    for (int i = 0; i < w * h; ++i)
        ptrs[i] = &vals[i];
    Imf::DeepFrameBuffer fb;
    fb.insertSampleCountSlice(Imf::Slice(Imf::UINT, (char*)counts.data(), sizeof(unsigned), sizeof(unsigned) * w));
    fb.insert("R", Imf::DeepSlice(Imf::FLOAT, (char*)ptrs.data(), sizeof(float*), sizeof(float*) * w, sizeof(float)));
    f.setFrameBuffer(fb);
    f.writePixels(h);
}

// A valid DWAB EXR whose header declares 1048576 x 256 half RGB pixels in one chunk: a few
// hundred bytes that would take 25 GB to decode (made from a 16 x 256 file, windows patched)
void write_memory_bomb(const std::string& small, const std::string& p)
{
    std::string d = slurp(small);
    for (const std::string& name : { std::string("dataWindow\0box2i\0", 17), std::string("displayWindow\0box2i\0", 20) }) {
        const size_t at = d.find(name);
        ASSERT_NE(at, std::string::npos);
        const int32_t box[4] = { 0, 0, 1048575, 255 };
        std::memcpy(&d[at + name.size() + 4], box, 16);
    }
    spit(p, d);
}

struct Case {
    std::string name;
    std::string args;     // after the binary
    std::string message;  // must appear in the one line
    std::string input;    // file that must stay unchanged ("" for none)
    std::string env = {};  // environment for the command ("NAME=VALUE ...", "" for none)
};

class BadInput : public ::testing::Test {
protected:
    void SetUp() override
    {
        // One folder per test: ctest runs the tests of this fixture in parallel
        dir = temp_dir(std::string("badinput_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
        out_dir = dir + "/out";
        fs::create_directories(out_dir);
        ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 32x24").code, 0);
        good = dir + "/overcast.exr";
        const std::string data = slurp(good);
        spit(dir + "/empty.exr", "");
        spit(dir + "/truncated.exr", data.substr(0, data.size() / 2));
        std::string corrupt = data;
        for (size_t i = 400; i < corrupt.size(); i += 7)
            corrupt[i] = char(corrupt[i] ^ 0x5a);
        spit(dir + "/corrupt.exr", corrupt);
        spit(dir + "/text.exr", "this is not an image\n");
        spit(dir + "/image.xyz", std::string(256, '\x42'));
        fs::create_directories(dir + "/a_directory.exr");
        // A valid OCIO config without our looks
        auto raw = OCIO::Config::CreateRaw();
        std::ostringstream os;
        raw->serialize(os);
        spit(dir + "/foreign.ocio", os.str());
        // PFM: scale 0, NaN, truncated
        write_pfm(dir + "/scale0.pfm", 8, 8, "0", 0.5f);
        write_pfm(dir + "/scalenan.pfm", 8, 8, "nan", 0.5f);
        write_pfm(dir + "/truncated.pfm", 8, 8, "-1.0", 0.5f, 100);
        ASSERT_EQ(::mkfifo((dir + "/fifo.exr").c_str(), 0644), 0);
        write_deep_exr(dir + "/deep.exr");
    }
    std::string dir, out_dir, good;
};

void check(const Case& c, const std::string& out_dir)
{
    const std::string before = c.input.empty() ? "" : slurp(c.input);
    const size_t files_before = files_in(out_dir);
    const RunResult r = run((c.env.empty() ? "" : "env " + c.env + " ") + "timeout 60 " + quote(cli()) + " " + c.args);  // a hang fails, not blocks
    EXPECT_NE(r.code, 0) << c.name << ": exit code 0\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.name << ": not one line\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.name << ": message lacks '" << c.message << "'\n"
                                                           << r.output;
    EXPECT_EQ(r.output.rfind("ocio-tonemap: ", 0), 0u) << c.name << "\n" << r.output;
    EXPECT_EQ(files_in(out_dir), files_before) << c.name << ": left a file behind";
    if (!c.input.empty()) {
        EXPECT_EQ(slurp(c.input), before) << c.name << ": input modified";
    }
}

}  // namespace

TEST_F(BadInput, Catalogue)
{
    const std::string o = " -o " + quote(out_dir + "/o.png");
    const std::string in = quote(good);
    const std::string cfg = " --engine ocio --config " + quote(config_path());
    const std::vector<Case> cases = {
        { "missing file", "apply " + quote(dir + "/nope.exr") + o, dir + "/nope.exr: no such file", "" },
        { "empty file", "apply " + quote(dir + "/empty.exr") + o, dir + "/empty.exr: file is empty", dir + "/empty.exr" },
        { "truncated file", "apply " + quote(dir + "/truncated.exr") + o, dir + "/truncated.exr: cannot read", dir + "/truncated.exr" },
        { "corrupt file", "apply " + quote(dir + "/corrupt.exr") + o, dir + "/corrupt.exr: cannot read", dir + "/corrupt.exr" },
        { "not an image", "apply " + quote(dir + "/text.exr") + o, dir + "/text.exr: cannot read", dir + "/text.exr" },
        { "unknown format", "apply " + quote(dir + "/image.xyz") + o, dir + "/image.xyz: cannot read", dir + "/image.xyz" },
        { "directory as input", "apply " + quote(dir + "/a_directory.exr") + o, "is a directory, expected an image file", "" },
        { "wrong --config", "apply " + in + o + " --engine ocio --config " + quote(dir + "/none.ocio") + " --look Normalize",
          "--config: " + dir + "/none.ocio: no such config file", good },
        { "config without our looks", "apply " + in + o + " --engine ocio --config " + quote(dir + "/foreign.ocio") + " --look Normalize",
          "has no look 'Normalize' (is it an ocio-tonemap config?)", good },
        { "unknown look", "apply " + in + o + cfg + " --look Drago", "--look: unknown look 'Drago'; expected one of", good },
        { "unknown operator", "apply " + in + o + " --operator durand", "--operator: unknown operator 'durand'", good },
        { "fattal beta <= 0", "apply " + in + o + " --operator fattal --beta 0",
          "--beta: 0 is out of range; expected 0 < beta <= 2", good },
        { "fattal --global with --local", "apply " + in + o + " --operator fattal --global --local",
          "--global: not with --local (the gradient step is fattal's local variant)", good },
        { "fattal option on reinhard", "apply " + in + o + " --operator reinhard --beta 0.8",
          "--beta: not an option of operator 'reinhard'; it is fattal's", good },
        { "key <= 0", "apply " + in + o + " --key -0.5", "--key: -0.5 is out of range; expected 0 < key <= 1, or auto", good },
        { "negative white", "apply " + in + o + " --white -4", "--white: -4 is out of range; expected white > 0", good },
        { "gamma <= 0", "apply " + in + o + " --gamma 0", "--gamma: 0 is out of range; expected 1 <= gamma <= 3", good },
        { "radius < 0", "bloom " + in + " -o " + quote(out_dir + "/b.exr") + " --radius -3",
          "--radius: -3 is out of range; expected 0 <= radius <= 4096 pixels", good },
        { "NaN as a number", "apply " + in + o + " --delta nan", "--delta: nan is out of range; expected 0 < delta <= 1", good },
        { "not a number", "apply " + in + o + " --operator ward94 --ld-max lots", "--ld-max: 'lots' is not a number", good },
        { "another operator's option", "apply " + in + o + " --ld-max 200",
          "ocio-tonemap: --ld-max: not an option of operator 'reinhard'; it is ward94's; see 'ocio-tonemap help'", good },
        { "missing output directory", "apply " + in + " -o " + quote(dir + "/no/such/dir/o.png"), "does not exist", good },
        { "read-only output directory", "apply " + in + " -o /proc/otm-out.png", "/proc/otm-out.png: cannot write", good },
        { "output equals input", "apply " + in + " -o " + in + " --display linear", "output is the same file as the input; pass --force", good },
        { "unknown option", "apply " + in + o + " --keyy 0.2", "--keyy: unknown option", good },
        { "missing value", "apply " + in + o + " --key", "--key: missing value", good },
        { "option given twice", "apply " + in + o + " --key 0.3 --key 0.5",
          "ocio-tonemap: --key: given twice ('0.3', then '0.5'); give it once", good },
        { "operator given twice", "apply " + in + o + " --operator ward94 --operator reinhard",
          "ocio-tonemap: --operator: given twice ('ward94', then 'reinhard'); give it once", good },
        { "output given twice", "apply " + in + o + " -o " + quote(out_dir + "/p.png"),
          "given twice", good },
        { "unknown display", "apply " + in + o + " --display hdr10", "--display: unknown display 'hdr10'", good },
        { "unknown working space", "apply " + in + o + " --working-space p3", "--working-space: unknown space 'p3'", good },
        { "percentile 0", "apply " + in + o + " --operator normalize --max-percentile 0", "--max-percentile: 0 is out of range", good },
        { "bloom mix > 1", "apply " + in + o + " --bloom-radius 8 --bloom-mix 2", "--bloom-mix: 2 is out of range; expected 0 <= mix <= 1", good },
        { "bloom threshold < 0", "bloom " + in + " -o " + quote(out_dir + "/b.exr") + " --radius 8 --threshold -1",
          "--threshold: -1 is out of range", good },
        { "bloom to an 8-bit file", "bloom " + in + " -o " + quote(out_dir + "/b.png") + " --radius 8",
          "bloom writes scene-linear HDR", good },
        { "unknown engine", "apply " + in + o + " --engine gpu", "--engine: unknown engine 'gpu'", good },
        { "gamma without a display", "apply " + in + o + cfg + " --look Normalize --display gamma --gamma 2.0",
          "--gamma: 2 has no display colour space in the config", good },
        { "bad scene size", "scenes -o " + quote(out_dir) + " --size 0x10", "--size: '0x10' is out of range", "" },
        { "uninterpretable channels", "apply " + quote(dir + "/zdepth.exr") + o, "cannot interpret channels (Z)", "" },
        // The guarded writer: --report never replaces the input or the image
        { "--report over the input", "apply " + in + o + " --operator auto --report " + in,
          "ocio-tonemap: --report: " + good + ": is the input file " + good + "; choose another file name", good },
        { "--report over the image", "apply " + in + o + " --operator auto --report " + quote(out_dir + "/o.png"),
          "ocio-tonemap: --report: " + out_dir + "/o.png: is also the file of " + out_dir + "/o.png; choose another file name", good },
        { "--report without auto (ocio engine)", "apply " + in + o + cfg + " --look Normalize --report " + quote(out_dir + "/r.json"),
          "ocio-tonemap: --report: only with --operator auto", good },
        { "output name over NAME_MAX", "apply " + in + " -o " + quote(out_dir + "/" + std::string(260, 'n') + ".png"),
          "file name is 264 bytes long; expected at most 255", good },
        { "output to a device", "apply " + in + " -o /dev/null",
          "ocio-tonemap: /dev/null: is not a regular file (a device, FIFO or socket); expected a file name", good },
        { "output to a FIFO", "apply " + in + " -o " + quote(dir + "/fifo.exr") + " --display linear",
          "ocio-tonemap: " + dir + "/fifo.exr: is not a regular file (a device, FIFO or socket); expected a file name", good },
        { "empty output name", "apply " + in + " -o ''", "ocio-tonemap: output: empty file name", good },
        // Not regular files: refused before any decoder probes them
        { "/dev/zero", "apply /dev/zero" + o, "ocio-tonemap: /dev/zero: is a device, not a regular file; expected an image file", "" },
        { "FIFO", "apply " + quote(dir + "/fifo.exr") + o,
          "ocio-tonemap: " + dir + "/fifo.exr: is a FIFO (named pipe), not a regular file; save the stream to a file and read that", "" },
        // PFM headers
        { "PFM scale 0", "apply " + quote(dir + "/scale0.pfm") + o, "ocio-tonemap: " + dir
          + "/scale0.pfm: PFM scale '0' is not valid; expected a finite non-zero number (negative: little-endian, positive: big-endian)", dir + "/scale0.pfm" },
        { "PFM scale NaN", "apply " + quote(dir + "/scalenan.pfm") + o, dir + "/scalenan.pfm: PFM scale 'nan' is not valid", dir + "/scalenan.pfm" },
        { "PFM truncated", "apply " + quote(dir + "/truncated.pfm") + o, "ocio-tonemap: " + dir
          + "/truncated.pfm: PFM file is truncated: its header declares 8 x 8 x 3 floats (768 bytes), the file holds 100", dir + "/truncated.pfm" },
        { "deep EXR", "apply " + quote(dir + "/deep.exr") + o, "ocio-tonemap: " + dir
          + "/deep.exr: deep image (several samples per pixel) is not supported; flatten it first, e.g. oiiotool " + dir
          + "/deep.exr --flatten -o flat.exr", dir + "/deep.exr" },
        // Working memory: 1048576 x 256 x (6 B in the file + 96 B working) = 25.5 GiB. Read in bands
        // of 64 rows (64 x 1048576 x (6 + 2 x 16) B = 2.4 GiB), it is found truncated in the first
        { "memory bomb", "apply " + quote(dir + "/bomb.exr") + o + " --max-memory 16G", "ocio-tonemap: " + dir
          + "/bomb.exr: cannot read pixels (Failed OpenEXR read: ", dir + "/bomb.exr" },
        { "memory bomb with bloom", "apply " + quote(dir + "/bomb.exr") + o + " --max-memory 16G --bloom-radius 8",
          "ocio-tonemap: " + dir + "/bomb.exr: 1048576 x 256 pixels need about 25.5 GB of working memory, above the "
          "limit of 16.0 GB; pass --max-memory 26G to allow it (default: this machine's memory); a frame above the limit "
          "is tone-mapped in bands, but not with --bloom-radius (bloom spreads light across the frame)", dir + "/bomb.exr" },
        // Whole: 32 x 24 x (12 + 96) B = 81.0 KiB; in one band of 24 rows: 24 x 32 x (12 + 2 x 16) B = 33.0 KiB
        { "--max-memory below one band", "apply " + in + o + " --max-memory 16K", "ocio-tonemap: " + good
          + ": even in bands of 24 rows, 32 x 24 pixels need about 33.0 KB of working memory, above the limit of 16.0 KB; "
            "pass --max-memory 1G to allow it", good },
        { "--max-memory not a size", "apply " + in + o + " --max-memory lots", "ocio-tonemap: --max-memory: 'lots' is not a size; "
          "expected a positive number of bytes with an optional K, M, G or T suffix, e.g. 16G", good },
        // 16384 x 16384 x (16 + 96) B = 28 GiB
        { "demo frames over --max-memory", "demo --out " + quote(out_dir + "/demo") + " --size 16384x16384 --max-memory 8G",
          "ocio-tonemap: --size: 16384x16384 frames need about 28.0 GB of working memory, above the limit of 8.0 GB; pass a "
          "smaller --size, or --max-memory 28G to allow it", "" },
        // 100000 x 100000 x (12 B of float RGB + 96 B) = 1.08e12 B = 1005.8 GiB
        // 1005.8 GB whole: read in bands, its first band is missing
        { "Radiance header of 1e10 pixels", "apply " + quote(dir + "/huge.hdr") + o, "ocio-tonemap: " + dir
          + "/huge.hdr: cannot read pixels (Read error reading pixels on scanline 0)", dir + "/huge.hdr" },
        { "Radiance header of 1e10 pixels, auto", "apply " + quote(dir + "/huge.hdr") + o + " --operator auto",
          "ocio-tonemap: " + dir + "/huge.hdr: 100000 x 100000 pixels need about 1005.8 GB of working memory, above the "
          "limit of", dir + "/huge.hdr" },
        // Truncated TIFFs: libtiff reads the missing strips and tiles as zeros, without an error
        { "truncated TIFF strips", "apply " + quote(dir + "/truncated.tif") + o, "ocio-tonemap: " + dir
          + "/truncated.tif: TIFF file is truncated: strip ", dir + "/truncated.tif" },
        { "truncated TIFF tiles", "apply " + quote(dir + "/truncated_tiles.tif") + o, "ocio-tonemap: " + dir
          + "/truncated_tiles.tif: TIFF file is truncated: tile ", dir + "/truncated_tiles.tif" },
        // Truncated PNG (libpng would add its own stderr line) and JPEG (libjpeg fills with grey)
        { "truncated PNG", "apply " + quote(dir + "/truncated.png") + o, "ocio-tonemap: " + dir
          + "/truncated.png: PNG file is truncated: it ends in its IDAT chunk, before IEND (the file has ", dir + "/truncated.png" },
        { "truncated JPEG", "apply " + quote(dir + "/truncated.jpg") + o, "ocio-tonemap: " + dir
          + "/truncated.jpg: JPEG file is truncated: no end-of-image marker after its scan (the file has ", dir + "/truncated.jpg" },
        { "scenes into a file", "scenes -o /dev/null", "ocio-tonemap: -o: /dev/null: cannot create the folder (Not a directory)", "" },
        { "demo into /proc", "demo --out /proc/otm-demo", "ocio-tonemap: --out: /proc/otm-demo: cannot create the folder (", "" },
        // Options: never accepted and ignored
        { "bloom option of another command", "apply " + in + o + " --radius 8", "ocio-tonemap: --radius: unknown option of 'apply'", good },
        { "--bloom-method without --bloom-radius", "apply " + in + o + " --bloom-method fast",
          "ocio-tonemap: --bloom-method: only with --bloom-radius R", good },
        { "--bloom-radius < 0 names --bloom-radius", "apply " + in + o + " --bloom-radius -3",
          "ocio-tonemap: --bloom-radius: -3 is out of range; expected 0 <= radius <= 4096 pixels", good },
        { "--seed < 0", "apply " + in + o + " --operator night --seed -1",
          "ocio-tonemap: --seed: '-1' is out of range; expected an integer 0 <= seed <= 4294967295", good },
        { "--seed over 32 bits", "apply " + in + o + " --operator night --seed 4294967296",
          "ocio-tonemap: --seed: '4294967296' is out of range; expected an integer 0 <= seed <= 4294967295", good },
        { "--depth half to PNG", "apply " + in + o + " --depth half", "ocio-tonemap: --depth: half is not available for PNG (.png); expected 8 or 16", good },
        { "--depth 8 to EXR", "apply " + in + " -o " + quote(out_dir + "/o.exr") + " --depth 8",
          "ocio-tonemap: --depth: 8 is not available for OpenEXR (.exr); expected half or float", good },
        { "--depth 16 to JPEG", "apply " + in + " -o " + quote(out_dir + "/o.jpg") + " --depth 16",
          "ocio-tonemap: --depth: 16 is not available for JPEG (.jpg); expected 8", good },
        // Config errors name where the config came from, and its path
        { "$OCIO missing", "apply " + in + o + " --engine ocio --look Normalize", "ocio-tonemap: $OCIO: " + dir + "/none.ocio: no such config file", good },
        { "--config a directory", "apply " + in + o + " --engine ocio --config " + quote(dir) + " --look Normalize",
          "ocio-tonemap: --config: " + dir + ": is a directory; expected a config file (e.g. DIR/config.ocio)", good },
        { "config of another project", "apply " + in + o + " --engine ocio --config " + quote(dir + "/foreign.ocio") + " --look Normalize",
          "ocio-tonemap: --config: " + dir + "/foreign.ocio: has no look 'Normalize' (is it an ocio-tonemap config?)", good },
        { "truncated .ctf in the config", "apply " + in + o + " --engine ocio --config " + quote(dir + "/cfg/config.ocio") + " --look Normalize",
          "ocio-tonemap: --look 'Normalize': OpenColorIO cannot build it (The specified transform file '" + dir
          + "/cfg/luts/normalize_dynamic.ctf' could not be loaded. All formats have been tried.", good },
    };
    {
        // $OCIO for the one case that needs it (every other case passes --config or the exact engine)
        ASSERT_EQ(run("oiiotool --pattern constant:color=1,0.5,0.25 16x256 3 -d half --compression dwab -o "
                      + quote(dir + "/small_dwab.exr")).code, 0);
        write_memory_bomb(dir + "/small_dwab.exr", dir + "/bomb.exr");
        spit(dir + "/huge.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n");
        // Noise, so that the strips do not compress to nothing; cut to half
        for (const std::string& t : { std::string("truncated.png"), std::string("truncated.jpg") }) {
            const std::string full = dir + "/full_" + t;
            ASSERT_EQ(run("oiiotool --pattern noise:type=uniform 64x64 3 -d uint8 -o " + quote(full)).code, 0);
            const std::string d = slurp(full);
            spit(dir + "/" + t, d.substr(0, d.size() / 2));
        }
        for (const std::string& t : { std::string("truncated.tif"), std::string("truncated_tiles.tif") }) {
            const std::string full = dir + "/full_" + t;
            ASSERT_EQ(run("oiiotool --pattern noise:type=uniform 64x64 3 -d uint16 "
                          + std::string(t == "truncated.tif" ? "" : "--tile 16 16 ") + "-o " + quote(full)).code, 0);
            const std::string d = slurp(full);
            spit(dir + "/" + t, d.substr(0, d.size() / 2));
        }
        fs::copy(source_dir() + "/ocio", dir + "/cfg", fs::copy_options::recursive);
        const std::string lut = dir + "/cfg/luts/normalize_dynamic.ctf";
        ASSERT_TRUE(fs::exists(lut));
        spit(lut, slurp(lut).substr(0, 120));
    }
    // A file whose only channel is a depth: write it with the CLI's own reader in mind
    {
        std::string cmd = "oiiotool --pattern constant:color=1 8x8 1 --chnames Z -o " + quote(dir + "/zdepth.exr");
        ASSERT_EQ(run(cmd).code, 0);
    }
    EXPECT_GE(cases.size(), 55u);
    for (const Case& c : cases) {
        if (c.name == "$OCIO missing")
            ::setenv("OCIO", (dir + "/none.ocio").c_str(), 1);
        check(c, out_dir);
        ::unsetenv("OCIO");
    }

}

// The files shots and studios bring (frame-stats files, plans, cut lists, grades) get the checks
// images get: no FIFO, device or directory is opened, a version or a value out of range is
// refused naming the file, the frame and the key
TEST_F(BadInput, ShotFilesAreCheckedLikeImages)
{
    for (int f = 1; f <= 2; ++f)
        fs::copy_file(good, dir + "/seq." + std::to_string(f) + ".exr");
    const std::string seq = quote(dir + "/seq.%d.exr") + " --frames 1-2";
    const std::string o = " -o " + quote(out_dir + "/o.%d.exr");
    const std::string fifo = dir + "/fifo.exr", folder = dir + "/a_directory.exr";
    // A real plan of the shot, then forged copies
    ASSERT_EQ(run(quote(cli()) + " analyze " + seq + " --stats-dir " + quote(dir + "/stats")).code, 0);
    ASSERT_EQ(run(quote(cli()) + " plan " + quote(dir + "/stats") + " -o " + quote(dir + "/plan.json")).code, 0);
    const nlohmann::json plan = nlohmann::json::parse(slurp(dir + "/plan.json"));
    auto forged = [&](const std::string& name, const std::function<void(nlohmann::json&)>& change) {
        nlohmann::json j = plan;
        change(j);
        spit(dir + "/" + name, j.dump());
        return dir + "/" + name;
    };
    const std::string v99 = forged("v99.json", [](nlohmann::json& j) { j["version"] = 99; });
    const std::string twice = forged("twice.json", [](nlohmann::json& j) { j["frames"][1]["frame"] = 1; });
    const std::string wide = forged("wide.json", [](nlohmann::json& j) { j["frames"][0]["frame"] = 4294967299ULL; });
    const std::string dark = forged("dark.json", [](nlohmann::json& j) { j["frames"][1]["planned"]["scale_stops"] = -200; });
    const std::string huge = forged("huge.json", [](nlohmann::json& j) { j["frames"][0]["planned"]["scale_stops"] = 1e308; });
    // A stats folder whose frame is a FIFO; one whose look exposure is 1e308
    fs::create_directories(dir + "/fifo_stats");
    ASSERT_EQ(::mkfifo((dir + "/fifo_stats/frame_1.json").c_str(), 0644), 0);
    fs::create_directories(dir + "/bad_stats");
    for (int f = 1; f <= 2; ++f) {
        nlohmann::json j = nlohmann::json::parse(slurp(dir + "/stats/frame_" + std::to_string(f) + ".json"));
        j["looks"]["Normalize"]["scale_stops"] = f == 2 ? 1e308 : 0.0;
        spit(dir + "/bad_stats/frame_" + std::to_string(f) + ".json", j.dump());
    }
    // Frame 10 of the shot, which frame 1's output of -o seq.%d0.exr would replace
    fs::copy_file(good, dir + "/seq.10.exr");
    // A stats folder that measures a look the config lacks
    fs::create_directories(dir + "/alien_stats");
    for (int f = 1; f <= 2; ++f) {
        nlohmann::json j = nlohmann::json::parse(slurp(dir + "/stats/frame_" + std::to_string(f) + ".json"));
        j["looks"]["Mystery"] = j["looks"]["Normalize"];
        spit(dir + "/alien_stats/frame_" + std::to_string(f) + ".json", j.dump());
    }
    // The score command's inputs: a FIFO, a folder, a float image as LDR, a tone-mapped image of another size
    ASSERT_EQ(run(quote(cli()) + " apply " + quote(good) + " -o " + quote(dir + "/ldr.png")).code, 0);
    ASSERT_EQ(run("oiiotool " + quote(dir + "/ldr.png") + " --resize 16x12 -o " + quote(dir + "/half.png")).code, 0);
    // A grade folder whose Normalize grade is a FIFO
    fs::create_directories(dir + "/fifo_grades");
    ASSERT_EQ(::mkfifo((dir + "/fifo_grades/normalize_grade.clf").c_str(), 0644), 0);
    // A grade folder whose curve grade (Histogram adjustment's) is a FIFO, and one without it
    for (const char* g : { "/fifo_curve", "/no_curve" }) {
        fs::create_directories(dir + g);
        fs::copy_file(source_dir() + "/ocio/grades/histogram_adjustment_grade.clf",
                      dir + g + "/histogram_adjustment_grade.clf", fs::copy_options::overwrite_existing);
    }
    ASSERT_EQ(::mkfifo((dir + "/fifo_curve/histogram_adjustment_curve.clf").c_str(), 0644), 0);
    const std::string cfg = " --config " + quote(config_path());
    const std::vector<Case> cases = {
        { "FIFO as --cuts", "apply " + seq + " --cuts " + quote(fifo) + o,
          "ocio-tonemap: --cuts: " + fifo + ": is a FIFO (named pipe), not a regular file; expected a cut list (frame numbers)", "" },
        { "/dev/zero as --cuts", "apply " + seq + " --cuts /dev/zero" + o,
          "ocio-tonemap: --cuts: /dev/zero: is a device, not a regular file; expected a cut list (frame numbers)", "" },
        { "/dev/urandom as --cuts", "apply " + seq + " --cuts /dev/urandom" + o,
          "ocio-tonemap: --cuts: /dev/urandom: is a device, not a regular file", "" },
        { "directory as --cuts", "apply " + seq + " --cuts " + quote(folder) + o,
          "ocio-tonemap: --cuts: " + folder + ": is a directory; expected a cut list (frame numbers)", "" },
        { "FIFO as --plan", "apply " + seq + " --plan " + quote(fifo) + o,
          "ocio-tonemap: --plan: " + fifo + ": is a FIFO (named pipe), not a regular file; expected an ocio-tonemap-plan file", "" },
        { "missing --plan", "apply " + seq + " --plan " + quote(dir + "/none.json") + o,
          "ocio-tonemap: --plan: " + dir + "/none.json: no such file", "" },
        { "plan of another version", "apply " + seq + " --plan " + quote(v99) + o,
          "ocio-tonemap: --plan: " + v99 + ": version 99; expected 1 to 2 (a file of another ocio-tonemap version?)", v99 },
        { "frame planned twice", "apply " + seq + " --plan " + quote(twice) + o,
          "ocio-tonemap: --plan: " + twice + ": frame 1 is planned twice", twice },
        { "frame beyond int", "apply " + seq + " --plan " + quote(wide) + o,
          "has no frame number in -2147483647..2147483647", wide },
        { "planned -200 stops", "apply " + seq + " --plan " + quote(dark) + o, "ocio-tonemap: --plan: " + dark
          + ": frame 2: scale_stops: -200 is out of range; expected -128 <= value <= 128, or null", dark },
        { "planned 1e308 stops", "apply " + seq + " --plan " + quote(huge) + o, "ocio-tonemap: --plan: " + huge
          + ": frame 1: scale_stops: 1e+308 is out of range; expected -128 <= value <= 128, or null", huge },
        { "FIFO in the stats folder", "plan " + quote(dir + "/fifo_stats") + " -o " + quote(out_dir + "/p.json"),
          "ocio-tonemap: " + dir + "/fifo_stats: " + dir
          + "/fifo_stats/frame_1.json: is a FIFO (named pipe), not a regular file; expected an ocio-tonemap-frame-stats file", "" },
        { "look exposure 1e308 in a stats file", "plan " + quote(dir + "/bad_stats") + " -o " + quote(out_dir + "/p.json"),
          "ocio-tonemap: " + dir + "/bad_stats/frame_2.json: looks: Normalize: scale_stops: 1e+308 is out of range", "" },
        { "plan --write-grades with a look the config lacks",
          "plan " + quote(dir + "/alien_stats") + " -o " + quote(out_dir + "/p.json") + " --write-grades "
              + quote(out_dir + "/grades") + cfg,
          "ocio-tonemap: " + dir + "/alien_stats: the statistics files measure the look 'Mystery', but " + config_path()
              + " (--config) cannot give its grade: unknown look 'Mystery'; expected one of", "" },
        { "-o over another frame of the shot", "apply " + quote(dir + "/seq.%d.exr") + " --frames 1 -o "
              + quote(dir + "/seq.%d0.exr"),
          "ocio-tonemap: -o: " + dir + "/seq.10.exr: is frame 10 of the input shot " + dir
              + "/seq.%d.exr, outside this run's frames; choose another -o pattern", dir + "/seq.10.exr" },
        { "FIFO as the score's LDR", "score " + quote(good) + " " + quote(fifo),
          "ocio-tonemap: " + fifo + ": is a FIFO (named pipe), not a regular file", "" },
        { "folder as the score's HDR", "score " + quote(folder) + " " + quote(dir + "/ldr.png"),
          "ocio-tonemap: " + folder + ": is a directory", "" },
        { "float LDR to score", "score " + quote(good) + " " + quote(good),
          "ocio-tonemap: " + good + ": TMQI scores a display-encoded image of 8- or 16-bit samples", good },
        { "LDR of another size to score", "score " + quote(good) + " " + quote(dir + "/half.png"),
          "ocio-tonemap: " + dir + "/half.png: 16 x 12 pixels, but " + good + " has 32 x 24; TMQI compares images of one size", "" },
        { "FIFO as a grade", "analyze " + quote(good) + " --look Normalize" + cfg,
          "ocio-tonemap: OTM_GRADES: " + dir + "/fifo_grades/normalize_grade.clf: is a FIFO (named pipe), not a regular file; "
          "expected a grade file (.clf)", good, "OTM_GRADES=" + quote(dir + "/fifo_grades") },
        { "FIFO as a grade (ocio engine)", "apply " + quote(good) + " -o " + quote(out_dir + "/g.png") + " --engine ocio"
          + cfg + " --look Normalize",
          "ocio-tonemap: OTM_GRADES: " + dir + "/fifo_grades/normalize_grade.clf: is a FIFO (named pipe)", good,
          "OTM_GRADES=" + quote(dir + "/fifo_grades") },
        { "FIFO as a curve grade (ocio engine)", "apply " + quote(good) + " -o " + quote(out_dir + "/c.png")
          + " --engine ocio" + cfg + " --look 'Histogram adjustment'",
          "ocio-tonemap: OTM_GRADES: " + dir + "/fifo_curve/histogram_adjustment_curve.clf: is a FIFO (named pipe), not a "
          "regular file; expected a curve grade file (.clf)", good, "OTM_GRADES=" + quote(dir + "/fifo_curve") },
        { "no curve grade (ocio engine)", "apply " + quote(good) + " -o " + quote(out_dir + "/c.png")
          + " --engine ocio" + cfg + " --look 'Histogram adjustment'",
          "ocio-tonemap: OTM_GRADES: " + dir + "/no_curve/histogram_adjustment_curve.clf: no such file", good,
          "OTM_GRADES=" + quote(dir + "/no_curve") },
    };
    for (const Case& c : cases)
        check(c, out_dir);
    EXPECT_FALSE(fs::exists(out_dir + "/grades")) << "plan --write-grades left a folder behind";
}

// An image whose whole range is below what a float OCIO chain holds (1e-40: float denormals)
// through an adaptive look: refused in one line instead of a wrong picture (the exact engine,
// in double, maps it as any other image)
TEST_F(BadInput, DenormalImageThroughALookIsRefused)
{
    Image img = Image::make(16, 16);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            img.pixel(i)[c] = 1e-40f;
    const std::string in = dir + "/denormal.exr";
    write_exr(in, img, PixelDepth::Float);
    check({ "1e-40 image through Normalize", "apply " + quote(in) + " -o " + quote(out_dir + "/n.png")
                + " --engine ocio --config " + quote(config_path()) + " --look Normalize",
            "ocio-tonemap: look 'Normalize': the image needs an exposure of 132.877 stops, beyond the 126 a float OCIO "
            "chain applies (its luminance lies below about 1e-38): scale it first, or use the exact engine", in },
          out_dir);
    const RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(out_dir + "/e.png") + " --operator normalize");
    EXPECT_EQ(r.code, 0) << r.output;
}

// A 3e38 speck among 0.5s, bloomed at r = 8: the transforms leave every pixel its own error (their
// residue was 4e19 in the corners of the kernel's square outside its disc, 2e28 in float),
// through the command as a user runs it
TEST_F(BadInput, BloomBesideAnExtremeSpeckMatchesDirect)
{
    Image img = Image::make(96, 96);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            img.pixel(i)[c] = i == 48 * 96 + 48 ? 3e38f : 0.5f;
    const std::string in = dir + "/speck.exr";
    write_exr(in, img, PixelDepth::Float);
    std::map<std::string, Image> out;
    for (const char* m : { "direct", "fft", "fast" }) {
        const std::string o = out_dir + "/speck_" + m + ".exr";
        const RunResult r = run(quote(cli()) + " bloom " + quote(in) + " -o " + quote(o) + " --radius 8 --method " + m);
        ASSERT_EQ(r.code, 0) << r.output;
        out[m] = read_image(o);
    }
    for (const char* m : { "fft", "fast" }) {
        double worst = 0;
        for (size_t i = 0; i < img.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double d = out["direct"].pixel(i)[c], x = out[m].pixel(i)[c];
                worst = std::max(worst, std::fabs(x - d) / d);
            }
        EXPECT_LE(worst, std::string(m) == "fft" ? 1e-7 : 1e-5) << m;  // float output: 6e-8 of rounding
    }
    EXPECT_FLOAT_EQ(out["fft"].pixel(size_t(48 + 7) * 96 + 48 + 7)[0], 0.5f);  // d = 9.9 > r, in the square
}

TEST_F(BadInput, DiskFullLeavesNothingBehind)
{
    // A 64 KiB tmpfs: the output cannot fit
    const std::string small = dir + "/small";
    fs::create_directories(small);
    if (mount("tmpfs", small.c_str(), "tmpfs", 0, "size=64k") != 0)
        GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): disk-full case skipped";
    const std::string big = dir + "/big.exr";
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir + "/bigscenes") + " --size 512x512").code, 0);
    const std::string in = dir + "/bigscenes/sunlit_interior.exr";
    const RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(small + "/o.exr") + " --display linear --depth float");
    const size_t left = files_in(small);
    umount(small.c_str());
    EXPECT_NE(r.code, 0) << r.output;
    EXPECT_NE(r.output.find(small + "/o.exr: cannot write"), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_EQ(left, 0u) << "a partial file was left on the full disk";
}

// A command whose last output fails leaves none of its outputs: the image is not committed when
// --report cannot be written (/proc refuses new files even to root)
TEST_F(BadInput, FailingReportLeavesNoImage)
{
    const RunResult r = run(quote(cli()) + " apply " + quote(good) + " -o " + quote(out_dir + "/o.png")
                            + " --operator auto --report /proc/otm-report.json");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("ocio-tonemap: --report: /proc/otm-report.json: cannot write ("), std::string::npos) << r.output;
    EXPECT_EQ(files_in(out_dir), 0u) << "the image was committed without its report";
}

// Where the outputs work, both are there and the report is JSON of the decisions
TEST_F(BadInput, ImageAndReportAreCommittedTogether)
{
    const RunResult r = run(quote(cli()) + " apply " + quote(good) + " -o " + quote(out_dir + "/o.png")
                            + " --operator auto --report " + quote(out_dir + "/r.json"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::is_regular_file(out_dir + "/o.png"));
    EXPECT_NE(slurp(out_dir + "/r.json").find("\"operator\""), std::string::npos);
    EXPECT_EQ(files_in(out_dir), 2u);  // no temporary file left
}

// Overwriting a file keeps its mode (0600 stays 0600), and a symlink stays a link to the new file
TEST_F(BadInput, OverwriteKeepsModeAndSymlinks)
{
    const std::string t = out_dir + "/private.png";
    spit(t, "old");
    ASSERT_EQ(::chmod(t.c_str(), 0600), 0);
    RunResult r = run(quote(cli()) + " apply " + quote(good) + " -o " + quote(t));
    ASSERT_EQ(r.code, 0) << r.output;
    struct stat st {};
    ASSERT_EQ(::stat(t.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0600u);
    EXPECT_NE(slurp(t), "old");
    const std::string link = out_dir + "/link.png";
    fs::create_symlink("private.png", link);
    r = run(quote(cli()) + " apply " + quote(good) + " -o " + quote(link) + " --operator normalize");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(slurp(link), slurp(t));
}

// Output names up to NAME_MAX work: the temporary name is cut to fit, the extension kept
TEST_F(BadInput, LongOutputNamesWork)
{
    const std::string name = std::string(251, 'n') + ".png";  // 255 bytes
    const RunResult r = run(quote(cli()) + " apply " + quote(good) + " -o " + quote(out_dir + "/" + name));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::is_regular_file(out_dir + "/" + name));
    EXPECT_EQ(files_in(out_dir), 1u);
}

// Radiance HDR holds no alpha: an RGBA input is written as RGB, as the bloom's own error suggests .hdr
TEST_F(BadInput, HdrOutputFromRgbaInput)
{
    const std::string rgba = dir + "/rgba.exr";
    ASSERT_EQ(run("oiiotool --pattern constant:color=2,1,0.5,1 16x16 4 -d float -o " + quote(rgba)).code, 0);
    RunResult r = run(quote(cli()) + " bloom " + quote(rgba) + " -o " + quote(out_dir + "/b.hdr") + " --radius 4");
    ASSERT_EQ(r.code, 0) << r.output;
    // A constant frame blooms to itself (normalised kernel); RGBE holds 2, 1, 0.5 exactly
    const Image b = read_image(out_dir + "/b.hdr");
    EXPECT_NEAR(b.pixel(0)[0], 2.0f, 2.0f / 128);
    EXPECT_NEAR(b.pixel(100)[2], 0.5f, 2.0f / 128);
    r = run(quote(cli()) + " apply " + quote(rgba) + " -o " + quote(out_dir + "/a.hdr") + " --display linear");
    EXPECT_EQ(r.code, 0) << r.output;
}

// A 32-bit seed is a seed, not "not an integer"
TEST_F(BadInput, SeedTakesThe32BitRange)
{
    const RunResult r = run(quote(cli()) + " apply " + quote(good) + " -o " + quote(out_dir + "/o.png")
                            + " --operator night --night-noise 0.1 --seed 4000000000");
    EXPECT_EQ(r.code, 0) << r.output;
}

// 8-bit input is display-encoded: decoded from sRGB (IEC 61966-2-1) with a warning, not tone-mapped as linear
TEST_F(BadInput, EightBitInputIsDecodedWithAWarning)
{
    const std::string png = dir + "/grey.png";
    ASSERT_EQ(run("oiiotool --pattern constant:color=0.50196,0.50196,0.50196 8x8 3 -d uint8 -o " + quote(png)).code, 0);
    const RunResult r = run(quote(cli()) + " analyze " + quote(png) + " --json");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("ocio-tonemap: warning: " + png + ": 8-bit integer samples, read as sRGB-encoded and decoded to "
                            "linear [0, 1]"),
              std::string::npos)
        << r.output;
    // 128/255 decoded: ((128/255 + 0.055) / 1.055)^2.4 = 0.2158605; log-average exp(log(1e-5 + L)) = L + 1e-5
    const size_t at = r.output.find("\"log_average\": ");
    ASSERT_NE(at, std::string::npos) << r.output;
    EXPECT_NEAR(std::stod(r.output.substr(at + 15)), 0.2158605 + 1e-5, 2e-6);
}

// The contact sheet's tiles are at most 640 x 480: a large --size no longer needs a sheet of
// (looks x W) x (rows x H) floats (SIGFPE after the allocation failed at 16384x4096)
TEST_F(BadInput, DemoContactSheetIsBuiltFromThumbnails)
{
    const RunResult r = run(quote(cli()) + " demo --out " + quote(out_dir + "/demo") + " --size 1300x100");
    ASSERT_EQ(r.code, 0) << r.output;
    const Image sheet = read_image(out_dir + "/demo/contact_sheet.png");
    // scale min(640/1300, 480/100) = 0.4923: tiles 640 x 49 (lround of 49.23); 22 px label rows
    const Image tile = read_image(out_dir + "/demo/lights_bloom_none.png");
    EXPECT_EQ(tile.width, 1300);
    EXPECT_EQ(sheet.width % 640, 0);
    EXPECT_GE(sheet.width / 640, 3);
    EXPECT_EQ(sheet.height % (49 + 22), 0);
}

// SIGINT and SIGTERM during a write remove the temporary file (a child process that dies of the
// signal while its OutputFile holds a partly written temporary file)
TEST_F(BadInput, SignalsRemoveTemporaryFiles)
{
    for (int sig : { SIGINT, SIGTERM }) {
        const std::string target = out_dir + "/sig" + std::to_string(sig) + ".png";
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            OutputFile f(target);
            spit(f.temp_path(), std::string(1 << 20, 'x'));
            ::raise(sig);
            _exit(0);  // not reached
        }
        int st = 0;
        ASSERT_EQ(waitpid(pid, &st, 0), pid);
        EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == sig) << "the child did not die of signal " << sig;
        EXPECT_EQ(files_in(out_dir), 0u) << "signal " << sig << " left the temporary file";
    }
}

// After a SIGKILL the temporary file stays; the next run in that folder removes ours once the
// process is gone and the file is more than a minute old, and keeps the rest
TEST_F(BadInput, StaleTemporaryFilesOfDeadProcessesAreRemoved)
{
    // A pid that is not running: a child that has exited
    const pid_t dead = fork();
    if (dead == 0)
        _exit(0);
    ASSERT_GT(dead, 0);
    waitpid(dead, nullptr, 0);
    const std::string stale = out_dir + "/" + kTempPrefix + std::to_string(dead) + "-0-0000abcd-o.png";
    const std::string fresh = out_dir + "/" + kTempPrefix + std::to_string(dead) + "-1-0000abcd-o.png";
    const std::string alive = out_dir + "/" + kTempPrefix + std::to_string(::getpid()) + "-7-0000abcd-o.png";
    const std::string other = out_dir + "/.otm-tmpx-notours.png";
    for (const std::string& p : { stale, fresh, alive, other })
        spit(p, "partial");
    const auto old = fs::file_time_type::clock::now() - std::chrono::minutes(5);
    fs::last_write_time(stale, old);
    fs::last_write_time(alive, old);
    fs::last_write_time(other, old);
    const RunResult r = run(quote(cli()) + " apply " + quote(good) + " -o " + quote(out_dir + "/o.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_FALSE(fs::exists(stale)) << "a stale temporary file of a dead process stayed";
    EXPECT_TRUE(fs::exists(fresh)) << "a temporary file less than a minute old was removed";
    EXPECT_TRUE(fs::exists(alive)) << "a running process's temporary file was removed";
    EXPECT_TRUE(fs::exists(other));
}

// The temporary name fits NAME_MAX and keeps the extension, whatever the target's length
TEST(OutputFile, TemporaryNameFitsNameMax)
{
    const std::string d = temp_dir("output_file_names");
    for (size_t n : { 1u, 20u, 230u, 251u }) {
        const std::string target = d + "/" + std::string(n, 'a') + ".exr";
        OutputFile f(target);
        const std::string name = fs::path(f.temp_path()).filename().string();
        EXPECT_LE(name.size(), size_t(NAME_MAX)) << n;
        EXPECT_EQ(name.rfind(kTempPrefix, 0), 0u);
        EXPECT_EQ(fs::path(name).extension(), ".exr");
        EXPECT_EQ(fs::path(f.temp_path()).parent_path(), fs::path(d));
    }
}

// A transaction commits all or none; a failed rename puts the earlier targets back
TEST(OutputFile, TransactionCommitsAllOrNone)
{
    const std::string d = temp_dir("output_file_tx");
    spit(d + "/a.txt", "old a");
    {
        OutputTransaction tx;
        tx.add(d + "/a.txt").write("new a");
        OutputFile& b = tx.add(d + "/b.txt");
        b.write("new b");
        fs::create_directories(d + "/b.txt/x");  // b's rename will fail, after a's
        EXPECT_THROW(tx.commit(), Error);
    }
    EXPECT_EQ(slurp(d + "/a.txt"), "old a");
    EXPECT_FALSE(fs::is_regular_file(d + "/b.txt"));
    EXPECT_EQ(files_in(d), 1u);
    fs::remove_all(d + "/b.txt");
    {
        OutputTransaction tx;
        tx.add(d + "/a.txt").write("new a");
        tx.add(d + "/b.txt").write("new b");
        tx.commit();
    }
    EXPECT_EQ(slurp(d + "/a.txt"), "new a");
    EXPECT_EQ(slurp(d + "/b.txt"), "new b");
    EXPECT_EQ(files_in(d), 2u);
    // Never an input, never twice
    EXPECT_THROW(OutputFile(d + "/a.txt", { d + "/a.txt" }, false, "--report"), Error);
    OutputTransaction tx;
    tx.add(d + "/c.txt");
    EXPECT_THROW(tx.add(d + "/./c.txt"), Error);
}

// An EXR with 100,000 attributes (2.9 MB): OpenImageIO 2.4 would take minutes to open it; it is
// refused in one line, quickly (100,008: with the 8 that every EXR header has). One with 2,000
// keeps every attribute through apply.
TEST_F(BadInput, HundredThousandAttributesAreRefusedQuickly)
{
    auto make = [&](const std::string& path, int n) {
        Imf::Header h(16, 16);
        for (int i = 0; i < n; ++i)
            h.insert("note" + std::to_string(i), Imf::IntAttribute(i));
        std::vector<Imf::Rgba> px(16 * 16, Imf::Rgba(0.5f, 0.5f, 0.5f, 1.0f));
        Imf::RgbaOutputFile f(path.c_str(), h, Imf::WRITE_RGBA);
        f.setFrameBuffer(px.data(), 1, 16);
        f.writePixels(16);
    };
    const std::string many = dir + "/many.exr", some = dir + "/some.exr";
    make(many, 100000);
    make(some, 2000);
    const auto t0 = std::chrono::steady_clock::now();
    check({ "100,000 attributes", "apply " + quote(many) + " -o " + quote(out_dir + "/o.exr"),
            "ocio-tonemap: " + many + ": 100008 header attributes; at most 10000 are read (OpenImageIO's EXR reader takes "
            "time quadratic in their count); remove some first", many },
          out_dir);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
    const RunResult r = run(quote(cli()) + " apply " + quote(some) + " -o " + quote(out_dir + "/some.exr") + " --display linear");
    ASSERT_EQ(r.code, 0) << r.output;
    const RunResult d = run("oiiotool --info -v " + quote(out_dir + "/some.exr") + " | grep -c ' note[0-9]*:'");
    EXPECT_EQ(d.output, "2000\n");
}
