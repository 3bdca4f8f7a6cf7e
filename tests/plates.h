// Fixture generator: EXR plates as a VFX pipeline writes them, written with OpenEXR itself
// (not through our writer): attributes, offset / negative / overscan windows, AOVs and masks,
// half / float / uint channels, every compression, multi-part, multi-view (stereo), tiled and
// mip-mapped files.
#pragma once

#include <ImfChannelList.h>
#include <ImfDeepFrameBuffer.h>
#include <ImfDeepScanLineOutputFile.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfMultiView.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfTiledOutputPart.h>
#include <ImfVecAttribute.h>
#include <Imath/half.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace otm::test::plates {

struct Channel {
    std::string name;
    Imf::PixelType type = Imf::HALF;
};

struct Part {
    std::string name;  // multi-part files: unique part name
    std::string view;  // multi-part stereo: the part's view
    std::vector<Channel> channels = { { "R" }, { "G" }, { "B" }, { "A" } };
    Imath::Box2i data{ { 0, 0 }, { 63, 47 } }, display{ { 0, 0 }, { 63, 47 } };
    Imf::Compression compression = Imf::ZIP_COMPRESSION;
    float dwa_level = 45.0f;
    int tile = 0;  // > 0: tiled with tile x tile tiles
    Imf::LevelMode levels = Imf::ONE_LEVEL;
    bool studio_attributes = false;   // timecode, fps, owner, comments, capDate, whiteLuminance, chromaticities, studio:*
    std::vector<std::string> multi_view;  // single-part stereo: the multiView attribute
};

// The value of channel `c` (by name) at pixel (x, y) of mip level `level`: color channels a
// smooth positive HDR ramp 2^-6 .. 2^6 with a few specials; pass-through channels carry NaN,
// Inf, denormals and 1e30 so that a bit-exact copy is tested on them too.
inline float color_value(const std::string& c, int x, int y, int level)
{
    const int k = c.empty() ? 0 : (c.back() == 'R' ? 0 : c.back() == 'G' ? 1 : c.back() == 'B' ? 2 : 3);
    if (c.back() == 'A')
        return 0.25f + 0.75f * float((x + y) & 7) / 7.0f;
    const double t = double((x * 7 + y * 13 + k * 5 + level * 3) % 97) / 96.0;
    return float(std::exp2(-6.0 + 12.0 * t));
}

inline float passthrough_value(const std::string& c, int x, int y)
{
    const unsigned h = unsigned(x) * 73856093u ^ unsigned(y) * 19349663u ^ unsigned(c.size()) * 83492791u;
    switch (h % 11) {
    case 0: return std::numeric_limits<float>::quiet_NaN();
    case 1: return std::numeric_limits<float>::infinity();
    case 2: return -std::numeric_limits<float>::infinity();
    case 3: return 1e-40f;  // denormal
    case 4: return 1e30f;
    default: return float(h % 1000) / 10.0f - 20.0f;
    }
}

// Colour layers (R, G, B, A, and LAYER.R ... of AOVs and views) get the color ramp
inline bool is_color(const std::string& c)
{
    const std::string last = c.substr(c.rfind('.') == std::string::npos ? 0 : c.rfind('.') + 1);
    return last == "R" || last == "G" || last == "B" || last == "A";
}

// Pixel storage for one part and level
struct Buffers {
    std::vector<std::vector<char>> planes;
    Imf::FrameBuffer fb;
};

inline void fill(Buffers& b, const Part& p, const Imath::Box2i& dw, int level)
{
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    b.planes.clear();
    b.planes.reserve(p.channels.size());
    for (const Channel& ch : p.channels) {
        const size_t sz = ch.type == Imf::HALF ? 2 : 4;
        b.planes.emplace_back(size_t(w) * h * sz);
        char* base = b.planes.back().data();
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                char* d = base + (size_t(y) * w + x) * sz;
                const bool color = is_color(ch.name);
                if (ch.type == Imf::UINT) {
                    const uint32_t v = uint32_t(x + dw.min.x) * 2654435761u ^ uint32_t(y + dw.min.y);
                    std::memcpy(d, &v, 4);
                } else {
                    const float v = color ? color_value(ch.name, x, y, level) : passthrough_value(ch.name, x, y);
                    if (ch.type == Imf::HALF) {
                        const Imath::half hv(v);
                        std::memcpy(d, &hv, 2);
                    } else {
                        std::memcpy(d, &v, 4);
                    }
                }
            }
        // OpenEXR addresses the slice by absolute pixel coordinates
        char* origin = base - (ptrdiff_t(dw.min.x) + ptrdiff_t(dw.min.y) * w) * ptrdiff_t(sz);
        b.fb.insert(ch.name, Imf::Slice(ch.type, origin, sz, sz * size_t(w)));
    }
}

inline Imf::Header header_of(const Part& p)
{
    Imf::Header h(p.display, p.data);
    h.compression() = p.compression;
    Imf::addDwaCompressionLevel(h, p.dwa_level);
    for (const Channel& c : p.channels)
        h.channels().insert(c.name, Imf::Channel(c.type));
    if (p.tile > 0)
        h.setTileDescription(Imf::TileDescription(p.tile, p.tile, p.levels));
    if (p.studio_attributes) {
        Imf::addTimeCode(h, Imf::TimeCode(10, 20, 30, 12));
        Imf::addFramesPerSecond(h, Imf::Rational(24000, 1001));
        Imf::addOwner(h, "Example Studio");
        Imf::addComments(h, "plate for the round-trip tests");
        Imf::addCapDate(h, "2026:12:01 10:00:00");
        Imf::addWhiteLuminance(h, 100.0f);
        Imf::addChromaticities(h, Imf::Chromaticities());  // Rec.709, D65
        h.insert("studio:shot", Imf::StringAttribute("sh010"));
        h.insert("studio:show", Imf::StringAttribute("example"));
        h.insert("studio:frameRange", Imf::V2iAttribute(Imath::V2i(1001, 1100)));
    }
    if (!p.multi_view.empty())
        Imf::addMultiView(h, p.multi_view);
    return h;
}

// Writes `parts` (one: a single-part file) to `path`.
inline void write(const std::string& path, const std::vector<Part>& parts)
{
    std::vector<Imf::Header> headers;
    for (const Part& p : parts) {
        Imf::Header h = header_of(p);
        if (parts.size() > 1) {
            h.setName(p.name);
            if (!p.view.empty())
                h.insert("view", Imf::StringAttribute(p.view));
        }
        h.setType(p.tile > 0 ? Imf::TILEDIMAGE : Imf::SCANLINEIMAGE);
        headers.push_back(h);
    }
    Imf::MultiPartOutputFile file(path.c_str(), headers.data(), int(headers.size()));
    for (size_t i = 0; i < parts.size(); ++i) {
        const Part& p = parts[i];
        if (p.tile == 0) {
            Imf::OutputPart out(file, int(i));
            Buffers b;
            fill(b, p, p.data, 0);
            out.setFrameBuffer(b.fb);
            out.writePixels(p.data.max.y - p.data.min.y + 1);
            continue;
        }
        Imf::TiledOutputPart out(file, int(i));
        for (int l = 0; l < out.numLevels(); ++l) {
            const Imath::Box2i dw = out.dataWindowForLevel(l, l);
            Buffers b;
            fill(b, p, dw, l);
            out.setFrameBuffer(b.fb);
            out.writeTiles(0, out.numXTiles(l) - 1, 0, out.numYTiles(l) - 1, l, l);
        }
    }
}

// The typical plate: half RGBA, DWAA, studio attributes, a data window offset (negative y)
// inside a larger display window, AOVs (half diffuse.*), a float Z, a uint id and a mask.
inline Part vfx_plate()
{
    Part p;
    p.channels = { { "R" }, { "G" }, { "B" }, { "A" }, { "Z", Imf::FLOAT }, { "diffuse.R" }, { "diffuse.G" },
                   { "diffuse.B" }, { "id", Imf::UINT }, { "mask" } };
    p.data = { { 10, -5 }, { 73, 42 } };
    p.display = { { 0, 0 }, { 99, 79 } };
    p.compression = Imf::DWAA_COMPRESSION;
    p.studio_attributes = true;
    return p;
}

// A deep scanline file of w x h pixels, one float R, G, B, A sample each
inline void write_deep(const std::string& path, int w, int h)
{
    Imf::Header hd(w, h);
    hd.compression() = Imf::ZIPS_COMPRESSION;
    hd.setType(Imf::DEEPSCANLINE);
    const char* names[4] = { "R", "G", "B", "A" };
    for (const char* n : names)
        hd.channels().insert(n, Imf::Channel(Imf::FLOAT));
    Imf::DeepScanLineOutputFile file(path.c_str(), hd);
    std::vector<unsigned> counts(size_t(w) * h, 1);
    std::vector<float> samples(size_t(w) * h, 0.5f);
    std::vector<float*> pointers(size_t(w) * h);
    for (size_t i = 0; i < pointers.size(); ++i)
        pointers[i] = &samples[i];
    Imf::DeepFrameBuffer fb;
    fb.insertSampleCountSlice(Imf::Slice(Imf::UINT, reinterpret_cast<char*>(counts.data()), 4, 4 * size_t(w)));
    for (const char* n : names)
        fb.insert(n, Imf::DeepSlice(Imf::FLOAT, reinterpret_cast<char*>(pointers.data()), sizeof(float*),
                                    sizeof(float*) * size_t(w), sizeof(float)));
    file.setFrameBuffer(fb);
    file.writePixels(h);
}

}  // namespace otm::test::plates
