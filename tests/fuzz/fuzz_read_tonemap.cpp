// libFuzzer target: read an image file and tone-map it (every operator), then bloom a small one.
// The first byte picks the file extension, so every reader is reached; the rest is the file.
// Any crash, sanitizer report or exception other than otm::Error is a finding.
#include "io/image_io.h"
#include "io/preflight.h"
#include "core/image.h"
#include "engine/calibration.h"
#include "engine/tonemap.h"
#include "filters/bloom.h"
#include "operators/registry.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    if (size < 1)
        return 0;
    // A crafted header may declare any size: the preflight refuses what would not fit 1 GiB
    // (under libFuzzer's -rss_limit_mb), as --max-memory 1G would
    otm::set_max_memory(uint64_t(1) << 30);
    static const char* exts[] = { ".exr", ".hdr", ".pfm", ".tif", ".png" };
    const std::string path = "/tmp/otm-fuzz-" + std::to_string(getpid()) + exts[data[0] % 5];
    {
        std::ofstream f(path, std::ios::binary);
        f.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
    }
    try {
        otm::Image img = otm::read_image(path);
        if (img.pixel_count() > (1u << 20))  // keep each run fast
            return 0;
        for (const auto& op : otm::operators()) {
            otm::Params p;
            p.op = op->name();
            otm::tonemap_image(img, p, otm::Display::SRGB, otm::resolve_calibration(img, std::nullopt), 1);
        }
        if (img.pixel_count() <= 4096) {
            for (otm::BloomMethod m : { otm::BloomMethod::FFT, otm::BloomMethod::Fast }) {
                otm::BloomOptions b;
                b.radius = 4;
                b.method = m;
                b.nthreads = 1;
                otm::Image out;
                otm::bloom(out, img, b);
            }
        }
    } catch (const otm::Error&) {
    }
    return 0;
}
