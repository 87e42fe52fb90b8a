// Helpers of the end-to-end tests: run a command and capture its output, read a PNG back.
#pragma once

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <stb_image.h>

namespace shadelab::test {

struct RunResult {
    int code;
    std::string out;  // stdout and stderr together
};

/// Runs a shell command line, stderr merged into stdout.
inline RunResult runCommand(const std::string& cmd) {
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    std::string out;
    std::array<char, 4096> buf;
    for (std::size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// An 8-bit RGB image read from a PNG (empty when it does not read).
struct Png {
    int w = 0, h = 0;
    std::vector<unsigned char> rgb;
    const unsigned char* px(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * w + x) * 3]; }
    double lum(int x, int y) const {
        const unsigned char* p = px(x, y);
        return (p[0] + p[1] + p[2]) / 3.0;
    }
};

inline Png loadPng(const std::filesystem::path& p) {
    Png l;
    int n = 0;
    unsigned char* d = stbi_load(p.string().c_str(), &l.w, &l.h, &n, 3);
    if (d) {
        l.rgb.assign(d, d + static_cast<std::size_t>(l.w) * l.h * 3);
        stbi_image_free(d);
    }
    return l;
}

/// The largest difference of one channel between two images, in 1/255 (255 when their sizes differ).
inline int maxDifference(const Png& a, const Png& b) {
    if (a.w != b.w || a.h != b.h) return 255;
    int m = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) m = std::max(m, std::abs(int(a.rgb[i]) - int(b.rgb[i])));
    return m;
}

}  // namespace shadelab::test
