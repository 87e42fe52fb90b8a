// shadelab/png.h — writing images as PNG, atomically.
#pragma once

#include <string>

#include <shadelab/image.h>

namespace shadelab {

/// Writes the image to a temporary file beside `path`, then renames it into place, so a
/// failure never leaves a partial or corrupted file. Throws IoError.
void writePngAtomic(const std::string& path, const Image& image);

}  // namespace shadelab
