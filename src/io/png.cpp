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
#include <stb_image_write.h>

#include <shadelab/error.h>

namespace shadelab {

void writePngAtomic(const std::string& path, const Image& image) {
    std::vector<unsigned char> bytes;
    auto append = [](void* ctx, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(ctx);
        out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3))
        throw IoError(fmt::format("{}: could not encode the PNG", path));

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
