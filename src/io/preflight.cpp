#include "io/preflight.h"

#include <OpenImageIO/strutil.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace otm {

// Peak resident memory per pixel beyond the file's own samples, measured with /usr/bin/time -v on
// 4096 x 4096 float RGB EXRs (12 B/px in the file): apply 36 B/px in all, apply --operator auto,
// bloom --radius 32 (fft and fast) and apply --bloom-radius 97 B/px, the worst, rounded up. It holds
// the RGBA float image (16 B), the output image (16 B), the statistics' luminance and percentile
// copies, auto's measuring copies and the bloom's double planes.
const uint64_t kWorkingBytesPerPixel = 96;

std::string file_extension(const std::string& path) { return OIIO::Strutil::lower(fs::path(path).extension().string()); }

namespace {

std::atomic<uint64_t> g_max_memory{ 0 };  // 0: the default

// The three whitespace-separated header tokens after "PF"/"Pf", and where the samples start
bool parse_pfm_header(const std::string& h, std::string tok[3], size_t& data_at)
{
    size_t i = 2;
    for (int t = 0; t < 3; ++t) {
        while (i < h.size() && std::isspace(static_cast<unsigned char>(h[i])))
            ++i;
        const size_t s = i;
        while (i < h.size() && !std::isspace(static_cast<unsigned char>(h[i])))
            ++i;
        if (s == i || i >= h.size())
            return false;
        tok[t] = h.substr(s, i - s);
    }
    data_at = i + 1;  // one whitespace character ends the header
    return true;
}

void check_pfm(const std::string& path, const std::string& head, uint64_t file_size)
{
    std::string tok[3];
    size_t data_at = 0;
    if (!parse_pfm_header(head, tok, data_at))
        throw Error(path + ": PFM header is incomplete; expected 'PF' or 'Pf', width, height and scale");
    char* end = nullptr;
    const long w = std::strtol(tok[0].c_str(), &end, 10);
    const bool w_ok = *end == 0;
    const long h = std::strtol(tok[1].c_str(), &end, 10);
    if (!w_ok || *end != 0 || w < 1 || h < 1 || w > (1L << 30) || h > (1L << 30))
        throw Error(path + ": PFM size '" + tok[0] + " " + tok[1] + "' is not valid; expected two positive integers");
    const double scale = std::strtod(tok[2].c_str(), &end);
    if (*end != 0 || !std::isfinite(scale) || scale == 0.0)
        throw Error(path + ": PFM scale '" + tok[2]
                    + "' is not valid; expected a finite non-zero number (negative: little-endian, positive: big-endian)");
    const uint64_t channels = head[1] == 'F' ? 3 : 1;
    const uint64_t need = uint64_t(w) * uint64_t(h) * channels * 4;
    if (file_size < data_at || file_size - data_at < need)
        throw Error(path + ": PFM file is truncated: its header declares " + std::to_string(w) + " x "
                    + std::to_string(h) + " x " + std::to_string(channels) + " floats (" + std::to_string(need)
                    + " bytes), the file holds " + std::to_string(file_size > data_at ? file_size - data_at : 0));
}

// A classic TIFF's first IFD: every strip or tile (offset + byte count) must lie inside the
// file; libtiff through OIIO reads missing strips of a truncated file as zeros without an error
void check_tiff(const std::string& path, uint64_t file_size)
{
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return;
    auto rd = [&](uint64_t at, void* dst, size_t n) { return ::pread(fd, dst, n, off_t(at)) == ssize_t(n); };
    unsigned char h[8];
    if (!rd(0, h, 8)) {
        ::close(fd);
        return;
    }
    const bool le = h[0] == 'I';
    auto u16 = [&](const unsigned char* b) { return le ? uint32_t(b[0] | b[1] << 8) : uint32_t(b[0] << 8 | b[1]); };
    auto u32 = [&](const unsigned char* b) {
        return le ? uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24
                  : uint32_t(b[3]) | uint32_t(b[2]) << 8 | uint32_t(b[1]) << 16 | uint32_t(b[0]) << 24;
    };
    if (u16(h + 2) != 42) {  // BigTIFF (43): not checked
        ::close(fd);
        return;
    }
    const uint64_t ifd = u32(h + 4);
    unsigned char nb[2];
    if (!rd(ifd, nb, 2)) {
        ::close(fd);
        return;
    }
    const uint32_t n = std::min<uint32_t>(u16(nb), 4096);
    std::vector<unsigned char> e(size_t(n) * 12);
    if (!rd(ifd + 2, e.data(), e.size())) {
        ::close(fd);
        return;
    }
    // The values of tag `tag` (SHORT or LONG), inline or at their offset
    auto values = [&](uint32_t tag) {
        std::vector<uint64_t> v;
        for (uint32_t i = 0; i < n; ++i) {
            const unsigned char* x = &e[size_t(i) * 12];
            if (u16(x) != tag)
                continue;
            const uint32_t type = u16(x + 2), count = std::min<uint32_t>(u32(x + 4), 1u << 24);
            const size_t sz = type == 3 ? 2 : type == 4 ? 4 : 0;
            if (!sz)
                return v;
            std::vector<unsigned char> b(sz * count);
            if (sz * count <= 4)
                std::memcpy(b.data(), x + 8, b.size());
            else if (!rd(u32(x + 8), b.data(), b.size()))
                return v;
            for (uint32_t k = 0; k < count; ++k)
                v.push_back(sz == 2 ? u16(&b[k * 2]) : u32(&b[k * 4]));
        }
        return v;
    };
    for (const auto& [off_tag, len_tag] : { std::pair<uint32_t, uint32_t>{ 273, 279 }, { 324, 325 } }) {
        const std::vector<uint64_t> off = values(off_tag), len = values(len_tag);
        for (size_t i = 0; i < std::min(off.size(), len.size()); ++i)
            if (off[i] + len[i] > file_size) {
                ::close(fd);
                throw Error(path + ": TIFF file is truncated: " + std::string(off_tag == 273 ? "strip " : "tile ")
                            + std::to_string(i) + " of " + std::to_string(off.size()) + " ends at byte "
                            + std::to_string(off[i] + len[i]) + ", the file has " + std::to_string(file_size));
            }
    }
    ::close(fd);
}

// PNG: the chunks (length, type, data, CRC) must reach IEND inside the file; libpng reports a
// cut IDAT on stderr by itself, a second line
void check_png(const std::string& path, uint64_t file_size)
{
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return;
    uint64_t at = 8;
    std::string last = "signature";
    while (true) {
        unsigned char c[8];
        if (::pread(fd, c, 8, off_t(at)) != 8)
            break;
        const uint64_t len = uint64_t(c[0]) << 24 | uint64_t(c[1]) << 16 | uint64_t(c[2]) << 8 | c[3];
        last.assign(reinterpret_cast<char*>(c + 4), 4);
        if (at + 12 + len > file_size)
            break;
        at += 12 + len;
        if (last == "IEND") {
            ::close(fd);
            return;
        }
    }
    ::close(fd);
    for (char& ch : last)
        if (!std::isalnum(static_cast<unsigned char>(ch)))
            ch = '?';
    throw Error(path + ": PNG file is truncated: it ends in its " + last + " chunk, before IEND (the file has "
                + std::to_string(file_size) + " bytes)");
}

// JPEG: an end-of-image marker (FF D9) must follow the first start-of-scan (FF DA); libjpeg
// fills a cut scan with grey and only warns
void check_jpeg(const std::string& path, uint64_t file_size)
{
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return;
    std::vector<unsigned char> buf(1 << 20);
    bool scan = false, ff = false;
    for (uint64_t at = 0; at < file_size;) {
        const ssize_t n = ::pread(fd, buf.data(), buf.size(), off_t(at));
        if (n <= 0)
            break;
        for (ssize_t i = 0; i < n; ++i) {
            const unsigned char b = buf[size_t(i)];
            if (ff && b == 0xDA)
                scan = true;
            if (ff && b == 0xD9 && scan) {
                ::close(fd);
                return;
            }
            ff = b == 0xFF;
        }
        at += uint64_t(n);
    }
    ::close(fd);
    throw Error(path + ": JPEG file is truncated: no end-of-image marker after its " + (scan ? "scan" : "header")
                + " (the file has " + std::to_string(file_size) + " bytes)");
}

}  // namespace

std::string format_from_magic(const unsigned char* d, size_t n)
{
    auto is = [&](const char* m, size_t len, size_t at = 0) { return n >= at + len && std::memcmp(d + at, m, len) == 0; };
    if (is("\x76\x2f\x31\x01", 4))
        return "openexr";
    if (is("\x89PNG", 4))
        return "png";
    if (is("\xff\xd8\xff", 3))
        return "jpeg";
    if (is("II*\0", 4) || is("MM\0*", 4) || is("II+\0", 4) || is("MM\0+", 4))
        return "tiff";
    if (is("#?", 2))
        return "hdr";
    if (n >= 3 && d[0] == 'P' && (d[1] == 'F' || d[1] == 'f' || (d[1] >= '1' && d[1] <= '6')) && std::isspace(d[2]))
        return "pnm";  // OIIO's pnm reader reads PFM too
    if (is("BM", 2))
        return "bmp";
    if (is("SDPX", 4) || is("XPDS", 4))
        return "dpx";
    if (is("GIF8", 4))
        return "gif";
    if (is("\x80\x2a\x5f\xd7", 4))
        return "cineon";
    if (is("RIFF", 4) && is("WEBP", 4, 8))
        return "webp";
    if (is("8BPS", 4))
        return "psd";
    if (is("\x01\xda", 2))
        return "sgi";
    return "";
}

uint64_t estimate_working_bytes(uint64_t width, uint64_t height, uint64_t file_bytes_per_pixel)
{
    const long double px = (long double)width * (long double)height;
    const long double b = px * (long double)(file_bytes_per_pixel + kWorkingBytesPerPixel);
    return b > 1.8e19L ? UINT64_MAX : uint64_t(b);
}

uint64_t physical_memory()
{
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    return pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : (uint64_t(8) << 30);
}

uint64_t max_memory()
{
    const uint64_t m = g_max_memory.load();
    return m ? m : physical_memory();
}

void set_max_memory(uint64_t bytes) { g_max_memory.store(bytes); }

std::optional<uint64_t> parse_memory_size(const std::string& s)
{
    if (s.empty())
        return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || !std::isfinite(v) || v <= 0 || errno == ERANGE)
        return std::nullopt;
    std::string suffix = OIIO::Strutil::lower(end);
    if (!suffix.empty() && suffix.back() == 'b')
        suffix.pop_back();  // "16GB" as "16G"
    double mult = 1;
    if (suffix == "k")
        mult = 1024.0;
    else if (suffix == "m")
        mult = 1024.0 * 1024;
    else if (suffix == "g")
        mult = 1024.0 * 1024 * 1024;
    else if (suffix == "t")
        mult = 1024.0 * 1024 * 1024 * 1024;
    else if (!suffix.empty())
        return std::nullopt;
    const double b = v * mult;
    if (b < 1 || b > 1.8e19)
        return std::nullopt;
    return uint64_t(b);
}

std::string format_bytes(uint64_t b)
{
    const char* units[] = { "bytes", "KB", "MB", "GB", "TB", "PB", "EB" };
    double v = double(b);
    int u = 0;
    while (v >= 1024 && u < 6)
        v /= 1024, ++u;
    char s[32];
    if (u == 0)
        std::snprintf(s, sizeof s, "%llu bytes", (unsigned long long)b);
    else
        std::snprintf(s, sizeof s, "%.1f %s", v, units[u]);
    return s;
}

std::string format_size_option(uint64_t b)
{
    const double g = std::ceil(double(b) / (1024.0 * 1024 * 1024));
    char s[32];
    std::snprintf(s, sizeof s, "%.0fG", std::max(1.0, g));
    return s;
}

// OpenImageIO 2.4's EXR reader adds each header attribute after a linear search of those before
// it: time quadratic in their count (100,000 attributes, a 1.9 MB file: minutes). They are
// counted here from the file's bytes, before any decoder opens it: every header (parts of a
// multi-part file), each attribute a name, a type name, a 4-byte size and its value.
void check_exr_attributes(const std::string& path)
{
    std::ifstream f(path, std::ios::binary);
    char magic_version[8];
    if (!f.read(magic_version, 8))
        return;  // the decoder words a truncated file
    const bool multipart = (static_cast<unsigned char>(magic_version[5]) & 0x10) != 0;  // version bit 12
    // A null-terminated name of at most 255 characters, and a little-endian 32-bit size
    auto read_name = [&](std::string& out) {
        out.clear();
        for (char c; f.get(c);) {
            if (c == '\0')
                return true;
            if (out.size() >= 255)
                return false;
            out += c;
        }
        return false;
    };
    auto read_size = [&](uint32_t& v) {
        unsigned char b[4];
        if (!f.read(reinterpret_cast<char*>(b), 4))
            return false;
        v = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
        return true;
    };
    // Every attribute of every header, its value skipped; a malformed header ends the count
    // (the decoder words it), and the count so far still decides
    size_t count = 0;
    std::string name, type;
    for (;;) {
        if (!read_name(name))
            break;
        if (name.empty()) {
            // The end of a header: the only one, or a part's, where an empty header ends the list
            if (!multipart || f.peek() == 0 || f.peek() == std::char_traits<char>::eof())
                break;
            continue;
        }
        uint32_t size = 0;
        if (!read_name(type) || !read_size(size))
            break;
        ++count;
        f.seekg(size, std::ios::cur);
    }
    if (count > kMaxExrAttributes)
        throw Error(path + ": " + std::to_string(count) + " header attributes; at most "
                    + std::to_string(kMaxExrAttributes)
                    + " are read (OpenImageIO's EXR reader takes time quadratic in their count); remove some first");
}

InputInfo preflight_input(const std::string& path, bool check_memory)
{
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        if (errno == ENOENT || errno == ENOTDIR)
            throw Error(path + ": no such file");
        throw Error(path + ": cannot open for reading (" + std::strerror(errno) + ")");
    }
    if (S_ISDIR(st.st_mode))
        throw Error(path + ": is a directory, expected an image file");
    if (S_ISFIFO(st.st_mode))
        throw Error(path + ": is a FIFO (named pipe), not a regular file; save the stream to a file and read that");
    if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode))
        throw Error(path + ": is a device, not a regular file; expected an image file");
    if (S_ISSOCK(st.st_mode) || !S_ISREG(st.st_mode))
        throw Error(path + ": is not a regular file; expected an image file");
    if (st.st_size == 0)
        throw Error(path + ": file is empty");
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        throw Error(path + ": cannot open for reading (" + std::strerror(errno) + ")");
    unsigned char head[512];
    ssize_t n = ::read(fd, head, sizeof head);
    ::close(fd);
    if (n < 0)
        throw Error(path + ": cannot read (" + std::strerror(errno) + ")");
    InputInfo info;
    info.format = format_from_magic(head, size_t(n));
    if (info.format == "pnm" && (head[1] == 'F' || head[1] == 'f'))
        check_pfm(path, std::string(reinterpret_cast<char*>(head), size_t(n)), uint64_t(st.st_size));
    if (info.format == "tiff")
        check_tiff(path, uint64_t(st.st_size));
    if (info.format == "png")
        check_png(path, uint64_t(st.st_size));
    if (info.format == "jpeg")
        check_jpeg(path, uint64_t(st.st_size));
    if (info.format == "openexr")
        check_exr_attributes(path);

    // The header, by the decoder the magic number names (the extension's otherwise)
    std::unique_ptr<OIIO::ImageInput> in = info.format.empty() ? OIIO::ImageInput::create(path)
                                                               : OIIO::ImageInput::create(info.format);
    OIIO::ImageSpec spec;
    if (!in || !in->open(path, spec)) {
        (void)OIIO::geterror();  // read_image words the decoder's own error
        if (in)
            (void)in->geterror();
        return info;
    }
    if (spec.deep)
        throw Error(path + ": deep image (several samples per pixel) is not supported; flatten it first, e.g. oiiotool "
                    + path + " --flatten -o flat.exr");
    info.width = spec.width;
    info.height = spec.height;
    info.channels = spec.nchannels;
    size_t widest = spec.format.size();
    for (const OIIO::TypeDesc& t : spec.channelformats)
        widest = std::max(widest, t.size());
    info.sample_bytes = int(widest);
    const OIIO::TypeDesc::BASETYPE bt = OIIO::TypeDesc::BASETYPE(spec.format.basetype);
    info.integer_samples = spec.channelformats.empty()
                           && (bt == OIIO::TypeDesc::UINT8 || bt == OIIO::TypeDesc::UINT16 || bt == OIIO::TypeDesc::INT8
                               || bt == OIIO::TypeDesc::INT16);
    info.bits = info.integer_samples ? spec.get_int_attribute("oiio:BitsPerSample", int(spec.format.size() * 8)) : 0;
    info.color_space = spec.get_string_attribute("oiio:ColorSpace");
    in->close();
    if (spec.width <= 0 || spec.height <= 0)
        return info;  // read_image refuses the size
    // Tiled readers convert the whole image to float; scanline readers keep the file's type
    const uint64_t file_bpp = uint64_t(spec.nchannels) * (spec.tile_width ? 4 : widest);
    info.working_bytes = estimate_working_bytes(uint64_t(spec.width), uint64_t(spec.height), file_bpp);
    if (check_memory && info.working_bytes > max_memory())
        throw Error(memory_limit_error(path, info));
    return info;
}

std::string memory_limit_error(const std::string& path, const InputInfo& info)
{
    return path + ": " + std::to_string(info.width) + " x " + std::to_string(info.height) + " pixels need about "
           + format_bytes(info.working_bytes) + " of working memory, above the limit of " + format_bytes(max_memory())
           + "; pass --max-memory " + format_size_option(info.working_bytes)
           + " to allow it (default: this machine's memory)";
}

std::string depth_problem(const std::string& path, PixelDepth d)
{
    if (d == PixelDepth::Auto)
        return "";
    const std::string e = file_extension(path);
    struct Row {
        const char* name;
        std::vector<const char*> exts;
        std::vector<PixelDepth> depths;
        const char* expected;
    };
    using P = PixelDepth;
    static const Row rows[] = {
        { "PNG", { ".png" }, { P::UInt8, P::UInt16 }, "8 or 16" },
        { "JPEG", { ".jpg", ".jpeg" }, { P::UInt8 }, "8" },
        { "BMP", { ".bmp" }, { P::UInt8 }, "8" },
        { "Targa", { ".tga" }, { P::UInt8 }, "8" },
        { "PPM", { ".ppm", ".pnm", ".pgm" }, { P::UInt8, P::UInt16 }, "8 or 16" },
        { "OpenEXR", { ".exr" }, { P::Half, P::Float }, "half or float" },
        { "Radiance HDR", { ".hdr" }, { P::Float }, "float (RGBE, 8-bit mantissas with a shared exponent)" },
        { "PFM", { ".pfm" }, { P::Float }, "float" },
    };
    const char* dn = d == P::UInt8 ? "8" : d == P::UInt16 ? "16" : d == P::Half ? "half" : "float";
    for (const Row& r : rows)
        for (const char* x : r.exts)
            if (e == x) {
                if (std::find(r.depths.begin(), r.depths.end(), d) != r.depths.end())
                    return "";
                return std::string("--depth: ") + dn + " is not available for " + r.name + " (" + e + "); expected "
                       + r.expected;
            }
    return "";
}

bool format_holds_alpha(const std::string& path)
{
    const std::string e = file_extension(path);
    return !(e == ".hdr" || e == ".jpg" || e == ".jpeg" || e == ".pfm" || e == ".ppm" || e == ".pnm" || e == ".pgm");
}

}  // namespace otm
