// In-memory scene-linear image (file I/O: io/image_io.h).
//
// Pixels are interleaved float RGBA (alpha 1 when the file has none), in the primaries given
// by `chromaticities`. Luminance-only files (Y, or a single R, G or B channel) are expanded to
// R = G = B = Y, which has luminance Y in any primaries because the weights sum to 1.
#pragma once

#include "core/color.h"
#include "util/error.h"

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace otm {

// madvise(MADV_HUGEPAGE) on Linux, nothing elsewhere (image.cpp)
void advise_huge_pages(void* p, size_t bytes) noexcept;

// The allocator of pixel buffers (and of the bloom FFT's spectrum). Two differences from
// std::allocator:
//   - resize() leaves new elements default-initialised (for float: uninitialised) instead of
//     zeroing them: a 4K RGBA float frame is 127 MiB, and zeroing it on one thread before a
//     reader or the engine overwrites every value costs as much as the tone mapping. Copies,
//     assign(n, v) and every other constructor still initialise.
//   - blocks of 4 MiB and more sit on 2 MiB-aligned memory advised for transparent huge pages
//     (Linux): the streaming passes then take far fewer TLB misses and page faults, and the
//     hardware prefetcher is not stopped at every 4 KiB page boundary.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
    static constexpr size_t kHuge = size_t(2) << 20, kHugeFrom = size_t(4) << 20;
    T* allocate(size_t n)
    {
        const size_t bytes = n * sizeof(T);
        if (bytes < kHugeFrom)
            return std::allocator<T>::allocate(n);
        const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;  // aligned_alloc wants a multiple
        void* p = std::aligned_alloc(kHuge, rounded);
        if (!p)
            throw std::bad_alloc();
        advise_huge_pages(p, rounded);
        return static_cast<T*>(p);
    }
    void deallocate(T* p, size_t n) noexcept
    {
        if (n * sizeof(T) < kHugeFrom)
            std::allocator<T>::deallocate(p, n);
        else
            std::free(p);
    }
    template <class U>
    void construct(U* p) noexcept
    {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... A>
    void construct(U* p, A&&... a)
    {
        ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
};
using PixelBuffer = std::vector<float, DefaultInitAllocator<float>>;

// What a reader kept of an image's file beyond the colour pixels, opaque to the layers below
// the io layer: io/image_io.cpp defines it (FileLayout: the header's attributes, windows and
// layout, the channels that pass through, the other parts); core only carries and copies it.
struct FileAttachment {
    virtual ~FileAttachment() = default;
};

struct Image {
    int width = 0;  // of the data window (the pixels held); its origin and the display window are in `file`
    int height = 0;
    bool has_alpha = false;
    PixelBuffer rgba;  // width * height * 4
    Chromaticities chromaticities = rec709_chromaticities();
    bool chromaticities_from_file = false;
    // OpenEXR `whiteLuminance`: cd/m^2 of RGB (1,1,1). Radiance files get 179 (see engine/calibration.h).
    std::optional<double> white_luminance;
    std::string source_format;  // "openexr", "hdr", ...
    bool luminance_only = false;
    // Set by read_image; write_image restores the file's metadata, windows, extra channels and
    // parts from it. Operations that keep the pixel grid keep it.
    std::shared_ptr<const FileAttachment> file;

    size_t pixel_count() const { return size_t(width) * size_t(height); }
    float* pixel(size_t i) { return &rgba[i * 4]; }
    const float* pixel(size_t i) const { return &rgba[i * 4]; }
    static Image make(int w, int h);  // black, alpha 1
    // Pixels left uninitialised, for producers that write every value of rgba
    static Image make_for_overwrite(int w, int h);
};

// Sets everything of `dst` but its size and pixels from `src`: alpha, primaries, white
// luminance, source format, luminance-only, the file's layout
void copy_description(const Image& src, Image& dst);

// The pixels re-expressed in the primaries `dst` (rgb_to_rgb, core/color.h, applied in
// double and rounded to float); nothing when they are already in them (within 1e-5 in xy)
void convert_primaries(Image& img, const Chromaticities& dst);

}  // namespace otm
