#include "io/json_locate.h"

#include <stdexcept>
#include <string_view>

#include <shadelab/i18n.h>

#include <shadelab/i18n_format.h>

namespace shadelab::detail {

namespace {

std::vector<std::size_t> lineStarts(const std::string& s) {
    std::vector<std::size_t> starts{0};
    for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '\n') starts.push_back(i + 1);
    return starts;
}

TextPosition positionIn(const std::string& s, const std::vector<std::size_t>& lineStart, std::size_t offset) {
    std::size_t lo = 0, hi = lineStart.size();
    while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        (lineStart[mid] <= offset ? lo : hi) = mid;
    }
    int col = 1;
    for (std::size_t i = lineStart[lo]; i < offset && i < s.size(); ++i)
        if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) ++col;  // count UTF-8 characters
    return {static_cast<int>(lo) + 1, col};
}

class Locator {
public:
    explicit Locator(const std::string& text) : s_(text) {}

    JsonLocations run() {
        out_.lineStart = lineStarts(s_);
        skipSpace();
        // An explicit stack of the open objects and arrays: no recursion, whatever the input.
        struct Open {
            std::string path;
            bool array;
            int next;  // arrays: the index of the next element
        };
        std::vector<Open> open;
        std::string path;  // of the value about to start
        for (;;) {
            // A value starts here.
            out_.value[path] = i_;
            if (i_ >= s_.size()) break;
            const char c = s_[i_];
            if (c == '{' || c == '[') {
                if (open.size() == kMaxJsonDepth) throw JsonTooDeep(i_);
                ++i_;
                open.push_back({path, c == '[', 0});
            } else {
                scalar();
            }
            // Close what ends here; then find where the next value starts.
            bool next = false;
            while (!open.empty() && !next) {
                skipSpace();
                if (i_ < s_.size() && s_[i_] == ',') {
                    ++i_;
                    skipSpace();
                }
                Open& top = open.back();
                if (i_ >= s_.size() || s_[i_] == (top.array ? ']' : '}')) {
                    ++i_;
                    open.pop_back();
                    continue;
                }
                if (top.array) {
                    path = join(top.path, std::to_string(top.next++));
                } else {
                    const std::size_t keyAt = i_;
                    path = join(top.path, string());
                    out_.key[path] = keyAt;
                    skipSpace();
                    ++i_;  // ':'
                    skipSpace();
                }
                next = true;
            }
            if (!next) break;  // the top-level value is complete
        }
        return std::move(out_);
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

    void scalar() {
        if (s_[i_] == '"') {
            string();
            return;
        }
        const std::size_t start = i_;
        while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != ']' && s_[i_] != '}' && s_[i_] != ' ' && s_[i_] != '\t' &&
               s_[i_] != '\n' && s_[i_] != '\r')  // number, true, false, null
            ++i_;
        // Only text that is not JSON has an empty value here (a ':' or ',' where a value starts);
        // stopping is what keeps the scan linear on such text (it is also asked about text
        // whose parse failed).
        if (i_ == start) throw std::runtime_error("not JSON: no value at offset " + std::to_string(start));
    }

    const std::string& s_;
    std::size_t i_ = 0;
    JsonLocations out_;
};

}  // namespace

TextPosition JsonLocations::at(const std::string& text, std::size_t offset) const {
    return positionIn(text, lineStart, offset);
}

JsonLocations locateJson(const std::string& text) { return Locator(text).run(); }

TextPosition positionOf(const std::string& text, std::size_t offset) { return positionIn(text, lineStarts(text), offset); }

namespace {

// nlohmann's parse messages in the reader's language: "syntax error while parsing CONTEXT -
// unexpected TOKEN; expected TOKEN", or "… - LEXER ERROR; last read: 'TEXT'". Its words (the
// contexts, the token names, the lexer's commoner errors) are the catalogue's; the tokens that are
// symbols ("','", "'{'") and a message of another shape stay as nlohmann wrote them.
const char* jsonWord(std::string_view w) {
    static constexpr const char* kWords[] = {
        NC_("JSON parser", "value"), NC_("JSON parser", "object key"), NC_("JSON parser", "object separator"),
        NC_("JSON parser", "object"), NC_("JSON parser", "array"), NC_("JSON parser", "string literal"),
        NC_("JSON parser", "number literal"), NC_("JSON parser", "true literal"), NC_("JSON parser", "false literal"),
        NC_("JSON parser", "null literal"), NC_("JSON parser", "end of input"), NC_("JSON parser", "'[', '{', or a literal"),
        NC_("JSON parser", "<parse error>"), NC_("JSON parser", "<uninitialized>"), NC_("JSON parser", "unknown token"),
        NC_("JSON parser", "invalid literal"), NC_("JSON parser", "invalid string: missing closing quote"),
        NC_("JSON parser", "invalid string: forbidden character after backslash"),
        NC_("JSON parser", "invalid string: ill-formed UTF-8 byte"),
        NC_("JSON parser", "invalid number; expected digit after '-'"),
        NC_("JSON parser", "invalid number; expected digit after '.'"),
        NC_("JSON parser", "invalid number; expected '+', '-', or digit after exponent"),
        NC_("JSON parser", "invalid number; expected digit after exponent sign"),
        NC_("JSON parser", "invalid comment; expecting '/' or '*' after '/'"),
        NC_("JSON parser", "invalid comment; missing closing '*/'"),
    };
    for (const char* k : kWords)
        if (w == k) return i18n::trc("JSON parser", k);
    return nullptr;
}

std::string jsonWords(std::string_view w) {
    const char* t = jsonWord(w);
    return t ? std::string(t) : std::string(w);
}

std::string jsonErrorInWords(std::string_view what) {
    constexpr std::string_view kSyntax = "syntax error ", kWhile = "while parsing ", kUnexpected = "unexpected ",
                               kExpected = "; expected ", kLastRead = "; last read: ";
    if (i18n::language() == Language::English || what.substr(0, kSyntax.size()) != kSyntax) return std::string(what);
    std::string_view rest = what.substr(kSyntax.size());
    std::string context;
    if (rest.substr(0, kWhile.size()) == kWhile) {
        const auto dash = rest.find(" - ");
        if (dash == std::string_view::npos) return std::string(what);
        context = jsonWords(rest.substr(kWhile.size(), dash - kWhile.size()));
        rest = rest.substr(dash + 3);
    } else if (rest.substr(0, 2) == "- ") {
        rest = rest.substr(2);
    } else {
        return std::string(what);
    }
    std::string expected;
    const auto e = rest.rfind(kExpected), l = rest.find(kLastRead);
    if (e != std::string_view::npos && (l == std::string_view::npos || e > l)) {
        expected = jsonWords(rest.substr(e + kExpected.size()));
        rest = rest.substr(0, e);
    }
    std::string detail;
    if (rest.substr(0, kUnexpected.size()) == kUnexpected) {
        detail = trf("unexpected {}", jsonWords(rest.substr(kUnexpected.size())));
    } else if (const auto last = rest.find(kLastRead); last != std::string_view::npos) {
        detail = trf("{}; last read: {}", jsonWords(rest.substr(0, last)), rest.substr(last + kLastRead.size()));
    } else {
        detail = jsonWords(rest);
    }
    if (!expected.empty()) detail = trf("{}; expected {}", detail, expected);
    return context.empty() ? trf("syntax error - {}", detail) : trf("syntax error while parsing {} - {}", context, detail);
}

}  // namespace

std::string invalidJsonMessage(const std::string& file, const std::string& text, std::size_t byte, const std::string& what) {
    // nlohmann's message already names line and column; lead with ours for the file.
    const TextPosition p = positionOf(text, byte > 0 ? byte - 1 : 0);
    const auto at = what.find("syntax error");
    return trf("{}:{}:{}: invalid JSON: {}", file, p.line, p.column,
               jsonErrorInWords(at == std::string::npos ? std::string_view(what) : std::string_view(what).substr(at)));
}

}  // namespace shadelab::detail
