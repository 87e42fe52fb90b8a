// shadelab/png.h — writing images as PNG (and linear ones as PFM), atomically.
#pragma once

#include <string>

#include <shadelab/image.h>

namespace shadelab {

/// Writes the image to a temporary file beside `path`, then renames it into place, so a
/// failure never leaves a partial or corrupted file. Throws IoError.
void writePngAtomic(const std::string& path, const Image& image);

/// Writes a linear float image as a PFM ("PF", three little-endian floats per pixel, rows from
/// the bottom as the format has them), atomically as writePngAtomic. Throws IoError.
void writePfmAtomic(const std::string& path, const LinearImage& image);

/// Reads a PFM written by writePfmAtomic (RGB, either byte order). Throws InputError naming
/// the file and what is wrong with it.
LinearImage readPfm(const std::string& path);

}  // namespace shadelab
