#include "io/json_locate.h"

#include <vector>

namespace shadelab::detail {

namespace {

class Locator {
public:
    explicit Locator(const std::string& text) : s_(text) {
        lineStart_.push_back(0);
        for (std::size_t i = 0; i < s_.size(); ++i)
            if (s_[i] == '\n') lineStart_.push_back(i + 1);
    }

    JsonLocations run() {
        skipSpace();
        value("");
        return std::move(out_);
    }

    TextPosition at(std::size_t offset) const {
        std::size_t lo = 0, hi = lineStart_.size();
        while (hi - lo > 1) {
            const std::size_t mid = (lo + hi) / 2;
            (lineStart_[mid] <= offset ? lo : hi) = mid;
        }
        int col = 1;
        for (std::size_t i = lineStart_[lo]; i < offset && i < s_.size(); ++i)
            if ((static_cast<unsigned char>(s_[i]) & 0xC0) != 0x80) ++col;  // count UTF-8 characters
        return {static_cast<int>(lo) + 1, col};
    }

private:
    void skipSpace() {
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
    }

    static std::string join(const std::string& path, const std::string& key) {
        return path.empty() ? key : path + "." + key;
    }

    // Reads a string token starting at the opening quote; returns its decoded text (escapes
    // other than \uXXXX are decoded; \uXXXX is kept verbatim, enough for key paths).
    std::string string() {
        std::string r;
        ++i_;  // opening quote
        while (i_ < s_.size() && s_[i_] != '"') {
            if (s_[i_] == '\\' && i_ + 1 < s_.size()) {
                const char e = s_[++i_];
                switch (e) {
                    case 'n': r += '\n'; break;
                    case 't': r += '\t'; break;
                    case 'r': r += '\r'; break;
                    case 'b': r += '\b'; break;
                    case 'f': r += '\f'; break;
                    case 'u': r += "\\u"; break;
                    default: r += e;
                }
                ++i_;
            } else {
                r += s_[i_++];
            }
        }
        ++i_;  // closing quote
        return r;
    }

    void value(const std::string& path) {
        out_.value[path] = at(i_);
        if (i_ >= s_.size()) return;
        const char c = s_[i_];
        if (c == '{') {
            ++i_;
            skipSpace();
            while (i_ < s_.size() && s_[i_] != '}') {
                const TextPosition keyPos = at(i_);
                const std::string child = join(path, string());
                out_.key[child] = keyPos;
                skipSpace();
                ++i_;  // ':'
                skipSpace();
                value(child);
                skipSpace();
                if (i_ < s_.size() && s_[i_] == ',') ++i_;
                skipSpace();
            }
            ++i_;
        } else if (c == '[') {
            ++i_;
            skipSpace();
            for (int index = 0; i_ < s_.size() && s_[i_] != ']'; ++index) {
                value(join(path, std::to_string(index)));
                skipSpace();
                if (i_ < s_.size() && s_[i_] == ',') ++i_;
                skipSpace();
            }
            ++i_;
        } else if (c == '"') {
            string();
        } else {  // number, true, false, null
            while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != ']' && s_[i_] != '}' && s_[i_] != ' ' &&
                   s_[i_] != '\t' && s_[i_] != '\n' && s_[i_] != '\r')
                ++i_;
        }
    }

    const std::string& s_;
    std::size_t i_ = 0;
    std::vector<std::size_t> lineStart_;
    JsonLocations out_;
};

}  // namespace

JsonLocations locateJson(const std::string& text) { return Locator(text).run(); }

TextPosition positionOf(const std::string& text, std::size_t offset) { return Locator(text).at(offset); }

}  // namespace shadelab::detail
