// Bad input: a catalogue of cases, each giving a one-line error that names the file or
// parameter, a non-zero exit code, no output file left behind, and an unchanged input.
#include "helpers.h"

#include <OpenColorIO/OpenColorIO.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <sys/mount.h>

using namespace otm;
using namespace otm::test;
namespace fs = std::filesystem;
namespace OCIO = OCIO_NAMESPACE;

namespace {

std::string slurp(const std::string& p)
{
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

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

struct Case {
    std::string name;
    std::string args;     // after the binary
    std::string message;  // must appear in the one line
    std::string input;    // file that must stay unchanged ("" for none)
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
    }
    std::string dir, out_dir, good;
};

void check(const Case& c, const std::string& out_dir)
{
    const std::string before = c.input.empty() ? "" : slurp(c.input);
    const size_t files_before = files_in(out_dir);
    const RunResult r = run(quote(cli()) + " " + c.args);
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
        { "unknown operator", "apply " + in + o + " --operator drago", "--operator: unknown operator 'drago'", good },
        { "key <= 0", "apply " + in + o + " --key -0.5", "--key: -0.5 is out of range; expected 0 < key <= 1, or auto", good },
        { "negative white", "apply " + in + o + " --white -4", "--white: -4 is out of range; expected white > 0", good },
        { "gamma <= 0", "apply " + in + o + " --gamma 0", "--gamma: 0 is out of range; expected 1 <= gamma <= 3", good },
        { "radius < 0", "bloom " + in + " -o " + quote(out_dir + "/b.exr") + " --radius -3",
          "--radius: -3 is out of range; expected 0 <= radius <= 4096 pixels", good },
        { "NaN as a number", "apply " + in + o + " --delta nan", "--delta: nan is out of range; expected 0 < delta <= 1", good },
        { "not a number", "apply " + in + o + " --ld-max lots", "--ld-max: 'lots' is not a number", good },
        { "missing output directory", "apply " + in + " -o " + quote(dir + "/no/such/dir/o.png"), "does not exist", good },
        { "read-only output directory", "apply " + in + " -o /proc/otm-out.png", "/proc/otm-out.png: cannot write", good },
        { "output equals input", "apply " + in + " -o " + in + " --display linear", "output is the same file as the input; pass --force", good },
        { "unknown option", "apply " + in + o + " --keyy 0.2", "--keyy: unknown option", good },
        { "missing value", "apply " + in + o + " --key", "--key: missing value", good },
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
    };
    // A file whose only channel is a depth: write it with the CLI's own reader in mind
    {
        std::string cmd = "oiiotool --pattern constant:color=1 8x8 1 --chnames Z -o " + quote(dir + "/zdepth.exr");
        ASSERT_EQ(run(cmd).code, 0);
    }
    EXPECT_GE(cases.size(), 20u);
    for (const Case& c : cases)
        check(c, out_dir);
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
