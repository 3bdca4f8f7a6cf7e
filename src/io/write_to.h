// Writing an image into a guarded output (fs/output_file.h) without committing it, for commands
// that write several files and commit them together (OutputTransaction).
#pragma once

#include "fs/output_file.h"
#include "io/image_io.h"

namespace otm {

// Writes `img` to file.temp_path() in the format of file.target()'s extension. Throws otm::Error;
// the caller commits (or the file's destructor removes the temporary file). Returns what the
// format could not hold, as the path form does.
std::vector<std::string> write_image(OutputFile& file, const Image& img, const WriteOptions& options);

}  // namespace otm
