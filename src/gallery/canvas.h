// A drawing surface for the gallery's figures: rendered panels, text (pango, so Korean and
// math symbols lay out properly), lines, arrows and plots (cairo).
//
// Every text drawn is kept (texts(): what the image says, for gallery.json and its tests) with
// the font families pango drew it in (fonts()), and a text with a character no installed font
// has fails (MissingGlyphs) rather than drawing pango's empty box: a Korean image on a machine
// without a Korean font is an error that says which font to install, never a slide of boxes.
#pragma once

#include <set>
#include <string>
#include <vector>

#include <cairo.h>

#include <shadelab/error.h>
#include <shadelab/image.h>
#include <shadelab/math.h>

namespace shadelab::gallery {

enum class Align { Left, Center, Right };

/// A text with characters that no installed font can draw (pango's unknown glyphs).
class MissingGlyphs : public IoError {
public:
    MissingGlyphs(std::string text, int count);
    const std::string& text() const { return text_; }
    int count() const { return count_; }

private:
    std::string text_;
    int count_;
};

class Canvas {
public:
    /// A surface of width × height pixels. At `zoom` ≠ 1 everything drawn on it is in units of
    /// 1/zoom pixel (cairo's scale): a drawing laid out for a width / zoom × height / zoom cell,
    /// its lines and words `zoom` times as large; image() still puts one pixel per pixel.
    Canvas(int width, int height, Rgb background, double zoom = 1.0);
    ~Canvas();
    Canvas(const Canvas&) = delete;
    Canvas& operator=(const Canvas&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    double zoom() const { return zoom_; }

    /// Draws an image with its top-left corner at (x, y), one of its pixels to each of the
    /// surface's (at a zoom, (x, y) is in the drawing's units).
    void image(const Image& img, double x, double y);
    /// Lays out pango markup in a box `width` wide; returns the height used. Lines break at
    /// spaces only, in Korean too (keepAll), never inside a word: a word wider than the box
    /// sets the whole text smaller until it fits (fittedSize). Throws MissingGlyphs for a
    /// character no font has.
    double text(const std::string& markup, double x, double y, double width, double size, Rgb color,
                Align align = Align::Left);
    /// The height `text` would use.
    double textHeight(const std::string& markup, double width, double size);
    /// The size text() draws `markup` at in a box `width` wide: `size`, or smaller where a
    /// word of it is wider than the box (down to a third of it).
    double fittedSize(const std::string& markup, double width, double size);
    void line(double x0, double y0, double x1, double y1, Rgb color, double width = 1.0);
    void polyline(const std::vector<Vec2>& points, Rgb color, double width = 1.5);
    void arrow(double x0, double y0, double x1, double y1, Rgb color, double width = 2.0);
    void rect(double x, double y, double w, double h, Rgb color, bool fill, double width = 1.0);
    void circle(double x, double y, double r, Rgb color, bool fill);
    /// A circular arc about (cx, cy) from angle a0 to a1 (radians, clockwise on screen, 0 along +x).
    void arc(double cx, double cy, double r, double a0, double a1, Rgb color, double width = 1.2);
    /// A closed polygon, filled or outlined.
    void polygon(const std::vector<Vec2>& points, Rgb color, bool fill, double width = 1.2);
    /// A dashed line (dash and gap `dash` pixels long).
    void dashed(double x0, double y0, double x1, double y1, Rgb color, double width = 1.0, double dash = 4.0);
    /// The width a single line of `text` would take.
    double textWidth(const std::string& markup, double size);

    /// The pixels, as an RGB image.
    Image toImage() const;

    /// Every text drawn so far, as plain text (no markup, no word joiners), in order.
    const std::vector<std::string>& texts() const { return texts_; }
    /// The font families pango drew them in.
    const std::set<std::string>& fonts() const { return fonts_; }

private:
    int width_, height_;
    double zoom_ = 1.0;
    cairo_surface_t* surface_;
    cairo_t* cr_;
    std::vector<std::string> texts_;
    std::set<std::string> fonts_;
    bool boxes_ = false;  ///< draw pango's box for a missing glyph instead of failing (textImage)
    friend Image textImage(const std::string&, int, int, double, double, Align, bool);
};

/// Escapes text for pango markup.
std::string escapeMarkup(const std::string& s);

/// Korean breaks lines between words, not inside them: a word joiner (U+2060) between the
/// syllables of each word keeps pango from splitting "광원" into "광" and "원" (CSS's
/// word-break: keep-all). Text without Hangul is returned as it is.
std::string keepAll(const std::string& s);

/// s as it reads: without the word joiners keepAll puts in, its no-break spaces plain spaces.
std::string withoutJoiners(const std::string& s);

/// How many characters of the markup's text no installed font can draw, at `size` pixels.
int unknownGlyphs(const std::string& markup, double size = 12);

/// The markup alone on paper (kPaper's white), `width` × `height`, laid out as Canvas::text lays
/// it out at (0, y) in ink; where `boxes`, a character no font has is drawn as pango draws it
/// (its box) instead of failing: what a missing glyph looks like, for the tests to tell apart.
Image textImage(const std::string& markup, int width, int height, double y, double size, Align align, bool boxes);

}  // namespace shadelab::gallery
