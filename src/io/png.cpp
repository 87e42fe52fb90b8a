#include <shadelab/png.h>

#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#ifdef SHADELAB_IMAGES_STB
#include <stb/stb_image_write.h>
#else
#include <png.h>
#endif

#include <shadelab/error.h>

#include <shadelab/i18n_format.h>

namespace shadelab {

namespace {

constexpr int kMaxPfmSide = 1 << 16;

#ifdef SHADELAB_IMAGES_STB
// The browser build: stb_image_write's encoder (its defaults).
std::vector<unsigned char> encodePng(const std::string& path, const Image& image) {
    std::vector<unsigned char> bytes;
    const auto append = [](void* context, void* data, int n) {
        auto* out = static_cast<std::vector<unsigned char>*>(context);
        out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + n);
    };
    if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3))
        throw IoError(trf("{}: could not encode the PNG", path));
    return bytes;
}
#else
// Encodes with libpng: zlib level 3 and the Paeth filter (a 1080p frame in a few tens of
// milliseconds instead of ~100 ms at stb's level 8 with adaptive filtering, for files a few
// per cent larger).
std::vector<unsigned char> encodePng(const std::string& path, const Image& image) {
    std::vector<unsigned char> bytes;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        throw IoError(trf("{}: could not start the PNG encoder", path));
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw IoError(trf("{}: could not encode the PNG", path));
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
#endif  // SHADELAB_IMAGES_STB

}  // namespace

void writeFileAtomic(const std::string& path, std::string_view bytes) {
    namespace fs = std::filesystem;
    // Where the bytes go: through symbolic links to the file they name.
    fs::path target(path);
    std::error_code ec;
    for (int hops = 0;; ++hops) {
        const fs::file_status link = fs::symlink_status(target, ec);
        if (!fs::is_symlink(link)) break;
        if (hops == 40) throw InputError(trf("{}: the symbolic links do not end (a loop?)", path));
        const fs::path next = fs::read_symlink(target, ec);
        if (ec) throw IoError(trf("{}: cannot read the link: {}", path, systemError(ec)));
        target = next.is_absolute() ? next : target.parent_path() / next;
    }
    const fs::file_status st = fs::status(target, ec);
    const bool exists = fs::exists(st);
    if (exists && !fs::is_regular_file(st)) {
        if (fs::is_directory(st)) throw InputError(trf("{}: is a directory; an output is written to a regular file only", path));
        if (fs::is_character_file(st) || fs::is_block_file(st))
            throw InputError(trf("{}: is a device; an output is written to a regular file only", path));
        if (fs::is_fifo(st)) throw InputError(trf("{}: is a FIFO; an output is written to a regular file only", path));
        if (fs::is_socket(st)) throw InputError(trf("{}: is a socket; an output is written to a regular file only", path));
        throw InputError(trf("{}: is not a regular file; an output is written to a regular file only", path));
    }
    mode_t mode = 0;
    if (exists) {
        mode = static_cast<mode_t>(st.permissions() & fs::perms::mask);
    } else {
        const mode_t mask = ::umask(0);
        ::umask(mask);
        mode = static_cast<mode_t>(0666 & ~mask);
    }

    // The temporary file sits beside the target (same file system, so rename is atomic),
    // hidden: ".NAME.tmp-XXXXXX".
    fs::path hidden = target;
    hidden.replace_filename(std::string(".").append(target.filename().string()).append(".tmp-XXXXXX"));
    std::string tmpl = hidden.string();
    const int fd = mkstemp(tmpl.data());
    if (fd < 0) throw IoError(trf("{}: cannot create a file there: {}", path, systemError(errno)));
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            const int err = errno;
            ::close(fd);
            std::remove(tmpl.c_str());
            throw IoError(trf("{}: write failed: {}", path, systemError(err)));
        }
        done += static_cast<std::size_t>(n);
    }
    fchmod(fd, mode);
    if (::close(fd) != 0 || std::rename(tmpl.c_str(), target.c_str()) != 0) {
        const int err = errno;
        std::remove(tmpl.c_str());
        throw IoError(trf("{}: cannot write the file: {}", path, systemError(err)));
    }
}

void writePngAtomic(const std::string& path, const Image& image) {
    const std::vector<unsigned char> bytes = encodePng(path, image);
    writeFileAtomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void writePfmAtomic(const std::string& path, const LinearImage& image) {
    // A negative scale says little-endian, which is what this machine writes.
    static_assert(std::endian::native == std::endian::little);
    const std::string header = fmt::format("PF\n{} {}\n-1.0\n", image.width, image.height);
    std::vector<unsigned char> bytes(header.begin(), header.end());
    const std::size_t row = static_cast<std::size_t>(image.width) * 3 * sizeof(float);
    bytes.reserve(header.size() + row * static_cast<std::size_t>(image.height));
    for (int y = image.height - 1; y >= 0; --y) {
        const auto* p = reinterpret_cast<const unsigned char*>(image.pixel(0, y));
        bytes.insert(bytes.end(), p, p + row);
    }
    writeFileAtomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

LinearImage readPfm(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw InputError(trf("{}: cannot open: {}", path, systemError(errno)));
    char magic[3] = {};
    int w = 0, h = 0;
    double scale = 0.0;
    const bool ok = std::fscanf(f, "%2s %d %d %lf", magic, &w, &h, &scale) == 4 && std::fgetc(f) != EOF;
    if (!ok || std::string(magic) != "PF" || w <= 0 || h <= 0 || w > kMaxPfmSide || h > kMaxPfmSide || scale == 0.0) {
        std::fclose(f);
        throw InputError(trf("{}: not an RGB PFM image (expected \"PF\", width, height, scale)", path));
    }
    LinearImage img(w, h);
    const std::size_t n = static_cast<std::size_t>(w) * 3;
    for (int y = h - 1; y >= 0; --y) {
        if (std::fread(img.pixel(0, y), sizeof(float), n, f) != n) {
            std::fclose(f);
            throw InputError(trf("{}: the image data ends early", path));
        }
    }
    std::fclose(f);
    if (scale > 0.0)  // big-endian data
        for (float& v : img.rgb) {
            std::uint32_t u;
            std::memcpy(&u, &v, 4);
            u = __builtin_bswap32(u);
            std::memcpy(&v, &u, 4);
        }
    return img;
}

}  // namespace shadelab
