// A frame in bands of rows, for frames whose working memory is above --max-memory (internal).
//
// BandReader reads a one-part file a band at a time: the colour layer as RGBA float and the
// pass-through channels in their own types, exactly as read_image would (the same part, view
// and layer rules and the same conversions), so a frame read in bands and written through
// BandWriter is the file write_image would write from read_image's whole frame.
#pragma once

#include "io/image_io.h"
#include "fs/output_file.h"

#include <memory>
#include <string>
#include <vector>

namespace otm {

class BandReader {
public:
    // Throws otm::Error naming `path` where the file cannot be read in bands: several parts, a
    // luminance/chroma (RY, BY) EXR, and every refusal of read_image but the memory limit.
    BandReader(const std::string& path, const ReadOptions& options = {});
    ~BandReader();
    // The frame without pixels (rgba empty): size, alpha, primaries, white, the file's layout
    const Image& header() const;
    // Rows per band: a multiple of kStatsBandRows and of the tile height, at most `target`
    // rows when that allows
    int band_rows(int target) const;
    // Bytes per pixel of a band's buffers: the file's samples, RGBA float and pass-through
    // channels, and the writer's native copy
    size_t bytes_per_pixel() const;
    // Rows y0 .. y0 + rows - 1 of the data window into `band` (resized to width x rows) and
    // their pass-through channels into `passthrough` (packed per pixel as write_image takes them)
    void read(int y0, int rows, Image& band, std::vector<unsigned char>& passthrough);

private:
    struct State;
    std::unique_ptr<State> s_;
};

class BandWriter {
public:
    // Opens the guarded output's temporary file for a frame like `header` (BandReader::header,
    // pixels empty), with write_image's rules for channels, attributes and windows
    BandWriter(OutputFile& file, const Image& header, const WriteOptions& options);
    ~BandWriter();
    // The next band, from row y0 (bands in order, each BandReader::band_rows high but the last)
    void write(int y0, const Image& band, const std::vector<unsigned char>& passthrough);
    // Closes the file (the caller commits the OutputFile); returns write_image's notes
    std::vector<std::string> close();

private:
    struct State;
    std::unique_ptr<State> s_;
};

}  // namespace otm
