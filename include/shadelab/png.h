// shadelab/png.h — writing files atomically: images as PNG (linear ones as PFM), and any bytes.
#pragma once

#include <string>
#include <string_view>

#include <shadelab/image.h>

namespace shadelab {

/// Writes `bytes` to `path` through a temporary file beside it, renamed into place: a failure
/// never leaves a partial or corrupted file. Every output of shadelab goes through it. Only a
/// regular file is ever replaced: a symbolic link is followed (its target is written, the link
/// stays), a directory, device, FIFO or socket is refused (InputError, before anything is
/// written), as is a chain of links that does not end. An existing file keeps its permission
/// bits; a new one gets 0666 less the umask. Throws IoError when the writing fails.
void writeFileAtomic(const std::string& path, std::string_view bytes);

/// Encodes the image as PNG and writes it with writeFileAtomic.
void writePngAtomic(const std::string& path, const Image& image);

/// Writes a linear float image as a PFM ("PF", three little-endian floats per pixel, rows from
/// the bottom as the format has them), atomically as writePngAtomic. Throws IoError.
void writePfmAtomic(const std::string& path, const LinearImage& image);

/// Reads a PFM written by writePfmAtomic (RGB, either byte order). Throws InputError naming
/// the file and what is wrong with it.
LinearImage readPfm(const std::string& path);

}  // namespace shadelab
