#include <shadelab/png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <png.h>

#include <shadelab/error.h>

namespace shadelab {

namespace {

// Encodes with libpng: zlib level 3 and the Paeth filter (a 1080p frame in a few tens of
// milliseconds instead of ~100 ms at stb's level 8 with adaptive filtering, for files a few
// per cent larger).
std::vector<unsigned char> encodePng(const std::string& path, const Image& image) {
    std::vector<unsigned char> bytes;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        throw IoError(fmt::format("{}: could not start the PNG encoder", path));
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw IoError(fmt::format("{}: could not encode the PNG", path));
    }
    png_set_write_fn(
        png, &bytes,
        [](png_structp p, png_bytep data, png_size_t n) {
            auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(p));
            out->insert(out->end(), data, data + n);
        },
        nullptr);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 3);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y) png_write_row(png, const_cast<png_bytep>(image.pixel(0, y)));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return bytes;
}

}  // namespace

void writePngAtomic(const std::string& path, const Image& image) {
    const std::vector<unsigned char> bytes = encodePng(path, image);

    // The temporary file sits beside the target (same file system, so rename is atomic),
    // hidden: ".NAME.tmp-XXXXXX".
    const std::filesystem::path target(path);
    std::filesystem::path hidden = target;
    hidden.replace_filename(std::string(".").append(target.filename().string()).append(".tmp-XXXXXX"));
    std::string tmpl = hidden.string();
    const int fd = mkstemp(tmpl.data());
    if (fd < 0) throw IoError(fmt::format("{}: cannot create a file there: {}", path, std::strerror(errno)));
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            const int err = errno;
            ::close(fd);
            std::remove(tmpl.c_str());
            throw IoError(fmt::format("{}: write failed: {}", path, std::strerror(err)));
        }
        done += static_cast<std::size_t>(n);
    }
    fchmod(fd, 0644);
    if (::close(fd) != 0 || std::rename(tmpl.c_str(), path.c_str()) != 0) {
        const int err = errno;
        std::remove(tmpl.c_str());
        throw IoError(fmt::format("{}: cannot write the file: {}", path, std::strerror(err)));
    }
}

}  // namespace shadelab
