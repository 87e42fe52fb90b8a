// A drawing surface for the gallery's figures: rendered panels, text (pango, so Korean and
// math symbols lay out properly), lines, arrows and plots (cairo).
#pragma once

#include <string>
#include <vector>

#include <cairo.h>

#include <shadelab/image.h>
#include <shadelab/math.h>

namespace shadelab::gallery {

enum class Align { Left, Center, Right };

class Canvas {
public:
    Canvas(int width, int height, Rgb background);
    ~Canvas();
    Canvas(const Canvas&) = delete;
    Canvas& operator=(const Canvas&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }

    /// Draws an image with its top-left corner at (x, y).
    void image(const Image& img, double x, double y);
    /// Lays out pango markup in a box `width` wide; returns the height used.
    double text(const std::string& markup, double x, double y, double width, double size, Rgb color,
                Align align = Align::Left);
    /// The height `text` would use.
    double textHeight(const std::string& markup, double width, double size);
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

private:
    int width_, height_;
    cairo_surface_t* surface_;
    cairo_t* cr_;
};

/// Escapes text for pango markup.
std::string escapeMarkup(const std::string& s);

}  // namespace shadelab::gallery
