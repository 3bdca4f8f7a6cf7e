// ocio-tonemap-bench: the speed/accuracy benchmarks (docs/benchmarks.md, docs/bloom.md), a
// program of its own beside the CLI (which ships without them); scripts/bench.sh runs it.
#include "bench/bench.h"
#include "options/args.h"
#include "core/image.h"

#include <OpenColorIO/OpenColorIO.h>

#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;
using namespace otm;

namespace {

const char* kUsage = R"(usage: ocio-tonemap-bench COMMAND [options]

commands:
  bloom [--out FILE] [--quick]                 time the bloom methods side by side (docs/bloom.md)
  engines [--out F] [--csv F] [--quick]        every look through every engine and LUT method
  peers [--shared DIR] [--work DIR] [--out F]  pfstmo_reinhard02, oiiotool --ociolook and ours on the same files
  local [--work DIR] [--out F] [--quick]       local adaptation's extra time at 4K, ours and pfstmo's (docs/local.md)
  curves [--out F] [--quick]                   every global operator at 4K in process, against reinhard and memcpy
  curve-grades [--shared DIR] [--out F]        a per-image curve's grade file: its size against its error
)";

int run(int argc, char** argv)
{
    Args a(argc, argv, 1,
           { { "--out", "FILE", "Markdown output" }, { "--csv", "FILE", "engines: CSV output" },
             { "--shared", "DIR", "peers: the real HDR images" }, { "--work", "DIR", "peers: scratch folder" },
             { "--quick", "", "small frames, seconds" } },
           "ocio-tonemap-bench");
    const std::string cmd = a.positional.size() == 1 ? a.positional[0] : "";
    if (cmd == "peers") {
        // The CLI under test sits beside this program
        const fs::path cli = fs::canonical("/proc/self/exe").parent_path() / "ocio-tonemap";
        return bench_peers(cli.string(), a.str("--shared").value_or(""), a.str("--work").value_or("build/bench"),
                           a.str("--out").value_or(""), a.flag("--quick"));
    }
    if (cmd == "local")
        return bench_local(a.str("--out").value_or(""), a.str("--work").value_or("build/bench"), a.flag("--quick"));
    if (cmd == "curve-grades")
        return bench_curve_grades(a.str("--shared").value_or(""), a.str("--out").value_or(""));
    if (cmd == "curves")
        return bench_curves(a.str("--out").value_or(""), a.flag("--quick"));
    if (cmd == "bloom")
        return bench_bloom(a.str("--out").value_or(""), a.flag("--quick"));
    if (cmd == "engines")
        return bench_engines(a.str("--out").value_or(""), a.str("--csv").value_or(""), a.flag("--quick"));
    std::fputs(kUsage, stderr);
    return 2;
}

}  // namespace

int main(int argc, char** argv)
{
    try {
        return run(argc, argv);
    } catch (const Error& e) {
        std::fprintf(stderr, "ocio-tonemap-bench: %s\n", e.what());
    } catch (const OCIO_NAMESPACE::Exception& e) {
        std::fprintf(stderr, "ocio-tonemap-bench: OpenColorIO: %s\n", e.what());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ocio-tonemap-bench: %s\n", e.what());
    }
    return 1;
}
