// Read-side preflight: what read_image checks before it lets a decoder near a file, and the
// output format table. Internal (namespace otm).
#pragma once

#include "io/image_io.h"

#include <cstdint>
#include <optional>
#include <string>

namespace otm {

// The most header attributes an EXR may have (all parts together): OpenImageIO 2.4 reads them in
// time quadratic in their count (10,000: well under a second; 100,000: minutes). Studio files
// have tens to hundreds.
constexpr size_t kMaxExrAttributes = 10000;

struct InputInfo {
    std::string format;       // OIIO's format name from the file's magic number ("openexr", "png"...); "" unknown
    int width = 0, height = 0, channels = 0;
    int sample_bytes = 0;     // of the file's sample type (the widest, per channel types)
    bool integer_samples = false;  // uint8/uint16...: display-encoded integers
    int bits = 0;             // of an integer sample type
    std::string color_space;  // OIIO's oiio:ColorSpace, where the file names one
    uint64_t working_bytes = 0;  // the estimate checked against max_memory()
};

// Refuses, with a one-line otm::Error naming `path`: a missing, empty or unreadable file; a
// directory, FIFO, device or socket (before any decoder probes it: /dev/zero never ends); a PFM
// whose scale is 0 or not a number, or that is shorter than its header declares; a deep EXR; an
// image whose working memory (estimate_working_bytes) exceeds max_memory(), unless
// !check_memory (callers that then read it in bands, io/bands.h). Returns what the header says
// (format from the magic number, not the extension).
InputInfo preflight_input(const std::string& path, bool check_memory = true);
// read_image (io/image_io.h) less its preflight_input(path), for a caller that has just
// run it (with check_memory) and uses what it returned: the file's header is probed once.
Image read_preflighted_image(const std::string& path, const ReadOptions& options = {});
// "PATH: W x H pixels need about N of working memory, above the limit of M; pass --max-memory
// SIZE to allow it (default: this machine's memory)"
std::string memory_limit_error(const std::string& path, const InputInfo& info);

// OIIO's format name for the first bytes of a file, or "" (Targa and others have no magic).
std::string format_from_magic(const unsigned char* data, size_t size);

// Working memory of reading and tone-mapping a width x height image whose file samples take
// `file_bytes_per_pixel`: the file's samples, the RGBA float image, the pipeline's output and
// statistics, the encoder's copy (kWorkingBytesPerPixel, measured; see preflight.cpp).
uint64_t estimate_working_bytes(uint64_t width, uint64_t height, uint64_t file_bytes_per_pixel);
extern const uint64_t kWorkingBytesPerPixel;

// The limit (--max-memory); default: the machine's physical memory.
uint64_t max_memory();
void set_max_memory(uint64_t bytes);
uint64_t physical_memory();
// "16G", "512M", "1.5T", "1000000": bytes (K, M, G, T are powers of 1024). nullopt when not a size.
std::optional<uint64_t> parse_memory_size(const std::string& s);
// "21.6 GB" style (powers of 1024 with one decimal); "23G" style for the option's value
std::string format_bytes(uint64_t bytes);
std::string format_size_option(uint64_t bytes);

// Whether an output format holds a sample type; an error text ("" when it does), e.g.
// "--depth: half is not available for PNG (.png); expected 8 or 16"
std::string depth_problem(const std::string& path, PixelDepth depth);
// Whether an output format stores an alpha channel (Radiance HDR, JPEG, PFM, PPM do not)
bool format_holds_alpha(const std::string& path);

// A file name's extension in lower case, with its dot (".exr"; "" for none): what the format
// tables of the image layer key on
std::string file_extension(const std::string& path);

}  // namespace otm
