// Image file I/O (OpenImageIO, OpenEXR): the io layer (otm_io). Nothing below it reads files.
//
// What a file carries beyond the colour pixels survives a read and a write (an `Image`'s
// `file`): every attribute of the part (timecode, framesPerSecond, owner, comments, studio
// strings, ...), the data and display windows (offset, negative and overscan origins included),
// the channels that are not the colour layer (Z, AOVs, masks: bit for bit, in their own type),
// the other parts of a multi-part file, the tile size, and the pixel type and compression of the
// colour channels. Attributes the process makes false are updated or removed: see WriteOptions.
#pragma once

#include "core/image.h"
#include "util/names.h"

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace otm {

// Which pixels of a file are the image to process. A file whose choice is ambiguous (several
// parts with colour channels, several views) is refused with an error that names the parts or
// views and the option that picks one; the rest of the file then passes through untouched.
struct ReadOptions {
    std::string part;   // a part (subimage) by name or index; "" = the only part with colour channels
    std::string view;   // a view of a multi-view (stereo) file, e.g. "left"; "" = the only view
    std::string layer;  // colour layer: channels LAYER.R, LAYER.G, LAYER.B[, LAYER.A]; "" = R, G, B[, A]
    // The colour as the file stores it where its alpha is unassociated (PNG, TIFF): OpenImageIO
    // otherwise multiplies it by alpha on reading (oiio:UnassociatedAlpha)
    bool unassociated_alpha = false;
    // The colour part's pixels read so far, a fraction in [0, 1] (for a progress report)
    std::function<void(double)> progress;
};

// Reads one part of EXR (scanline, tiled, multi-part, multi-view, luminance/chroma), Radiance
// .hdr, PFM, TIFF and anything else OpenImageIO reads. Of a mip-mapped file, level 0. Deep
// files are refused. Throws otm::Error whose message names the file.
Image read_image(const std::string& path, const ReadOptions& options = {});

// What `analyze` reports of a file's layout (from an Image that read_image returned).
struct FileInfo {
    int part = 0, parts = 1;
    std::string part_name, view;              // "" where the file has none
    std::vector<std::string> color_channels;  // as named in the file, e.g. {"R","G","B","A"}
    std::vector<std::string> passthrough_channels;
    int data_x = 0, data_y = 0, data_width = 0, data_height = 0;
    int display_x = 0, display_y = 0, display_width = 0, display_height = 0;
    std::string pixel_type;     // of the colour channels: "half", "float", "uint8", ...
    std::string compression;    // as OpenImageIO names it, e.g. "dwaa:45"; "" where none applies
    int tile_width = 0, tile_height = 0;  // 0: scanline
    int mip_levels = 1;
    size_t attribute_count = 0;
    std::vector<std::string> notes;  // one line each: what the read left out (mip levels), what passes through
};
std::optional<FileInfo> file_info(const Image& img);

enum class PixelDepth { Auto, UInt8, UInt16, Half, Float };
const Names<PixelDepth>& depth_names();  // 8, 16, half, float (--depth; Auto is the default, unnamed)

using AttributeValue = std::variant<std::string, double>;

struct WriteOptions {
    // Auto: for EXR the input's colour pixel type (half in, half out; float for other inputs),
    // 8 bit for PNG/JPEG/BMP/TGA, 16 for TIFF, float otherwise
    PixelDepth depth = PixelDepth::Auto;
    // The format's compression, from parse_compression ("zip", "piz", "dwaa:45", "none", ...):
    // "" gives the default: for EXR the input's, else zip; for TIFF zip; for PNG zip at
    // kPngZipLevel; for JPEG OpenImageIO's quality
    std::string compression;
    bool write_alpha = true;
    bool force = false;                   // allow OUT == IN
    // The input's attributes are carried over (see rewritten_attributes); these replace theirs
    std::optional<Chromaticities> chromaticities;  // EXR only
    std::optional<double> white_luminance;          // EXR only
    std::string color_space;  // OpenImageIO's oiio:ColorSpace, e.g. "sRGB", "Linear"; "" keeps the input's
    // The pixels are display-referred: the input's whiteLuminance (cd/m^2 of scene RGB 1) is removed
    bool display_referred = false;
    // Added: provenance (e.g. Software, ocio-tonemap:operator), replacing any of the same name
    std::vector<std::pair<std::string, AttributeValue>> attributes;
    // The image's pixels written so far, a fraction in [0, 1] (for a progress report)
    std::function<void(double)> progress;
};

// The prefix of the provenance attributes the tool adds (ocio-tonemap:command, :scale_stops, ...).
// Where a write adds any, the input's (a previous run's) are not carried over.
constexpr const char* kProvenancePrefix = "ocio-tonemap:";

// The attributes of the input that write_image never carries over, because they describe the
// old file rather than the pixels: oiio:BitsPerSample, openexr:chunkCount, oiio:subimages (the
// writer sets its own), and oiio:Gamma when color_space is set.
const std::vector<std::string>& rewritten_attributes();

// Writes to a temporary file in the target directory and renames it into place, so a failed
// write leaves nothing behind. Refuses OUT == `input_path` unless options.force. Returns one
// line per thing of img.file the output format cannot hold (extra channels in a PNG, say).
std::vector<std::string> write_image(const std::string& path, const Image& img, const WriteOptions& options,
                                     const std::string& input_path = "");

// True when the extension names a format that stores display-encoded integers (PNG, JPEG...).
bool is_integer_format(const std::string& path);

// --compression for the format of `path` (by its extension), checked before any work:
//   EXR   none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa, dwab; zip and zips take :1..9, dwaa
//         and dwab :LEVEL (e.g. dwaa:45)
//   TIFF  none, lzw, zip
//   PNG   none (zlib level 0) or zip[:0..9], the zlib level
//   JPEG  jpeg:1..100, the quality
// Returns the value as write_image takes it (lower case; PNG as zip:LEVEL). Throws otm::Error
// naming the option, the value and the valid names; a format without a choice is an error too.
std::string parse_compression(const std::string& value, const std::string& path);

// PNG's zlib level when --compression is not given. Measured at 4K (scripts/png_bench.sh,
// docs/png-bench.md): level 6, zlib's default, spends most of the end-to-end time in the encoder
// on one thread; level 2 writes files about 15 % larger in well under half the time.
constexpr int kPngZipLevel = 2;

}  // namespace otm
