// Image file I/O (OpenImageIO, OpenEXR): the image layer. Nothing below it reads files.
#pragma once

#include "ocio_tonemap/image.h"

#include <optional>
#include <string>

namespace otm {

// Reads the first part/subimage of EXR (scanline, tiled, multi-part, luminance/chroma),
// Radiance .hdr, PFM, TIFF and anything else OpenImageIO reads. Throws otm::Error.
Image read_image(const std::string& path);

enum class PixelDepth { Auto, UInt8, UInt16, Half, Float };

struct WriteOptions {
    PixelDepth depth = PixelDepth::Auto;  // Auto: 8 bit for PNG/JPEG/BMP/TGA, 16 for TIFF, float otherwise
    bool write_alpha = true;
    bool force = false;                   // allow OUT == IN
    std::optional<Chromaticities> chromaticities;  // written to EXR headers when set
    std::optional<double> white_luminance;
};

// Writes to a temporary file in the target directory and renames it into place, so a failed
// write leaves nothing behind. Refuses OUT == `input_path` unless options.force.
void write_image(const std::string& path, const Image& img, const WriteOptions& options,
                 const std::string& input_path = "");

// True when the extension names a format that stores display-encoded integers (PNG, JPEG...).
bool is_integer_format(const std::string& path);

}  // namespace otm
