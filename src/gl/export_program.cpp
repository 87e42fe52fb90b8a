// `shadelab export`: a scene as the C program that draws it with OpenGL (shadelab/export.h).
//
// The program is written for a student to read beside the chapter: its parts in the order a GL
// program sets them (the camera, the lights, the lighting model, each object's material and
// shading model, then the triangles), each call's comment naming the chapter's symbol it sets.
// Every number is the one the gl-fixed (or gl) backend hands GL, printed so that it reads back as
// the same float: the exported program draws the backend's image, byte for byte on the same GL.
#include <algorithm>
#include <charconv>  // from_chars of the defines
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include <glm/gtc/matrix_inverse.hpp>

#include <shadelab/backend.h>
#include <shadelab/error.h>
#include <shadelab/export.h>
#include <shadelab/i18n_format.h>
#include <shadelab/names.h>
#include <shadelab/supersample.h>

#include "gl/program.h"
#include "gl/shadow_maps.h"

namespace shadelab {

namespace {

// A float as a C literal that reads back as the same float: the shortest decimal that does, with
// an 'f' (and a ".0" where it would otherwise be an integer).
std::string cf(float v) {
    if (v == 0.0f) v = 0.0f;  // no "-0.0f" in a teaching text (GL treats both alike)
    std::string s = fmt::format("{}", v);  // fmt's shortest round trip (Dragonbox)
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s + "f";
}

std::string cf4(Rgb c, float w = 1.0f) { return fmt::format("{{{}, {}, {}, {}}}", cf(c.r), cf(c.g), cf(c.b), cf(w)); }
std::string cf3(Vec3 v) { return fmt::format("{}, {}, {}", cf(v.x), cf(v.y), cf(v.z)); }

// A comment block at `indent`: "/* text" with each further line " * …", closed " */". The text's
// own lines are kept; none may close the comment early.
std::string comment(const std::string& text, int indent = 0) {
    const std::string pad(static_cast<std::size_t>(indent), ' ');
    std::string t = text;
    for (std::size_t p; (p = t.find("*/")) != std::string::npos;) t.replace(p, 2, "* /");
    std::vector<std::string> lines;
    std::size_t b = 0;
    for (std::size_t e; (e = t.find('\n', b)) != std::string::npos; b = e + 1) lines.push_back(t.substr(b, e - b));
    lines.push_back(t.substr(b));
    if (lines.size() == 1) return pad + "/* " + lines[0] + " */\n";
    std::string out = pad + "/* " + lines[0] + "\n";
    for (std::size_t i = 1; i < lines.size(); ++i) out += pad + (lines[i].empty() ? " *" : " * " + lines[i]) + "\n";
    return out + pad + " */\n";
}

// A C string literal of one line of GLSL (quotes and backslashes escaped), with its newline.
std::string cString(const std::string& line) {
    std::string s = "    \"";
    for (char c : line) {
        if (c == '"' || c == '\\') s += '\\';
        s += c;
    }
    return s + "\\n\",\n";
}

std::string stemOf(const std::string& file) {
    std::string name = file.substr(file.find_last_of('/') == std::string::npos ? 0 : file.find_last_of('/') + 1);
    const std::size_t dot = name.rfind('.');
    return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

// ---- The conditionals of the shaders, decided for one program --------------------------------

// #if/#ifdef/#elif conditions over names this program defines (SL_*) and GL_ES (not defined on
// desktop GL): integers, names, defined(NAME), !, ==, !=, &&, || and parentheses. A condition
// with any other name is left to the GLSL compiler (`known` false).
class Condition {
public:
    Condition(const std::string& text, const std::map<std::string, long>& defs) : s_(text), defs_(defs) {}
    bool evaluate(bool& known) {
        known = true;
        known_ = true;
        const long v = orExpr();
        skip();
        if (p_ != s_.size()) known_ = false;
        known = known_;
        return v != 0;
    }

private:
    void skip() {
        while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
    }
    bool eat(const char* tok) {
        skip();
        const std::size_t n = std::char_traits<char>::length(tok);
        if (s_.compare(p_, n, tok) != 0) return false;
        p_ += n;
        return true;
    }
    std::string name() {
        skip();
        const std::size_t b = p_;
        while (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '_')) ++p_;
        return s_.substr(b, p_ - b);
    }
    long value(const std::string& n) {
        if (const auto it = defs_.find(n); it != defs_.end()) return it->second;
        if (n == "GL_ES" || n.rfind("SL_", 0) == 0) return 0;  // not defined: 0, as the preprocessor has it
        known_ = false;
        return 0;
    }
    long primary() {
        if (eat("(")) {
            const long v = orExpr();
            if (!eat(")")) known_ = false;
            return v;
        }
        if (eat("!")) return !primary();
        skip();
        if (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) {
            long v = 0;
            while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) v = 10 * v + (s_[p_++] - '0');
            return v;
        }
        const std::string n = name();
        if (n.empty()) {
            known_ = false;
            p_ = s_.size();
            return 0;
        }
        if (n == "defined") {
            const bool paren = eat("(");
            const std::string d = name();
            if (paren && !eat(")")) known_ = false;
            if (d != "GL_ES" && d.rfind("SL_", 0) != 0) known_ = false;
            return defs_.count(d) ? 1 : 0;
        }
        return value(n);
    }
    long compare() {
        long v = primary();
        for (;;) {
            if (eat("==")) v = v == primary();
            else if (eat("!=")) v = v != primary();
            else return v;
        }
    }
    long andExpr() {
        long v = compare();
        while (eat("&&")) v = (compare() != 0) && v;
        return v;
    }
    long orExpr() {
        long v = andExpr();
        while (eat("||")) v = (andExpr() != 0) || v;
        return v;
    }
    std::string s_;
    const std::map<std::string, long>& defs_;
    std::size_t p_ = 0;
    bool known_ = true;
};

// The source with every conditional this program decides resolved: the branches it does not take
// removed, the directives of those it does dropped. Other conditionals stay as they are.
std::string resolveConditionals(const std::string& src, const std::map<std::string, long>& defs) {
    struct Level {
        bool known, parentOn, on, taken;
    };
    std::vector<Level> stack;
    auto emitting = [&] { return stack.empty() || stack.back().on; };
    std::string out;
    std::size_t b = 0;
    while (b < src.size()) {
        std::size_t e = src.find('\n', b);
        if (e == std::string::npos) e = src.size();
        const std::string line = src.substr(b, e - b);
        b = e + 1;
        std::size_t f = line.find_first_not_of(" \t");
        std::string directive, rest;
        if (f != std::string::npos && line[f] == '#') {
            std::size_t w = line.find_first_not_of(" \t", f + 1);
            std::size_t we = w == std::string::npos ? line.size() : line.find_first_of(" \t", w);
            if (w != std::string::npos) {
                directive = line.substr(w, we - w);
                rest = we < line.size() ? line.substr(we) : "";
                if (const std::size_t c = rest.find("//"); c != std::string::npos) rest.erase(c);
            }
        }
        auto decide = [&](const std::string& d, const std::string& r, bool& known) {
            if (d == "ifdef" || d == "ifndef") {
                const std::string n = r.substr(r.find_first_not_of(" \t") == std::string::npos ? r.size() : r.find_first_not_of(" \t"));
                const std::string name = n.substr(0, n.find_first_of(" \t"));
                known = name == "GL_ES" || name.rfind("SL_", 0) == 0;
                return (defs.count(name) != 0) == (d == "ifdef");
            }
            return Condition(r, defs).evaluate(known);
        };
        if (directive == "if" || directive == "ifdef" || directive == "ifndef") {
            bool known = false;
            const bool v = decide(directive, rest, known);
            const bool parent = emitting();
            if (!known) {
                stack.push_back({false, parent, parent, false});
                if (parent) out += line + "\n";
            } else {
                stack.push_back({true, parent, parent && v, v});
            }
            continue;
        }
        if (!stack.empty() && (directive == "elif" || directive == "else" || directive == "endif")) {
            Level& l = stack.back();
            if (!l.known) {
                if (l.parentOn) out += line + "\n";
                if (directive == "endif") stack.pop_back();
                continue;
            }
            if (directive == "endif") {
                stack.pop_back();
            } else if (directive == "else") {
                l.on = l.parentOn && !l.taken;
                l.taken = true;
            } else {
                bool known = true;
                const bool v = Condition(rest, defs).evaluate(known);
                l.on = l.parentOn && !l.taken && v;
                l.taken = l.taken || v;
            }
            continue;
        }
        if (emitting()) out += line + "\n";
    }
    return out;
}

// The source without the functions `main` never reaches (the library's other models' and modes'
// helpers), each with the comment lines right above it, and without the #defines nothing reads
// any more. A function is a line at brace depth 0 of the form `type name(…` up to the `}` that
// closes it; what a function reaches is every name in its body.
std::string pruneFunctions(const std::string& src) {
    std::vector<std::string> lines;
    for (std::size_t b = 0, e; b < src.size(); b = e + 1) {
        e = src.find('\n', b);
        if (e == std::string::npos) e = src.size();
        lines.push_back(src.substr(b, e - b));
    }
    struct Function {
        std::string name;
        std::size_t first, last;  // lines, its comment included
        std::set<std::string> uses;
    };
    auto words = [](const std::string& text, std::set<std::string>& into) {
        for (std::size_t i = 0; i < text.size();) {
            if (std::isalpha(static_cast<unsigned char>(text[i])) || text[i] == '_') {
                std::size_t j = i;
                while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
                into.insert(text.substr(i, j - i));
                i = j;
            } else {
                ++i;
            }
        }
    };
    std::vector<Function> functions;
    std::vector<bool> inFunction(lines.size(), false);
    int depth = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string& l = lines[i];
        if (depth == 0 && !l.empty() && (std::isalpha(static_cast<unsigned char>(l[0])) || l[0] == '_') && l.find('(') != std::string::npos &&
            l.find('=') == std::string::npos && l.rfind("layout", 0) != 0 && l.find(';') > l.find('{')) {
            // "type name(" : the word before the first parenthesis
            const std::size_t paren = l.find('(');
            std::size_t e = paren;
            while (e > 0 && l[e - 1] == ' ') --e;
            std::size_t b = e;
            while (b > 0 && (std::isalnum(static_cast<unsigned char>(l[b - 1])) || l[b - 1] == '_')) --b;
            if (b == 0 || b == e) continue;  // no return type before the name
            Function f{l.substr(b, e - b), i, i, {}};
            int d = 0;
            bool opened = false;
            std::size_t j = i;
            for (; j < lines.size(); ++j) {
                for (char c : lines[j]) {
                    if (c == '{') d++, opened = true;
                    else if (c == '}') d--;
                }
                if (opened && d == 0) break;
            }
            if (!opened || j == lines.size()) continue;
            f.last = j;
            std::string body;
            for (std::size_t k = i; k <= j; ++k) body += lines[k] + "\n";
            body.erase(0, body.find('('));  // its own name is not a use
            words(body, f.uses);
            while (f.first > 0 && lines[f.first - 1].rfind("//", 0) == 0) --f.first;
            for (std::size_t k = f.first; k <= f.last; ++k) inFunction[k] = true;
            functions.push_back(std::move(f));
            i = j;
            continue;
        }
        for (char c : l) depth += c == '{' ? 1 : c == '}' ? -1 : 0;
    }
    // Reached: main, whatever the code outside functions names, and what those reach.
    std::set<std::string> reached{"main"};
    for (std::size_t i = 0; i < lines.size(); ++i)
        if (!inFunction[i] && lines[i].rfind("//", 0) != 0) words(lines[i], reached);
    for (bool more = true; more;) {
        more = false;
        for (const Function& f : functions)
            if (reached.count(f.name))
                for (const std::string& u : f.uses) more |= reached.insert(u).second;
    }
    std::vector<bool> keep(lines.size(), true);
    for (const Function& f : functions)
        if (!reached.count(f.name))
            for (std::size_t k = f.first; k <= f.last; ++k) keep[k] = false;
    std::string out;
    bool blank = false;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (!keep[i]) continue;
        if (lines[i].empty() && blank) continue;  // one blank line where functions went
        blank = lines[i].empty();
        out += lines[i] + "\n";
    }
    // #defines of names nothing else mentions (the conditionals that read them are decided).
    std::set<std::string> used;
    for (std::size_t b = 0, e; b < out.size(); b = e + 1) {
        e = out.find('\n', b);
        const std::string l = out.substr(b, e - b);
        if (l.rfind("#define ", 0) == 0) {
            std::set<std::string> w;
            words(l.substr(8), w);
            const std::string name = l.substr(8, l.find_first_of(" (", 8) - 8);
            w.erase(name);
            used.insert(w.begin(), w.end());
        } else {
            words(l, used);
        }
    }
    std::string result;
    for (std::size_t b = 0, e; b < out.size(); b = e + 1) {
        e = out.find('\n', b);
        const std::string l = out.substr(b, e - b);
        if (l.rfind("#define SL_", 0) == 0 && !used.count(l.substr(8, l.find_first_of(" (", 8) - 8))) continue;
        result += l + "\n";
    }
    return result;
}

// The #define NAME VALUE lines of a program's defines, as the conditionals read them.
std::map<std::string, long> definesOf(const std::string& defines) {
    std::map<std::string, long> m;
    std::size_t b = 0;
    for (std::size_t e; (e = defines.find('\n', b)) != std::string::npos; b = e + 1) {
        const std::string line = defines.substr(b, e - b);
        if (line.rfind("#define ", 0) != 0) continue;
        const std::string rest = line.substr(8);
        const std::size_t sp = rest.find(' ');
        const std::string name = rest.substr(0, sp);
        long v = 1;
        if (sp != std::string::npos) std::from_chars(rest.data() + sp + 1, rest.data() + rest.size(), v);
        m[name] = v;
    }
    return m;
}

// ---- The scene's parts as the backends hand them to GL --------------------------------------

using gl::Layout;
using gl::layoutFor;
using gl::textured;

// One array of numbers the program holds: its C name and its elements as text.
struct MeshArrays {
    std::string name;  // "mesh0"
    std::vector<Vec3> positions, normals, flatP, flatN;  // flatP/flatN: Expanded only
    std::vector<std::uint32_t> indices;                   // empty: Expanded (drawn as arrays)
    std::size_t vertices() const { return positions.size(); }
    bool operator==(const MeshArrays& o) const {
        return positions == o.positions && normals == o.normals && flatP == o.flatP && flatN == o.flatN && indices == o.indices;
    }
};

MeshArrays meshArrays(const Mesh& mesh, const std::vector<Vec3>& normals, Layout layout) {
    MeshArrays a;
    if (layout == Layout::Expanded) {
        for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
            const Vec3 c = faceCentroid(mesh, f), fn = newellNormal(mesh, f);
            const std::uint32_t b = mesh.faceStart[f], e = mesh.faceStart[f + 1];
            for (std::uint32_t k = b + 1; k + 1 < e; ++k)
                for (std::uint32_t corner : {mesh.corners[b], mesh.corners[k], mesh.corners[k + 1]}) {
                    a.positions.push_back(mesh.positions[corner]);
                    a.normals.push_back(normals[corner]);
                    a.flatP.push_back(c);
                    a.flatN.push_back(fn);
                }
        }
        return a;
    }
    a.positions = mesh.positions;
    a.normals = normals;
    a.indices = gl::triangleIndices(mesh, layout == Layout::ProvokingFan);
    return a;
}

std::string vec3Array(const std::string& name, const std::vector<Vec3>& v) {
    std::string s = fmt::format("const float {}[{}] = {{\n", name, 3 * std::max<std::size_t>(v.size(), 1));
    for (const Vec3& p : v) s += "    " + cf3(p) + ",\n";
    if (v.empty()) s += "    0.0f\n";
    return s + "};\n";
}

std::string indexArray(const std::string& name, const std::vector<std::uint32_t>& idx) {
    std::string s = fmt::format("const unsigned int {}[{}] = {{\n", name, std::max<std::size_t>(idx.size(), 1));
    for (std::size_t i = 0; i < idx.size(); i += 3)
        s += fmt::format("    {}, {}, {},\n", idx[i], idx[i + 1], idx[i + 2]);
    if (idx.empty()) s += "    0\n";
    return s + "};\n";
}

// A 4 × 4 matrix as GL takes it, column after column, a column a line at `indent` + 4 spaces.
std::string matrixLiteral(const Mat4& m, int indent = 4) {
    std::string s = "{";
    for (int c = 0; c < 4; ++c) {
        s += c == 0 ? "" : ",";
        s += '\n';
        s.append(static_cast<std::size_t>(indent) + 4, ' ');
        for (int r = 0; r < 4; ++r) s += (r == 0 ? "" : ", ") + cf(m[c][r]);
    }
    return s + "}";
}

std::string mat3Literal(const Mat3& m) {
    std::string s = "{";
    for (int c = 0; c < 3; ++c) s += (c == 0 ? "" : ", ") + fmt::format("{}, {}, {}", cf(m[c][0]), cf(m[c][1]), cf(m[c][2]));
    return s + "}";
}

// What the object is, for the comment above its drawing: "objects.0: a sphere, material gold".
std::string objectTitle(const Object& o) {
    std::string s = fmt::format("objects.{}", o.source);
    if (!o.shape.empty()) s += ": " + o.shape;
    if (!o.materialName.empty()) s += trf(", material \"{}\"", o.materialName);
    return s;
}

// The transform as the calls it equals (the program multiplies by the matrix itself: GL's own
// glRotatef computes its sines in another order, and would move the edges by a pixel here and there).
std::string transformWords(const Transform& t) {
    if (t.matrix) return tr("the scene's own 4 × 4 matrix");
    std::string s;
    if (t.translate != Vec3(0.0f)) s += fmt::format("glTranslatef({}, {}, {}); ", t.translate.x, t.translate.y, t.translate.z);
    if (t.quaternion) s += fmt::format("(rotation by the quaternion {}, {}, {}, {}) ", (*t.quaternion).x, (*t.quaternion).y, (*t.quaternion).z, (*t.quaternion).w);
    else {
        if (t.rotate.z != 0.0f) s += fmt::format("glRotatef({}, 0, 0, 1); ", t.rotate.z);
        if (t.rotate.y != 0.0f) s += fmt::format("glRotatef({}, 0, 1, 0); ", t.rotate.y);
        if (t.rotate.x != 0.0f) s += fmt::format("glRotatef({}, 1, 0, 0); ", t.rotate.x);
    }
    if (t.scale != Vec3(1.0f)) s += fmt::format("glScalef({}, {}, {}); ", t.scale.x, t.scale.y, t.scale.z);
    if (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

std::string glslProblem(const Scene& scene) {
    std::size_t lights = expandLights(scene.lights).size();
    if (lights > gl::kMaxBlockLights)
        return trf("more than {} lights (the scene has {}, area lights counting as their samples)", gl::kMaxBlockLights, lights);
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
        if (textured(scene.objects[i]))
            return trf("a texture (objects.{}): the exported programs do not carry texels yet; use shadelab render", i);
    return {};
}

// ---- The parts every program shares -----------------------------------------------------------

// The headless path's PNG writer: stored (uncompressed) deflate blocks, so that no library is needed.
const char* const kPngWriter = R"(static unsigned long crc_table[256];

static unsigned long crc(unsigned long c, const unsigned char *p, size_t n) {
    size_t i;
    if (!crc_table[1]) {
        unsigned long k;
        for (k = 0; k < 256; ++k) {
            unsigned long v = k;
            int j;
            for (j = 0; j < 8; ++j) v = v & 1 ? 0xedb88320UL ^ (v >> 1) : v >> 1;
            crc_table[k] = v;
        }
    }
    c ^= 0xffffffffUL;
    for (i = 0; i < n; ++i) c = crc_table[(c ^ p[i]) & 0xff] ^ (c >> 8);
    return c ^ 0xffffffffUL;
}

static void put32(unsigned char *p, unsigned long v) {
    p[0] = (unsigned char)(v >> 24); p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);  p[3] = (unsigned char)v;
}

static void chunk(FILE *f, const char *type, const unsigned char *data, size_t n) {
    unsigned char head[8], tail[4];
    put32(head, (unsigned long)n);
    memcpy(head + 4, type, 4);
    put32(tail, crc(crc(0, head + 4, 4), data, n));
    fwrite(head, 1, 8, f);
    fwrite(data, 1, n, f);
    fwrite(tail, 1, 4, f);
}

static int write_png(const char *path, const unsigned char *rgb, int w, int h) {
    size_t row = 1 + 3 * (size_t)w, raw_n = row * (size_t)h, blocks = raw_n / 65535 + 1, i, at = 0;
    unsigned char *raw = malloc(raw_n), *z = malloc(raw_n + 5 * blocks + 6), ihdr[13];
    unsigned long a = 1, b = 0;
    size_t zn = 0;
    int y;
    FILE *f;
    if (!raw || !z) return 0;
    for (y = 0; y < h; ++y) {
        raw[row * (size_t)y] = 0; /* filter: none */
        memcpy(raw + row * (size_t)y + 1, rgb + 3 * (size_t)w * (size_t)y, 3 * (size_t)w);
    }
    z[zn++] = 0x78; z[zn++] = 0x01;
    for (i = 0; i < blocks; ++i) {
        size_t n = raw_n - at < 65535 ? raw_n - at : 65535;
        z[zn++] = (unsigned char)(i + 1 == blocks);
        z[zn++] = (unsigned char)n; z[zn++] = (unsigned char)(n >> 8);
        z[zn++] = (unsigned char)~n; z[zn++] = (unsigned char)(~n >> 8);
        memcpy(z + zn, raw + at, n);
        zn += n;
        at += n;
    }
    for (i = 0; i < raw_n; ++i) {
        a = (a + raw[i]) % 65521;
        b = (b + a) % 65521;
    }
    put32(z + zn, (b << 16) | a);
    zn += 4;
    put32(ihdr, (unsigned long)w);
    put32(ihdr + 4, (unsigned long)h);
    ihdr[8] = 8; ihdr[9] = 2; ihdr[10] = 0; ihdr[11] = 0; ihdr[12] = 0; /* 8-bit RGB */
    f = fopen(path, "wb");
    if (!f) return 0;
    fwrite("\211PNG\r\n\032\n", 1, 8, f);
    chunk(f, "IHDR", ihdr, 13);
    chunk(f, "IDAT", z, zn);
    chunk(f, "IEND", ihdr, 0);
    free(raw);
    free(z);
    return fclose(f) == 0;
}
)";

// What both programs say first: where they came from, and how to build and run them.
std::string header(const ExportOptions& o, const std::string& what) {
    const std::string& file = o.fileName;
    std::string text = fmt::format("{} — {}\n", file, what);
    if (!o.source.empty()) text += trf("The scene: {}.\n", o.source);
    if (!o.command.empty()) text += trf("Made by: {}\n", o.command);
    text += "\n";
    const std::string windowed = fmt::format("cc {} $(pkg-config --cflags --libs glfw3 gl) -lm -o {}", file, stemOf(file));
    const std::string headless = fmt::format("cc -DHEADLESS=1 {} $(pkg-config --cflags --libs egl gl) -lm -o {}", file, stemOf(file));
    const std::string windowedText = trf("In a window (Esc closes it):\n    {0}\n    ./{1}", windowed, stemOf(file));
    const std::string headlessText =
        trf("Without a window (it writes {0}.png, the bytes `shadelab render` makes on this GL):\n    {1}\n    ./{0}", stemOf(file), headless);
    text += o.headless ? headlessText : windowedText;
    text += '\n';
    text += o.headless ? windowedText : headlessText;
    return comment(text);
}

// The includes and the switch between the two ways to run.
std::string preamble(bool headless) {
    std::string s = fmt::format("#ifndef HEADLESS\n#define HEADLESS {}\n#endif\n\n", headless ? 1 : 0);
    s += "#include <math.h>\n#include <stdio.h>\n#include <stdlib.h>\n#include <string.h>\n\n";
    s += "#define GL_GLEXT_PROTOTYPES 1\n";
    s += "#if HEADLESS\n#include <EGL/egl.h>\n#include <EGL/eglext.h>\n#else\n#define GLFW_INCLUDE_NONE\n#include <GLFW/glfw3.h>\n#endif\n";
    s += "#include <GL/gl.h>\n#include <GL/glext.h>\n";
    return s + "\n";
}

// main(): a window drawn until closed, or (HEADLESS) an EGL pbuffer drawn once, read, box-filtered
// when the scene asks for supersampling, and written as a PNG.
std::string mainFunction(const Scene& scene, const ExportOptions& o, bool core) {
    const int k = scene.render.supersample;
    const bool srgb = scene.render.encoding == Encoding::Srgb;
    std::string s;
    s += "#if HEADLESS\n";
    s += comment(trf("Each pixel is the mean of its SUPERSAMPLE × SUPERSAMPLE samples, as shadelab filters them\n"
                     "(render.supersample: {0} here; the image is drawn {0} times as wide and high).",
                     k));
    if (srgb)
        s += R"(static unsigned long linear_of[256], threshold_of[256]; /* 2^24 x the sRGB decoding of b, of b - 1/2 */

static double decode_srgb(double c) { return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4); }

static unsigned char mean_of(const unsigned char *s, int stride_x, int stride_y) {
    unsigned long sum = 0, q;
    int i, j, b;
    if (!linear_of[255])
        for (b = 0; b < 256; ++b) {
            linear_of[b] = (unsigned long)lround(16777216.0 * decode_srgb(b / 255.0));
            threshold_of[b] = b == 0 ? 0 : (unsigned long)lround(16777216.0 * decode_srgb((b - 0.5) / 255.0));
        }
    for (j = 0; j < SUPERSAMPLE; ++j)
        for (i = 0; i < SUPERSAMPLE; ++i) sum += linear_of[s[j * stride_y + i * stride_x]];
    q = sum / (SUPERSAMPLE * SUPERSAMPLE);
    for (b = 255; b > 0 && threshold_of[b] > q; --b) {}
    return (unsigned char)b;
}
)";
    else
        s += R"(static unsigned char mean_of(const unsigned char *s, int stride_x, int stride_y) {
    unsigned long sum = 0, n = SUPERSAMPLE * SUPERSAMPLE;
    int i, j;
    for (j = 0; j < SUPERSAMPLE; ++j)
        for (i = 0; i < SUPERSAMPLE; ++i) sum += s[j * stride_y + i * stride_x];
    return (unsigned char)((sum + n / 2) / n);
}
)";
    s += "\n";
    s += kPngWriter;
    s += "\nint main(int argc, char **argv) {\n";
    s += "    const char *out = argc > 1 ? argv[1] : \"" + stemOf(o.fileName) + ".png\";\n";
    s += "    const int w = WIDTH * SUPERSAMPLE, h = HEIGHT * SUPERSAMPLE;\n";
    s += "    const EGLint config_wanted[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,\n"
         "                                    EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,\n"
         "                                    EGL_DEPTH_SIZE, 24, EGL_NONE};\n";
    s += "    const EGLint size[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};\n";
    if (core)
        s += "    const EGLint version[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,\n"
             "                              EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};\n";
    s += "    EGLDisplay display;\n    EGLConfig config;\n    EGLint configs = 0;\n    EGLSurface surface;\n    EGLContext context;\n";
    s += "    unsigned char *rgba = malloc((size_t)w * h * 4), *rgb = malloc((size_t)WIDTH * HEIGHT * 3);\n    int x, y, c;\n\n";
    s += comment(tr("EGL without a window system (Mesa's surfaceless platform), else the default display, and a\n"
                    "context made current on a small off-screen pbuffer."),
                 4);
    s += "    display = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);\n";
    s += "    if (display == EGL_NO_DISPLAY || !eglInitialize(display, NULL, NULL)) {\n"
         "        display = eglGetDisplay(EGL_DEFAULT_DISPLAY);\n"
         "        if (!eglInitialize(display, NULL, NULL)) {\n"
         "            fprintf(stderr, \"no EGL display\\n\");\n            return 1;\n        }\n    }\n";
    s += "    if (!rgba || !rgb || !eglBindAPI(EGL_OPENGL_API) || !eglChooseConfig(display, config_wanted, &config, 1, &configs) ||\n"
         "        configs < 1) {\n        fprintf(stderr, \"no EGL configuration for OpenGL with a pbuffer\\n\");\n        return 1;\n    }\n";
    s += "    surface = eglCreatePbufferSurface(display, config, size);\n";
    s += fmt::format("    context = eglCreateContext(display, config, EGL_NO_CONTEXT, {});\n", core ? "version" : "NULL");
    s += "    if (surface == EGL_NO_SURFACE || context == EGL_NO_CONTEXT || !eglMakeCurrent(display, surface, surface, context)) {\n"
         "        fprintf(stderr, \"no OpenGL context (EGL error 0x%04x)\\n\", (unsigned)eglGetError());\n        return 1;\n    }\n";
    s += comment(tr("The image is drawn into a frame buffer object of 8-bit RGBA and a 24-bit depth buffer, as shadelab draws\n"
                    "(a pbuffer's own format may round colours differently)."),
                 4);
    s += "    {\n        GLuint framebuffer, colour, depth;\n"
         "        glGenFramebuffers(1, &framebuffer);\n        glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);\n"
         "        glGenRenderbuffers(1, &colour);\n        glBindRenderbuffer(GL_RENDERBUFFER, colour);\n"
         "        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);\n"
         "        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);\n"
         "        glGenRenderbuffers(1, &depth);\n        glBindRenderbuffer(GL_RENDERBUFFER, depth);\n"
         "        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);\n"
         "        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);\n"
         "        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {\n"
         "            fprintf(stderr, \"no %dx%d frame buffer\\n\", w, h);\n            return 1;\n        }\n    }\n";
    s += "    glViewport(0, 0, w, h);\n";
    s += "    setup();\n    draw_scene();\n    glFinish();\n";
    s += "    if (glGetError() != GL_NO_ERROR) {\n        fprintf(stderr, \"a GL error in drawing\\n\");\n        return 1;\n    }\n\n";
    s += comment(tr("GL's rows go up from the bottom, a PNG's down from the top."), 4);
    s += "    glPixelStorei(GL_PACK_ALIGNMENT, 1);\n    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba);\n";
    s += "    for (y = 0; y < HEIGHT; ++y)\n        for (x = 0; x < WIDTH; ++x)\n            for (c = 0; c < 3; ++c) {\n";
    s += "                const unsigned char *s = rgba + 4 * ((size_t)(h - 1 - SUPERSAMPLE * y) * w + (size_t)SUPERSAMPLE * x) + c;\n"
         "                rgb[3 * ((size_t)y * WIDTH + x) + c] = mean_of(s, 4, -4 * w);\n";
    s += "            }\n";
    s += "    if (!write_png(out, rgb, WIDTH, HEIGHT)) {\n        fprintf(stderr, \"cannot write %s\\n\", out);\n        return 1;\n    }\n";
    s += "    printf(\"%s: %dx%d\\n\", out, WIDTH, HEIGHT);\n";
    s += "    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);\n    eglTerminate(display);\n";
    s += "    free(rgba);\n    free(rgb);\n    return 0;\n}\n";
    s += "#else\n";
    s += "static void on_key(GLFWwindow *window, int key, int scancode, int action, int mods) {\n"
         "    (void)scancode;\n    (void)mods;\n"
         "    if (key == GLFW_KEY_ESCAPE && action == GLFW_PRESS) glfwSetWindowShouldClose(window, GLFW_TRUE);\n}\n\n";
    s += "int main(void) {\n    GLFWwindow *window;\n";
    s += "    if (!glfwInit()) {\n        fprintf(stderr, \"GLFW cannot start\\n\");\n        return 1;\n    }\n";
    if (core)
        s += "    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);\n    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);\n"
             "    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);\n    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);\n";
    s += "    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);\n";
    s += fmt::format("    window = glfwCreateWindow(WIDTH, HEIGHT, \"{}\", NULL, NULL);\n", stemOf(o.fileName));
    s += "    if (!window) {\n        fprintf(stderr, \"no window with this OpenGL\\n\");\n        glfwTerminate();\n        return 1;\n    }\n";
    s += "    glfwMakeContextCurrent(window);\n    glfwSetKeyCallback(window, on_key);\n    setup();\n";
    s += "    while (!glfwWindowShouldClose(window)) {\n        int fw, fh;\n"
         "        glfwGetFramebufferSize(window, &fw, &fh);\n        glViewport(0, 0, fw, fh);\n"
         "        draw_scene();\n        glfwSwapBuffers(window);\n        glfwWaitEvents();\n    }\n";
    s += "    glfwDestroyWindow(window);\n    glfwTerminate();\n    return 0;\n}\n#endif\n";
    return s;
}

// The meshes the objects draw, each once (objects that share a mesh and layout share its arrays).
struct MeshTable {
    std::vector<MeshArrays> meshes;
    std::vector<std::size_t> ofObject;  // index into meshes, per object
};

MeshTable meshTable(const Scene& scene) {
    MeshTable t;
    NormalCache cache;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& o = scene.objects[i];
        const std::vector<Vec3>& normals = o.mesh.normals.size() == o.mesh.positions.size()
                                               ? o.mesh.normals
                                               : cache.normalsFor(i, o.mesh, scene.render.normalWeighting);
        MeshArrays a = meshArrays(o.mesh, normals, layoutFor(scene, o));
        const auto it = std::find(t.meshes.begin(), t.meshes.end(), a);
        if (it != t.meshes.end()) {
            t.ofObject.push_back(static_cast<std::size_t>(it - t.meshes.begin()));
            continue;
        }
        a.name = fmt::format("mesh{}", t.meshes.size());
        t.ofObject.push_back(t.meshes.size());
        t.meshes.push_back(std::move(a));
    }
    return t;
}

std::string meshDeclarations(const MeshTable& t) {
    std::string s;
    for (const MeshArrays& m : t.meshes) {
        s += fmt::format("extern const float {0}_positions[], {0}_normals[];\n", m.name);
        if (!m.flatP.empty()) s += fmt::format("extern const float {0}_face_points[], {0}_face_normals[];\n", m.name);
        if (!m.indices.empty()) s += fmt::format("extern const unsigned int {}_triangles[];\n", m.name);
    }
    return s;
}

std::string meshDefinitions(const Scene& scene, const MeshTable& t) {
    std::string s = comment(tr("The meshes: each vertex's position and normal (x, y, z) in object space, and each triangle's\n"
                               "three vertices. Normals the scene file did not give are eq. 10.9's, as shadelab computes them."));
    for (std::size_t m = 0; m < t.meshes.size(); ++m) {
        const MeshArrays& a = t.meshes[m];
        std::string users;
        for (std::size_t i = 0; i < t.ofObject.size(); ++i)
            if (t.ofObject[i] == m) {
                if (!users.empty()) users += ", ";
                users += objectTitle(scene.objects[i]);
            }
        s += '\n';
        s += comment(trf("{}: {} vertices, {} triangles ({})", a.name, a.vertices(),
                         a.indices.empty() ? a.vertices() / 3 : a.indices.size() / 3, users));
        s += vec3Array(a.name + "_positions", a.positions);
        s += vec3Array(a.name + "_normals", a.normals);
        if (!a.flatP.empty()) {
            s += vec3Array(a.name + "_face_points", a.flatP);
            s += vec3Array(a.name + "_face_normals", a.flatN);
        }
        if (!a.indices.empty()) s += indexArray(a.name + "_triangles", a.indices);
    }
    return s;
}

// In place of the meshes' numbers (ExportOptions::meshes false): what they are.
std::string meshesLeftOut(const MeshTable& t) {
    std::size_t vertices = 0, triangles = 0;
    for (const MeshArrays& m : t.meshes) {
        vertices += m.vertices();
        triangles += m.indices.empty() ? m.vertices() / 3 : m.indices.size() / 3;
    }
    return comment(trf("… and the meshes' numbers ({} vertices, {} triangles): in the whole program (Copy, Save)", vertices, triangles));
}

std::string sizeConstants(const Scene& scene) {
    return fmt::format("enum {{ WIDTH = {}, HEIGHT = {}, SUPERSAMPLE = {} }};\n\n", scene.image.width, scene.image.height,
                       scene.render.supersample);
}

// The clear colour: the background's bytes, so that GL clears to exactly them.
std::string clearColour(const Scene& scene, bool srgb) {
    unsigned char bg[3];
    for (int c = 0; c < 3; ++c) bg[c] = toByte(scene.image.background[c], srgb);
    return fmt::format("    glClearColor({} / 255.0f, {} / 255.0f, {} / 255.0f, 1.0f);\n", bg[0], bg[1], bg[2]);
}

std::string cameraComment(const Scene& scene, int W, int H) {
    const Camera& c = scene.camera;
    const float aspect = static_cast<float>(W) / static_cast<float>(H);
    const double top = c.nearPlane * std::tan(glm::radians(static_cast<double>(c.fovY)) / 2.0);
    return trf("The camera. The projection is gluPerspective({}, {}/{}, {}, {}), that is\n"
               "glFrustum({:.6g}, {:.6g}, {:.6g}, {:.6g}, {}, {}); the view is gluLookAt(eye {}, {}, {}; target {}, {}, {}; up {}, {}, {}).\n"
               "They are given here as the matrices shadelab computes, so that every edge falls where it does there.",
               c.fovY, W, H, c.nearPlane, c.farPlane, -top * aspect, top * aspect, -top, top, c.nearPlane, c.farPlane, c.eye.x,
               c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z);
}

// ---- The fixed-function program -------------------------------------------------------------

std::string lightCalls(const Scene& scene) {
    const std::vector<PunctualLight> lights = expandLights(scene.lights);
    std::string s;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const PunctualLight& l = lights[i];
        const std::string id = fmt::format("GL_LIGHT{}", i);
        std::string what;
        switch (l.type) {
            case PunctualLight::Type::Directional: what = tr("a directional light (the sun: parallel rays)"); break;
            case PunctualLight::Type::Point: what = tr("a point light"); break;
            case PunctualLight::Type::Spot: what = l.hasCone ? tr("a spotlight") : tr("a spotlight without a cone (cutoff 180°)"); break;
        }
        if (l.sample >= 0) what += trf(", sample {} of the area light lights.{}", l.sample, l.source);
        else what += fmt::format(" (lights.{})", l.source);
        s += '\n';
        s += comment(fmt::format("{}: {}.", id, what), 4);
        s += fmt::format("    glEnable({});\n", id);
        s += "    {\n";
        s += fmt::format("        const GLfloat ia[4] = {}, id[4] = {}, is[4] = {};\n", cf4(l.color.ia), cf4(l.color.id), cf4(l.color.is));
        s += fmt::format("        glLightfv({}, GL_AMBIENT, ia);   /* {} */\n", id, tr("Ia: the light's share of the ambient light"));
        s += fmt::format("        glLightfv({}, GL_DIFFUSE, id);   /* {} */\n", id, tr("Id: what diffuse reflection (Kd) reflects"));
        s += fmt::format("        glLightfv({}, GL_SPECULAR, is);  /* {} */\n", id, tr("Is: what the highlight (Ks) reflects"));
        if (l.type == PunctualLight::Type::Directional) {
            s += fmt::format("        {{\n            const GLfloat towards[4] = {{{}, {}, {}, 0.0f}};\n", cf(-l.direction.x),
                             cf(-l.direction.y), cf(-l.direction.z));
            s += comment(tr("w = 0: a direction, towards the light; GL transforms it by the modelview matrix now,\n"
                            "so it is given in world space while the camera's matrix is loaded."),
                         12);
            s += fmt::format("            glLightfv({}, GL_POSITION, towards);\n        }}\n", id);
            s += fmt::format("        glLightf({}, GL_SPOT_CUTOFF, 180.0f);\n", id);
        } else {
            s += fmt::format("        {{\n            const GLfloat position[4] = {{{}, 1.0f}};\n", cf3(l.position));
            s += comment(tr("w = 1: a position in world space (transformed by the camera's matrix, loaded now); w = 0 would make\n"
                            "a directional light, (x, y, z) pointing towards it and no attenuation."),
                         12);
            s += fmt::format("            glLightfv({}, GL_POSITION, position);\n        }}\n", id);
            std::string att = trf("f_att = 1 / (a + b·D + c·D²) (eq. 10.6): a = {}, b = {}, c = {}.", l.attenuation.a, l.attenuation.b,
                                  l.attenuation.c);
            if (l.attenuation.b == 0.0f && l.attenuation.c == 0.0f) {
                att += ' ';
                att += tr("(b = c = 0: no fall-off with the distance D)");
            }
            s += comment(att, 8);
            s += fmt::format("        glLightf({}, GL_CONSTANT_ATTENUATION, {});   /* a */\n", id, cf(l.attenuation.a));
            s += fmt::format("        glLightf({}, GL_LINEAR_ATTENUATION, {});     /* b */\n", id, cf(l.attenuation.b));
            s += fmt::format("        glLightf({}, GL_QUADRATIC_ATTENUATION, {});  /* c */\n", id, cf(l.attenuation.c));
            if (l.type == PunctualLight::Type::Spot && l.hasCone) {
                const float cutoff = l.cutoff;
                s += fmt::format("        {{\n            const GLfloat axis[3] = {{{}}};\n", cf3(l.direction));
                s += comment(trf("The spotlight: its axis S, its cutoff ({}°, the half-angle between the axis and the cone's edge) and\n"
                                 "its exponent ({}): f_spot = (−L·S)^exponent inside the cone, 0 outside.",
                                 cutoff, l.exponent),
                             12);
                s += fmt::format("            glLightfv({}, GL_SPOT_DIRECTION, axis);\n        }}\n", id);
                s += fmt::format("        glLightf({}, GL_SPOT_CUTOFF, {});\n", id, cf(cutoff));
                s += fmt::format("        glLightf({}, GL_SPOT_EXPONENT, {});\n", id, cf(l.exponent));
            } else {
                s += fmt::format("        glLightf({}, GL_SPOT_CUTOFF, 180.0f);  /* {} */\n", id, tr("no cone: light every way"));
            }
        }
        s += "    }\n";
    }
    return s;
}

std::string fixedProgram(const Scene& scene, const ExportOptions& o) {
    const Scene samples = scene.render.supersample > 1 ? samplesScene(scene) : scene;
    const int W = samples.image.width, H = samples.image.height;
    const MeshTable meshes = meshTable(scene);
    std::string s = header(o, tr("the scene drawn with OpenGL's fixed-function pipeline (glLight, glMaterial, glShadeModel)"));
    s += comment(tr("How to read it: setup() gives GL the lighting model once; draw_scene() loads the camera, places the\n"
                    "lights, and draws each object with its material and shading model. GL then lights every vertex\n"
                    "with its form of eq. 10.7, I = Ke + Ka·A + Σ f_att·f_spot·(Ka·Ia + Kd·Id·max(N·L, 0) + Ks·Is·max(N·H, 0)^n):\n"
                    "the chapter's terms, with the surface's own light Ke, the global ambient A, the spotlight's f_spot, and\n"
                    "Blinn's halfway vector H = (L + V)/|L + V| in place of R·V (a like highlight wants an n about 4 times as\n"
                    "large). It clamps I to [0, 1] and fills each triangle (GL_SMOOTH: Gouraud's interpolation; GL_FLAT: one\n"
                    "colour). Matrices are given column after column, a column a line, as GL takes them."));
    s += '\n';
    s += preamble(o.headless);
    s += sizeConstants(scene);
    s += meshDeclarations(meshes) + "\n";

    // setup()
    s += comment(tr("The lighting model (glLightModel) and the state every frame shares.")) + "static void setup(void) {\n";
    s += fmt::format("    const GLfloat global_ambient[4] = {};\n", cf4(scene.ambient));
    s += fmt::format("    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, global_ambient);  /* {} */\n", tr("A: the global ambient light, Ka·A"));
    s += fmt::format("    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, {});  /* {} */\n",
                     scene.render.viewer == Viewer::Local ? "GL_TRUE" : "GL_FALSE",
                     scene.render.viewer == Viewer::Local ? tr("V from each point to the eye (GL_FALSE: V = (0, 0, 1) in eye space for every point); it changes the specular term alone") : tr("one V for every point (an infinite viewer)"));
    s += fmt::format("    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, {});  /* {} */\n", scene.render.twoSided ? "GL_TRUE" : "GL_FALSE",
                     scene.render.twoSided ? tr("back faces lit with their own normal, −N") : tr("one-sided: a back face is lit with the front's normal N"));
    s += "    glEnable(GL_LIGHTING);\n";
    s += fmt::format("    glEnable(GL_NORMALIZE);  /* {} */\n", tr("unit normals after scaling"));
    s += "    glEnable(GL_DEPTH_TEST);\n    glDepthFunc(GL_LESS);\n";
    if (scene.render.cullBackfaces) s += fmt::format("    glEnable(GL_CULL_FACE);  /* {} */\n    glCullFace(GL_BACK);\n", tr("back faces are not drawn"));
    else s += "    glDisable(GL_CULL_FACE);\n";
    s += "    glEnableClientState(GL_VERTEX_ARRAY);\n    glEnableClientState(GL_NORMAL_ARRAY);\n}\n\n";

    // draw_scene()
    s += comment(tr("One frame.")) + "static void draw_scene(void) {\n";
    s += clearColour(scene, false);
    s += "    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);\n\n";
    s += comment(cameraComment(scene, scene.image.width, scene.image.height), 4);
    s += "    {\n        static const GLfloat projection[16] = " +
         matrixLiteral(projectionMatrix(samples.camera, static_cast<float>(W) / static_cast<float>(H)), 8) + ";\n";
    s += "        static const GLfloat view[16] = " + matrixLiteral(viewMatrix(samples.camera), 8) + ";\n";
    s += "        glMatrixMode(GL_PROJECTION);\n        glLoadMatrixf(projection);\n";
    s += "        glMatrixMode(GL_MODELVIEW);\n        glLoadMatrixf(view);\n    }\n\n";
    s += comment(tr("The lights, placed while the modelview matrix holds the camera alone: GL keeps their positions\n"
                    "and directions in eye space."),
                 4);
    s += lightCalls(scene);

    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& obj = scene.objects[i];
        const Material& m = obj.material;
        const MeshArrays& mesh = meshes.meshes[meshes.ofObject[i]];
        const bool lambert = obj.reflection.value_or(scene.render.reflection) == ReflectionModel::Lambert;
        const bool flat = obj.shading.value_or(scene.render.shading) == ShadingMode::Flat;
        s += '\n';
        s += comment(objectTitle(obj), 4) + "    {\n";
        if (i == 0)
            s += comment(tr("Fig 10-38: the material's Ka, Kd and Ks (each R, G, B) meet the light's Ia, Id and Is colour by\n"
                            "colour — Ka_R·Ia_R, Kd_G·Id_G, … — not as a matrix product."),
                         8);
        s += fmt::format("        const GLfloat ka[4] = {}, kd[4] = {}, ks[4] = {}, ke[4] = {};\n", cf4(m.ka), cf4(m.kd),
                         cf4(lambert ? Rgb(0.0f) : m.ks), cf4(m.ke));
        s += fmt::format("        glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, ka);   /* {} */\n", tr("Ka: the ambient reflection coefficient"));
        s += fmt::format("        glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, kd);   /* {} */\n", tr("Kd: the diffuse reflection coefficient"));
        s += fmt::format("        glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, ks);  /* {} */\n",
                         lambert ? tr("Ks = 0: Lambert's model, no highlight") : tr("Ks: the specular reflection coefficient"));
        s += fmt::format("        glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, ke);  /* {} */\n", tr("Ke: the surface's own light"));
        s += fmt::format("        glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, {});  /* {} */\n", cf(m.shininess), tr("n: the shininess (the highlight's exponent)"));
        s += fmt::format("        glShadeModel({});  /* {} */\n", flat ? "GL_FLAT" : "GL_SMOOTH",
                         flat ? tr("flat: each triangle the colour GL lit at its last (provoking) vertex, with that vertex's normal (the chapter lights the face's centroid)")
                              : tr("Gouraud: each vertex lit, highlight and spotlight cone included, and the colours interpolated across"));
        const Mat4 model = modelMatrix(obj.transform);
        const bool identity = model == Mat4(1.0f);
        if (mirrors(model)) s += fmt::format("        glFrontFace(GL_CW);  /* {} */\n", tr("the matrix mirrors: front faces turn clockwise"));
        if (!identity) {
            const std::string words = transformWords(obj.transform);
            s += std::string("        glPushMatrix();  /* ") + tr("the camera's matrix is kept for the next object") + " */\n";
            s += "        {\n";
            if (!words.empty()) s += comment(trf("The object's transform, as this matrix: {}", words), 12);
            s += "            static const GLfloat model[16] = " + matrixLiteral(model, 12) + ";\n";
            s += "            glMultMatrixf(model);\n        }\n";
        }
        s += fmt::format("        glVertexPointer(3, GL_FLOAT, 0, {}_positions);\n", mesh.name);
        s += fmt::format("        glNormalPointer(GL_FLOAT, 0, {}_normals);\n", mesh.name);
        s += fmt::format("        glDrawElements(GL_TRIANGLES, {}, GL_UNSIGNED_INT, {}_triangles);\n", mesh.indices.size(), mesh.name);
        if (!identity) s += "        glPopMatrix();\n";
        if (mirrors(model)) s += "        glFrontFace(GL_CCW);\n";
        s += "    }\n";
    }
    s += "}\n\n";
    s += mainFunction(scene, o, false);
    s += '\n';
    s += o.meshes ? meshDefinitions(scene, meshes) : meshesLeftOut(meshes);
    return s;
}

// ---- The GLSL program -----------------------------------------------------------------------

enum Attribute { kPosition = 0, kNormal = 1, kFlatP = 2, kFlatN = 3 };

std::string glslProgram(const Scene& scene, const ExportOptions& o) {
    const Scene samples = scene.render.supersample > 1 ? samplesScene(scene) : scene;
    const int W = samples.image.width, H = samples.image.height;
    const bool srgb = scene.render.encoding == Encoding::Srgb;
    const MeshTable meshes = meshTable(scene);
    const std::vector<PunctualLight> lights = expandLights(scene.lights);
    std::string lightTypes, lightColors;
    gl::lightLetters(lights, lightTypes, lightColors);
    // Shadows as the gl backend draws them: a shadow map for each light that casts one, its layers
    // in one texture array, over the sphere round every object's box.
    std::vector<int> shadowLayers(lights.size(), -1);
    int layers = 0, shadowSize = 0;
    if (scene.render.shadows) shadowLayers = gl::ShadowMaps::assignLayers(lights, layers, shadowSize);
    const bool withShadows = scene.render.shadows && layers > 0;
    Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    bool anyCaster = false;
    for (const Object& obj : scene.objects) {
        if (obj.mesh.triangleCount() == 0) continue;
        anyCaster = true;
        Vec3 olo = obj.mesh.positions.empty() ? Vec3(0.0f) : obj.mesh.positions[0], ohi = olo;
        for (const Vec3& p : obj.mesh.positions) {
            olo = glm::min(olo, p);
            ohi = glm::max(ohi, p);
        }
        const Mat4 model = modelMatrix(obj.transform);
        for (int k = 0; k < 8; ++k) {
            const Vec3 corner((k & 1) ? ohi.x : olo.x, (k & 2) ? ohi.y : olo.y, (k & 4) ? ohi.z : olo.z);
            const Vec3 w = Vec3(model * Vec4(corner, 1.0f));
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        }
    }
    if (!anyCaster) lo = hi = Vec3(0.0f);
    const Vec3 shadowCentre = 0.5f * (lo + hi);
    float shadowRadius = 0.5f * glm::length(hi - lo);
    if (!(shadowRadius > 0.0f) || !std::isfinite(shadowRadius)) shadowRadius = 1.0f;

    // One program per distinct choice, in the order the objects first need them.
    std::vector<gl::ProgramChoice> choices;
    std::vector<std::size_t> programOf;
    auto same = [](const gl::ProgramChoice& a, const gl::ProgramChoice& b) {
        return std::tie(a.shading, a.reflection.model, a.reflection.microfacet.distribution, a.reflection.microfacet.geometry,
                        a.twoSided, a.localViewer, a.srgb, a.centroid, a.lightTypes, a.lightColors, a.positiveShininess) ==
               std::tie(b.shading, b.reflection.model, b.reflection.microfacet.distribution, b.reflection.microfacet.geometry,
                        b.twoSided, b.localViewer, b.srgb, b.centroid, b.lightTypes, b.lightColors, b.positiveShininess);
    };
    for (const Object& obj : scene.objects) {
        gl::ProgramChoice c;
        c.shading = obj.shading.value_or(scene.render.shading);
        c.reflection = Reflection{obj.reflection.value_or(scene.render.reflection), obj.microfacet.value_or(scene.render.microfacet)};
        c.twoSided = scene.render.twoSided;
        c.localViewer = scene.render.viewer == Viewer::Local;
        c.srgb = srgb;
        c.centroid = layoutFor(scene, obj) == Layout::Expanded;
        c.lightTypes = lightTypes;
        c.lightColors = lightColors;
        c.positiveShininess = obj.material.shininess > 0.0f;
        c.shadows = withShadows;
        const auto it = std::find_if(choices.begin(), choices.end(), [&](const gl::ProgramChoice& x) { return same(x, c); });
        programOf.push_back(static_cast<std::size_t>(it - choices.begin()));
        if (it == choices.end()) choices.push_back(c);
    }

    std::string s = header(o, tr("the scene drawn with OpenGL 3.3 and shadelab's GLSL shaders"));
    s += comment(tr("How to read it: the shaders below are shadelab's own, specialized for this scene (the #if branches\n"
                    "it does not take are left out; its lights' types and its reflection model are constants in\n"
                    "shadeAll). The C part gives them the camera, the lights (a uniform block, 6 vec4 a light) and each\n"
                    "object's material, and draws the triangles."));
    s += '\n';
    s += preamble(o.headless);
    s += sizeConstants(scene);
    s += meshDeclarations(meshes) + "\n";

    for (std::size_t p = 0; p < choices.size(); ++p) {
        const gl::ProgramText text = gl::programText(choices[p]);
        const std::map<std::string, long> defs = definesOf(text.defines);
        const gl::ProgramChoice& c = choices[p];
        std::string used;
        for (std::size_t i = 0; i < programOf.size(); ++i)
            if (programOf[i] == p) used += (used.empty() ? "" : ", ") + fmt::format("objects.{}", i);
        s += comment(trf("Program {}: {} shading, the {} model ({}).", p, toString(c.shading), toString(c.reflection.model), used));
        for (const auto& [stage, body] : {std::pair{"vertex", gl::kGlsl_shade_vert}, std::pair{"fragment", gl::kGlsl_shade_frag}}) {
            const std::string src = pruneFunctions(resolveConditionals(gl::stageSource(body, text, "#version 330 core\n"), defs));
            // One string a line (glShaderSource joins them): C99 promises string literals of 4095
            // characters, not a whole shader's.
            s += fmt::format("static const char *const program{}_{}[] = {{\n", p, stage);
            std::size_t b = 0;
            for (std::size_t e; (e = src.find('\n', b)) != std::string::npos; b = e + 1) s += cString(src.substr(b, e - b));
            if (b < src.size()) s += cString(src.substr(b));
            s += "};\n\n";
        }
    }

    // The light block: what packLight writes, light by light.
    std::vector<float> data;
    for (std::size_t i = 0; i < lights.size(); ++i) gl::packLight(lights[i], data, shadowLayers[i]);
    if (data.empty()) data.assign(24, 0.0f);
    s += comment(tr("The lights as the shaders read them (lighting.glsl's blockLight), in world space, where these shaders\n"
                    "light (the fixed-function pipeline lights in eye space; the result is the same): 6 vec4 a light —\n"
                    "position and type, direction (S) and cos(cutoff), Ia and whether it has a cone, Id and the\n"
                    "spot exponent, Is and its shadow map's first layer, and the attenuation a, b, c (eq. 10.6)."));
    s += fmt::format("static const float light_block[{}] = {{\n", data.size());
    for (std::size_t i = 0; i < data.size(); i += 24) {
        const PunctualLight& l = lights.empty() ? PunctualLight{} : lights[i / 24];
        if (!lights.empty()) {
            const char* type = l.type == PunctualLight::Type::Directional ? "directional" : l.type == PunctualLight::Type::Spot ? "spot" : "point";
            s += comment(l.sample >= 0 ? fmt::format("{} (lights.{}, sample {})", type, l.source, l.sample)
                                       : fmt::format("{} (lights.{})", type, l.source),
                         4);
        }
        for (std::size_t k = 0; k < 24; k += 4)
            s += fmt::format("    {}, {}, {}, {},\n", cf(data[i + k]), cf(data[i + k + 1]), cf(data[i + k + 2]), cf(data[i + k + 3]));
    }
    s += "};\n\n";

    // Objects, and their model matrices (the shadow pass draws them too).
    s += "struct object {\n    GLuint program, vao;\n    GLsizei count;\n    int indexed;\n};\n";
    s += fmt::format("static struct object objects[{}];\n", std::max<std::size_t>(scene.objects.size(), 1));
    s += fmt::format("static const GLfloat object_models[{}][16] = {{", std::max<std::size_t>(scene.objects.size(), 1));
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        if (i) s += ", ";
        s += matrixLiteral(modelMatrix(scene.objects[i].transform), 0);
    }
    if (scene.objects.empty()) s += "{0}";
    s += "};\n\n";

    std::vector<gl::ShadowLayerView> views;
    if (withShadows) {
        for (std::size_t i = 0; i < lights.size(); ++i)
            if (shadowLayers[i] >= 0)
                for (const gl::ShadowLayerView& v : gl::shadowLayerViews(lights[i], shadowLayers[i], shadowCentre, shadowRadius)) views.push_back(v);
        s += comment(trf("Shadows (render.shadows), as shadelab's gl backend draws them: each light that casts one has a\n"
                         "shadow map, the distance from the light to the nearest surface in each direction (six {0}×{0}\n"
                         "layers round a point light, the faces of a cube; one for a directional light), {1} layers in all.\n"
                         "A point is in shadow where it is farther from the light than what the map holds.",
                         shadowSize, layers));
        for (const auto& [stage, body] : {std::pair{"vertex", gl::kGlsl_shadow_vert}, std::pair{"fragment", gl::kGlsl_shadow_frag}}) {
            const std::string src = pruneFunctions(resolveConditionals(gl::stageSource(body, {}, "#version 330 core\n"), {}));
            s += fmt::format("static const char *const shadow_{}[] = {{\n", stage);
            std::size_t b = 0;
            for (std::size_t e; (e = src.find('\n', b)) != std::string::npos; b = e + 1) s += cString(src.substr(b, e - b));
            s += "};\n\n";
        }
        s += fmt::format("enum {{ SHADOW_SIZE = {}, SHADOW_LAYERS = {}, SHADOW_VIEWS = {} }};\n", shadowSize, layers, views.size());
        s += "struct shadow_view {\n    int layer;\n    GLfloat clip[16], origin[3], axis[3];\n    int directional;\n};\n";
        s += fmt::format("static const struct shadow_view shadow_views[{}] = {{\n", views.size());
        for (const gl::ShadowLayerView& v : views)
            s += fmt::format("    {{{}, {}, {{{}}}, {{{}}}, {}}},\n", v.layer, matrixLiteral(v.clip, 4), cf3(v.origin), cf3(v.axis), v.directional ? 1 : 0);
        s += "};\nstatic GLuint shadow_maps;\n\n";
    }
    s += R"(static GLuint compile(GLenum stage, const char *const *lines, GLsizei count) {
    GLuint shader = glCreateShader(stage);
    GLint ok = 0;
    glShaderSource(shader, count, lines, NULL);
    glCompileShader(shader);
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetShaderInfoLog(shader, sizeof log, NULL, log);
        fprintf(stderr, "a shader does not compile: %s\n", log);
        exit(1);
    }
    return shader;
}

static GLuint link(const char *const *vertex, GLsizei vertex_lines, const char *const *fragment, GLsizei fragment_lines) {
    GLuint program = glCreateProgram();
    GLint ok = 0;
    glAttachShader(program, compile(GL_VERTEX_SHADER, vertex, vertex_lines));
    glAttachShader(program, compile(GL_FRAGMENT_SHADER, fragment, fragment_lines));
    glBindAttribLocation(program, 0, "aPosition");
    glBindAttribLocation(program, 1, "aNormal");
    glBindAttribLocation(program, 2, "aFlatP");
    glBindAttribLocation(program, 3, "aFlatN");
    glBindFragDataLocation(program, 0, "fragColor");
    glLinkProgram(program);
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetProgramInfoLog(program, sizeof log, NULL, log);
        fprintf(stderr, "the program does not link: %s\n", log);
        exit(1);
    }
    if (glGetUniformBlockIndex(program, "LightBlock") != GL_INVALID_INDEX)
        glUniformBlockBinding(program, glGetUniformBlockIndex(program, "LightBlock"), 0);
    return program;
}

/* One vertex attribute from a client array, copied into a buffer of the bound vertex array. */
static void attribute(GLuint index, const float *data, GLsizei vertices) {
    GLuint buffer;
    glGenBuffers(1, &buffer);
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(3 * sizeof(float) * (size_t)vertices), data, GL_STATIC_DRAW);
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, 3, GL_FLOAT, GL_FALSE, 0, NULL);
}

#define LINES(a) ((GLsizei)(sizeof a / sizeof a[0]))

static void set3(GLuint program, const char *name, float x, float y, float z) {
    glUniform3f(glGetUniformLocation(program, name), x, y, z);
}

)";
    // The material as the shaders take it, formed from the light's colours here.
    if (!lights.empty()) {
        s += comment(tr("Each light's Ia, Id and Is, for the material's products below."));
        s += fmt::format("enum {{ LIGHTS = {} }};\nstatic const GLfloat light_colours[LIGHTS][3][3] = {{\n", lights.size());
        for (const PunctualLight& l : lights)
            s += fmt::format("    {{{{{}}}, {{{}}}, {{{}}}}},\n", cf3(Vec3(l.color.ia.r, l.color.ia.g, l.color.ia.b)),
                             cf3(Vec3(l.color.id.r, l.color.id.g, l.color.id.b)), cf3(Vec3(l.color.is.r, l.color.is.g, l.color.is.b)));
        s += "};\n\n";
    }
    s += comment(tr("An object's material for program p: Ka, Kd, Ks, Ke, n and the roughness, and what the shaders read of\n"
                    "them — Ka·Ia, Kd·Id and Ks·Is of each light, and Ke + Ka·A — formed here once for the object."));
    s += "static void set_material(GLuint p, const GLfloat ka[3], const GLfloat kd[3], const GLfloat ks[3], const GLfloat ke[3],\n"
         "                         const GLfloat ambient[3], GLfloat n, GLfloat roughness) {\n";
    if (!lights.empty()) s += "    GLfloat products[3 * LIGHTS][4];\n    int i, c;\n";
    s += "    glUniform3fv(glGetUniformLocation(p, \"uMaterial.ka\"), 1, ka);\n"
         "    glUniform3fv(glGetUniformLocation(p, \"uMaterial.kd\"), 1, kd);\n"
         "    glUniform3fv(glGetUniformLocation(p, \"uMaterial.ks\"), 1, ks);\n"
         "    glUniform3fv(glGetUniformLocation(p, \"uMaterial.ke\"), 1, ke);\n";
    s += fmt::format("    glUniform1f(glGetUniformLocation(p, \"uMaterial.shininess\"), n);  /* {} */\n", tr("n: the shininess (the highlight's exponent)"));
    s += "    glUniform1f(glGetUniformLocation(p, \"uMaterial.roughness\"), roughness);\n";
    if (!lights.empty())
        s += "    for (i = 0; i < LIGHTS; ++i)\n        for (c = 0; c < 4; ++c) {\n"
             "            products[3 * i + 0][c] = c < 3 ? ka[c] * light_colours[i][0][c] : 0.0f;  /* Ka·Ia */\n"
             "            products[3 * i + 1][c] = c < 3 ? kd[c] * light_colours[i][1][c] : 0.0f;  /* Kd·Id */\n"
             "            products[3 * i + 2][c] = c < 3 ? ks[c] * light_colours[i][2][c] : 0.0f;  /* Ks·Is */\n"
             "        }\n"
             "    glUniform4fv(glGetUniformLocation(p, \"uLightProducts\"), 3 * LIGHTS, products[0]);\n";
    s += "    glUniform3f(glGetUniformLocation(p, \"uBase\"), ke[0] + ka[0] * ambient[0], ke[1] + ka[1] * ambient[1], ke[2] + ka[2] * ambient[2]);  /* Ke + Ka·A */\n"
         "}\n\n";
    if (withShadows) {
        s += comment(tr("Draws every shadow map layer once (the scene does not move), then gives back the frame buffer."));
        s += fmt::format(R"(static void draw_shadow_maps(void) {{
    const GLfloat nothing[4] = {{{}, 0.0f, 0.0f, 1.0f}};  /* {} */
    GLuint program = link(shadow_vertex, LINES(shadow_vertex), shadow_fragment, LINES(shadow_fragment)), framebuffer, depth;
    GLint before, viewport[4];
    int v, k;
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &before);
    glGetIntegerv(GL_VIEWPORT, viewport);
    glGenTextures(1, &shadow_maps);
    glBindTexture(GL_TEXTURE_2D_ARRAY, shadow_maps);
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_R32F, SHADOW_SIZE, SHADOW_SIZE, SHADOW_LAYERS, 0, GL_RED, GL_FLOAT, NULL);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, SHADOW_SIZE, SHADOW_SIZE);
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    glViewport(0, 0, SHADOW_SIZE, SHADOW_SIZE);
    glUseProgram(program);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);  /* {} */
    for (v = 0; v < SHADOW_VIEWS; ++v) {{
        const struct shadow_view *view = &shadow_views[v];
        glUniform3fv(glGetUniformLocation(program, "uShadowOrigin"), 1, view->origin);
        glUniform3fv(glGetUniformLocation(program, "uShadowAxis"), 1, view->axis);
        glUniform1i(glGetUniformLocation(program, "uShadowDirectional"), view->directional);
        glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, shadow_maps, 0, view->layer);
        glClearBufferfv(GL_COLOR, 0, nothing);
        glClear(GL_DEPTH_BUFFER_BIT);
        glUniformMatrix4fv(glGetUniformLocation(program, "uShadowClip"), 1, GL_FALSE, view->clip);
        for (k = 0; k < {}; ++k) {{
            if (objects[k].count == 0) continue;
            glUniformMatrix4fv(glGetUniformLocation(program, "uModelMatrix"), 1, GL_FALSE, object_models[k]);
            glBindVertexArray(objects[k].vao);
            if (objects[k].indexed) glDrawElements(GL_TRIANGLES, objects[k].count, GL_UNSIGNED_INT, NULL);
            else glDrawArrays(GL_TRIANGLES, 0, objects[k].count);
        }}
    }}
    glBindVertexArray(0);
    glBindFramebuffer(GL_FRAMEBUFFER, (GLuint)before);
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
}}

)",
                         cf(gl::kShadowClearDistance), tr("nothing there: farther than anything"), tr("both sides of a face block light"),
                         scene.objects.size());
    }
    // setup()
    s += comment(tr("Compiles the programs, puts the meshes and the lights on the GPU, and sets the state every frame shares."));
    s += "static void setup(void) {\n";
    s += fmt::format("    GLuint programs[{}], lights;\n", std::max<std::size_t>(choices.size(), 1));
    for (std::size_t p = 0; p < choices.size(); ++p)
        s += fmt::format("    programs[{0}] = link(program{0}_vertex, LINES(program{0}_vertex), program{0}_fragment, LINES(program{0}_fragment));\n", p);
    s += "    glGenBuffers(1, &lights);\n    glBindBuffer(GL_UNIFORM_BUFFER, lights);\n";
    s += "    glBufferData(GL_UNIFORM_BUFFER, sizeof light_block, light_block, GL_STATIC_DRAW);\n";
    s += "    glBindBufferBase(GL_UNIFORM_BUFFER, 0, lights);\n";
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const MeshArrays& m = meshes.meshes[meshes.ofObject[i]];
        s += fmt::format("    objects[{}].program = programs[{}];\n", i, programOf[i]);
        s += fmt::format("    glGenVertexArrays(1, &objects[{0}].vao);\n    glBindVertexArray(objects[{0}].vao);\n", i);
        s += fmt::format("    attribute(0, {0}_positions, {1});\n    attribute(1, {0}_normals, {1});\n", m.name, m.vertices());
        if (!m.flatP.empty())
            s += fmt::format("    attribute(2, {0}_face_points, {1});\n    attribute(3, {0}_face_normals, {1});\n", m.name, m.vertices());
        if (!m.indices.empty()) {
            s += fmt::format("    {{\n        GLuint triangles;\n        glGenBuffers(1, &triangles);\n"
                             "        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, triangles);\n"
                             "        glBufferData(GL_ELEMENT_ARRAY_BUFFER, {} * sizeof(unsigned int), {}_triangles, GL_STATIC_DRAW);\n    }}\n",
                             m.indices.size(), m.name);
            s += fmt::format("    objects[{}].count = {};\n    objects[{}].indexed = 1;\n", i, m.indices.size(), i);
        } else {
            s += fmt::format("    objects[{}].count = {};\n    objects[{}].indexed = 0;\n", i, m.vertices(), i);
        }
    }
    s += "    glBindVertexArray(0);\n";
    if (withShadows) s += "    draw_shadow_maps();\n";
    s += "    glEnable(GL_DEPTH_TEST);\n    glDepthFunc(GL_LESS);\n";
    if (scene.render.cullBackfaces) s += "    glEnable(GL_CULL_FACE);\n    glCullFace(GL_BACK);\n";
    s += "}\n\n";

    // draw_scene()
    const Mat4 viewProj = projectionMatrix(samples.camera, static_cast<float>(W) / static_cast<float>(H)) * viewMatrix(samples.camera);
    const Vec3 backward = backwardAxis(scene.camera);
    s += comment(tr("One frame.")) + "static void draw_scene(void) {\n";
    s += comment(cameraComment(scene, scene.image.width, scene.image.height) + "\n" +
                     tr("The shaders take their product, projection × view."),
                 4);
    s += "    static const GLfloat view_projection[16] = " + matrixLiteral(viewProj, 4) + ";\n";
    s += clearColour(scene, srgb);
    s += "    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);\n";
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& obj = scene.objects[i];
        const Material& m = obj.material;
        const Mat4 model = modelMatrix(obj.transform);
        const Mat3 normalMatrix = glm::inverseTranspose(Mat3(model));
        s += '\n';
        s += comment(objectTitle(obj), 4) + "    {\n";
        s += fmt::format("        const GLuint p = objects[{}].program;\n", i);
        s += "        static const GLfloat normal_matrix[9] = " + mat3Literal(normalMatrix) + ";\n";
        s += "        glUseProgram(p);\n";
        if (withShadows) {
            s += "        glActiveTexture(GL_TEXTURE1);\n        glBindTexture(GL_TEXTURE_2D_ARRAY, shadow_maps);\n"
                 "        glActiveTexture(GL_TEXTURE0);\n";
            s += "        glUniform1i(glGetUniformLocation(p, \"uShadowMaps\"), 1);\n";
            s += fmt::format("        glUniform4f(glGetUniformLocation(p, \"uShadowScene\"), {}, {});  /* {} */\n", cf3(shadowCentre),
                             cf(shadowRadius), tr("the sphere the maps cover"));
            s += fmt::format("        glUniform2f(glGetUniformLocation(p, \"uShadowParams\"), {}, {});  /* {} */\n",
                             cf(static_cast<float>(shadowSize)), cf(gl::shadowBias(shadowRadius)), tr("the maps' size and the depth bias"));
        }
        s += "        glUniformMatrix4fv(glGetUniformLocation(p, \"uViewProj\"), 1, GL_FALSE, view_projection);\n";
        s += fmt::format("        glUniformMatrix4fv(glGetUniformLocation(p, \"uModelMatrix\"), 1, GL_FALSE, object_models[{}]);\n", i);
        s += fmt::format("        glUniformMatrix3fv(glGetUniformLocation(p, \"uNormalMatrix\"), 1, GL_FALSE, normal_matrix);  /* {} */\n",
                         tr("the inverse transpose of the model matrix: normals stay perpendicular"));
        s += fmt::format("        set3(p, \"uEye\", {});\n", cf3(scene.camera.eye));
        s += fmt::format("        set3(p, \"uBackward\", {});  /* {} */\n", cf3(backward), tr("V of an infinite viewer"));
        s += fmt::format("        set3(p, \"uAmbient\", {});\n", cf3(Vec3(scene.ambient.r, scene.ambient.g, scene.ambient.b)));
        s += fmt::format("        {{\n            const GLfloat ka[3] = {{{}}}, kd[3] = {{{}}}, ks[3] = {{{}}}, ke[3] = {{{}}};\n",
                         cf3(Vec3(m.ka.r, m.ka.g, m.ka.b)), cf3(Vec3(m.kd.r, m.kd.g, m.kd.b)), cf3(Vec3(m.ks.r, m.ks.g, m.ks.b)),
                         cf3(Vec3(m.ke.r, m.ke.g, m.ke.b)));
        s += fmt::format("            const GLfloat ambient[3] = {{{}}};  /* {} */\n", cf3(Vec3(scene.ambient.r, scene.ambient.g, scene.ambient.b)),
                         tr("A, the global ambient light"));
        s += fmt::format("            set_material(p, ka, kd, ks, ke, ambient, {}, {});\n        }}\n", cf(m.shininess), cf(m.roughness));
        if (mirrors(model)) s += "        glFrontFace(GL_CW);\n";
        s += fmt::format("        glBindVertexArray(objects[{}].vao);\n", i);
        s += fmt::format("        if (objects[{0}].indexed) glDrawElements(GL_TRIANGLES, objects[{0}].count, GL_UNSIGNED_INT, NULL);\n"
                         "        else glDrawArrays(GL_TRIANGLES, 0, objects[{0}].count);\n", i);
        if (mirrors(model)) s += "        glFrontFace(GL_CCW);\n";
        s += "    }\n";
    }
    s += "    glBindVertexArray(0);\n}\n\n";
    s += mainFunction(scene, o, true);
    s += '\n';
    s += o.meshes ? meshDefinitions(scene, meshes) : meshesLeftOut(meshes);
    return s;
}

}  // namespace

std::string exportProblem(const Scene& scene, ExportKind kind) {
    const std::string glsl = glslProblem(scene);
    if (kind == ExportKind::Glsl) return glsl.empty() ? std::string() : trf("export --glsl: the program cannot draw {}", glsl);
    try {
        checkFixedFunction(scene);
    } catch (const InputError& e) {
        return glsl.empty() ? trf("{}; `shadelab export --glsl` exports it as a GLSL program", e.what()) : std::string(e.what());
    }
    return {};
}

std::string exportProgram(const Scene& scene, const ExportOptions& options) {
    checkSupersample(scene);
    if (const std::string problem = exportProblem(scene, options.kind); !problem.empty()) throw InputError(problem);
    return options.kind == ExportKind::Fixed ? fixedProgram(scene, options) : glslProgram(scene, options);
}

}  // namespace shadelab
