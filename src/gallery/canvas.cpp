#include "gallery/canvas.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <pango/pangocairo.h>

namespace shadelab::gallery {

namespace {

// DejaVu Sans for the Latin letters and the chapter's symbols (θ, φ, ⁿ, ·), then the CJK font
// for Hangul, found at run time by fontconfig (Debian: fonts-noto-cjk). Where neither has a
// character, pango falls back to any font that has it, and MissingGlyphs is thrown where none does.
constexpr const char* kFont = "DejaVu Sans, Noto Sans CJK KR";

void setColor(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

// The intensity symbols I, Ia, Id, Is, Ip, I1 … in a serif "I": in DejaVu Sans a capital I is the
// bar of a small l, so "Ia" and "I1" would read as "la" and "l1". An "I" is a symbol where it
// starts a word and at most its subscript (a, d, s, p or a digit) follows before the word ends.
// Markup tags are passed over, and so is monospaced text (<tt>), whose I has serifs and whose
// columns must stay aligned.
std::string serifSymbols(const std::string& m) {
    const auto alnum = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); };
    const auto subscript = [](char c) { return c == 'a' || c == 'd' || c == 's' || c == 'p' || (c >= '0' && c <= '9'); };
    std::string out;
    out.reserve(m.size());
    int mono = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
        if (m[i] == '<') {
            const std::size_t close = m.find('>', i);
            const std::string tag = m.substr(i, close == std::string::npos ? std::string::npos : close - i + 1);
            if (tag == "<tt>") ++mono;
            if (tag == "</tt>") --mono;
            out += tag;
            if (close == std::string::npos) break;
            i = close;
            continue;
        }
        std::size_t end = i + 1;
        if (end < m.size() && subscript(m[end])) ++end;
        if (m[i] == 'I' && mono == 0 && (i == 0 || !alnum(m[i - 1])) && (end == m.size() || !alnum(m[end]))) {
            out += "<span font_family=\"DejaVu Serif\">I</span>";
        } else {
            out += m[i];
        }
    }
    return out;
}

PangoLayout* layout(cairo_t* cr, const std::string& text, double width, double size) {
    // Korean breaks between words, and a formula never at the spaces around "=".
    std::string markup = serifSymbols(keepAll(text));
    for (std::size_t at; (at = markup.find(" = ")) != std::string::npos;) markup.replace(at, 3, "\u00a0=\u00a0");
    PangoLayout* l = pango_cairo_create_layout(cr);
    PangoFontDescription* fd = pango_font_description_from_string(kFont);
    pango_font_description_set_absolute_size(fd, size * PANGO_SCALE);
    pango_layout_set_font_description(l, fd);
    pango_font_description_free(fd);
    pango_layout_set_width(l, width < 0 ? -1 : static_cast<int>(width * PANGO_SCALE));
    // At spaces only: a word that does not fit is not cut into pieces (fitted instead).
    pango_layout_set_wrap(l, PANGO_WRAP_WORD);
    pango_layout_set_markup(l, markup.c_str(), -1);
    return l;
}

// Whether every line of the layout fits its width (pango leaves a word wider than the box
// whole, sticking out of it).
bool fits(PangoLayout* l, double width) {
    if (width < 0) return true;
    PangoRectangle ink, logical;
    pango_layout_get_pixel_extents(l, &ink, &logical);
    return logical.x >= -0.5 && logical.x + logical.width <= width + 0.5;
}

// The size at which the markup's words each fit in `width`: `size`, or 5 % smaller at a time
// (to a third of it).
double fitSize(cairo_t* cr, const std::string& markup, double width, double size) {
    if (width < 0) return size;
    for (double s = size; s >= size / 3; s *= 0.95) {
        PangoLayout* l = layout(cr, markup, width, s);
        const bool ok = fits(l, width);
        g_object_unref(l);
        if (ok) return s;
    }
    return size / 3;
}

}  // namespace

Canvas::Canvas(int width, int height, Rgb background, double zoom) : width_(width), height_(height), zoom_(zoom) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
    cr_ = cairo_create(surface_);
    setColor(cr_, background);
    cairo_paint(cr_);
    if (zoom_ != 1.0) cairo_scale(cr_, zoom_, zoom_);
}

Canvas::~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
}

void Canvas::image(const Image& img, double x, double y) {
    cairo_surface_flush(surface_);
    unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    const int x0 = static_cast<int>(std::lround(x * zoom_)), y0 = static_cast<int>(std::lround(y * zoom_));
    for (int j = 0; j < img.height; ++j) {
        const int yy = y0 + j;
        if (yy < 0 || yy >= height_) continue;
        for (int i = 0; i < img.width; ++i) {
            const int xx = x0 + i;
            if (xx < 0 || xx >= width_) continue;
            const std::uint8_t* p = img.pixel(i, j);
            auto* q = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(yy) * stride) + xx;
            *q = (0xFFu << 24) | (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2];
        }
    }
    cairo_surface_mark_dirty(surface_);
}

MissingGlyphs::MissingGlyphs(std::string text, int count)
    : IoError(fmt::format("{} characters of \"{}\" are in no installed font", count, text)), text_(std::move(text)), count_(count) {}

double Canvas::fittedSize(const std::string& markup, double width, double size) { return fitSize(cr_, markup, width, size); }

double Canvas::text(const std::string& markup, double x, double y, double width, double size, Rgb color, Align align) {
    PangoLayout* l = layout(cr_, markup, width, fitSize(cr_, markup, width, size));
    pango_layout_set_alignment(l, align == Align::Center ? PANGO_ALIGN_CENTER
                                  : align == Align::Right ? PANGO_ALIGN_RIGHT : PANGO_ALIGN_LEFT);
    const std::string plain = withoutJoiners(pango_layout_get_text(l));
    if (const int unknown = pango_layout_get_unknown_glyphs_count(l); unknown > 0 && !boxes_) {
        g_object_unref(l);
        throw MissingGlyphs(plain, unknown);
    }
    texts_.push_back(plain);
    PangoLayoutIter* it = pango_layout_get_iter(l);
    do {
        if (const PangoLayoutRun* run = pango_layout_iter_get_run_readonly(it); run && run->item->analysis.font) {
            PangoFontDescription* d = pango_font_describe(run->item->analysis.font);
            if (const char* family = pango_font_description_get_family(d)) fonts_.insert(family);
            pango_font_description_free(d);
        }
    } while (pango_layout_iter_next_run(it));
    pango_layout_iter_free(it);
    int w = 0, h = 0;
    pango_layout_get_pixel_size(l, &w, &h);
    setColor(cr_, color);
    cairo_move_to(cr_, x, y);
    pango_cairo_show_layout(cr_, l);
    g_object_unref(l);
    return h;
}

double Canvas::textHeight(const std::string& markup, double width, double size) {
    PangoLayout* l = layout(cr_, markup, width, fitSize(cr_, markup, width, size));
    int w = 0, h = 0;
    pango_layout_get_pixel_size(l, &w, &h);
    g_object_unref(l);
    return h;
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb color, double width) {
    setColor(cr_, color);
    cairo_set_line_width(cr_, width);
    cairo_move_to(cr_, x0, y0);
    cairo_line_to(cr_, x1, y1);
    cairo_stroke(cr_);
}

void Canvas::polyline(const std::vector<Vec2>& points, Rgb color, double width) {
    if (points.size() < 2) return;
    setColor(cr_, color);
    cairo_set_line_width(cr_, width);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    cairo_move_to(cr_, points[0].x, points[0].y);
    for (std::size_t i = 1; i < points.size(); ++i) cairo_line_to(cr_, points[i].x, points[i].y);
    cairo_stroke(cr_);
}

void Canvas::arrow(double x0, double y0, double x1, double y1, Rgb color, double width) {
    line(x0, y0, x1, y1, color, width);
    const double a = std::atan2(y1 - y0, x1 - x0), head = 4.0 + 3.0 * width;
    setColor(cr_, color);
    cairo_move_to(cr_, x1, y1);
    cairo_line_to(cr_, x1 - head * std::cos(a - 0.4), y1 - head * std::sin(a - 0.4));
    cairo_line_to(cr_, x1 - head * std::cos(a + 0.4), y1 - head * std::sin(a + 0.4));
    cairo_close_path(cr_);
    cairo_fill(cr_);
}

void Canvas::rect(double x, double y, double w, double h, Rgb color, bool fill, double width) {
    setColor(cr_, color);
    cairo_rectangle(cr_, x, y, w, h);
    if (fill) {
        cairo_fill(cr_);
    } else {
        cairo_set_line_width(cr_, width);
        cairo_stroke(cr_);
    }
}

void Canvas::circle(double x, double y, double r, Rgb color, bool fill) {
    setColor(cr_, color);
    cairo_arc(cr_, x, y, r, 0.0, 2.0 * M_PI);
    if (fill) cairo_fill(cr_);
    else cairo_stroke(cr_);
}

void Canvas::arc(double cx, double cy, double r, double a0, double a1, Rgb color, double width) {
    setColor(cr_, color);
    cairo_set_line_width(cr_, width);
    cairo_new_sub_path(cr_);
    if (a1 >= a0) cairo_arc(cr_, cx, cy, r, a0, a1);
    else cairo_arc_negative(cr_, cx, cy, r, a0, a1);
    cairo_stroke(cr_);
}

void Canvas::polygon(const std::vector<Vec2>& points, Rgb color, bool fill, double width) {
    if (points.size() < 2) return;
    setColor(cr_, color);
    cairo_move_to(cr_, points[0].x, points[0].y);
    for (std::size_t i = 1; i < points.size(); ++i) cairo_line_to(cr_, points[i].x, points[i].y);
    cairo_close_path(cr_);
    if (fill) {
        cairo_fill(cr_);
    } else {
        cairo_set_line_width(cr_, width);
        cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
        cairo_stroke(cr_);
    }
}

void Canvas::dashed(double x0, double y0, double x1, double y1, Rgb color, double width, double dash) {
    const double pattern[] = {dash, dash};
    cairo_set_dash(cr_, pattern, 2, 0.0);
    line(x0, y0, x1, y1, color, width);
    cairo_set_dash(cr_, nullptr, 0, 0.0);
}

double Canvas::textWidth(const std::string& markup, double size) {
    PangoLayout* l = layout(cr_, markup, -1, size);
    int w = 0, h = 0;
    pango_layout_get_pixel_size(l, &w, &h);
    g_object_unref(l);
    return w;
}

Image Canvas::toImage() const {
    cairo_surface_flush(surface_);
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    Image img(width_, height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            const std::uint32_t v = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride)[x];
            std::uint8_t* p = img.pixel(x, y);
            p[0] = (v >> 16) & 0xFF;
            p[1] = (v >> 8) & 0xFF;
            p[2] = v & 0xFF;
        }
    return img;
}

std::string keepAll(const std::string& s) {
    std::string out;
    bool prevHangul = false;
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        const std::size_t n = std::min(s.size() - i, std::size_t(c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4));
        // Hangul syllables, U+AC00 … U+D7A3: EA B0 80 … ED 9E A3.
        const bool hangul = n == 3 && (c == 0xEA ? static_cast<unsigned char>(s[i + 1]) >= 0xB0 : c >= 0xEB && c <= 0xED);
        if (hangul && prevHangul) out += "\u2060";
        out.append(s, i, n);
        prevHangul = hangul;
        i += n;
    }
    return out;
}

std::string withoutJoiners(const std::string& s) {
    // U+2060 is E2 81 A0 in UTF-8, U+00A0 is C2 A0.
    std::string out;
    out.reserve(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s.compare(i, 3, "\u2060") == 0) {
            i += 2;
        } else if (s.compare(i, 2, "\u00a0") == 0) {
            out += ' ';
            i += 1;
        } else {
            out += s[i];
        }
    }
    return out;
}

Image textImage(const std::string& markup, int width, int height, double y, double size, Align align, bool boxes) {
    Canvas c(width, height, Rgb(1.0f));
    c.boxes_ = boxes;
    c.text(markup, 0, y, width, size, Rgb(0.1f, 0.1f, 0.12f), align);
    return c.toImage();
}

int unknownGlyphs(const std::string& markup, double size) {
    Canvas probe(4, 4, Rgb(1.0f));
    try {
        probe.text(markup, 0, 0, -1, size, Rgb(0.0f));
    } catch (const MissingGlyphs& e) {
        return e.count();
    }
    return 0;
}

std::string escapeMarkup(const std::string& s) {
    char* e = g_markup_escape_text(s.c_str(), -1);
    std::string r(e);
    g_free(e);
    return r;
}

}  // namespace shadelab::gallery
