#include "core/image.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace otm {

void advise_huge_pages(void* p, size_t bytes) noexcept
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, bytes, MADV_HUGEPAGE);  // advice only: ignored where THP is off
#else
    (void)p, (void)bytes;
#endif
}

Image Image::make_for_overwrite(int w, int h)
{
    Image img;
    img.width = w;
    img.height = h;
    img.rgba.resize(size_t(w) * size_t(h) * 4);
    return img;
}

Image Image::make(int w, int h)
{
    Image img;
    img.width = w;
    img.height = h;
    img.rgba.assign(size_t(w) * size_t(h) * 4, 0.0f);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        img.rgba[i * 4 + 3] = 1.0f;
    return img;
}

void convert_primaries(Image& img, const Chromaticities& dst)
{
    if (img.chromaticities.approx_equal(dst, 1e-5))
        return;
    const Mat3 m = rgb_to_rgb(img.chromaticities, dst);
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        float* p = img.pixel(i);
        const Vec3 v = apply(m, { p[0], p[1], p[2] });
        p[0] = float(v[0]), p[1] = float(v[1]), p[2] = float(v[2]);
    }
    img.chromaticities = dst;
}

void copy_description(const Image& src, Image& dst)
{
    dst.has_alpha = src.has_alpha;
    dst.chromaticities = src.chromaticities;
    dst.chromaticities_from_file = src.chromaticities_from_file;
    dst.white_luminance = src.white_luminance;
    dst.source_format = src.source_format;
    dst.luminance_only = src.luminance_only;
    dst.file = src.file;
}

}  // namespace otm
