// The chapter's drawings, with its symbols: where lighting and shading happen in the pipeline
// (10-1), the paths of light (10-3, 10-4), ambient light (10-15), distance (10-16), Lambert's
// cosine (10-22), the mirror direction (10-25), Phong's angle φ (10-27), the vertex normal as
// the average of the face normals (10-42), Gouraud's interpolation along a scanline (10-44) and
// the normals Phong shading interpolates along the edges (10-48).
//
// Every shaded shape in a drawing is lit by the chapter's own terms (ambient + Kd·(N·L)), so
// even the diagrams show the model they explain. Their words come from the catalogue, in the
// language of the image being drawn (tr, under the gallery's LanguageScope); the symbols are
// the chapter's in both.
#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "gallery/figure.h"
#include <shadelab/i18n_format.h>

namespace shadelab::gallery {

using nlohmann::json;

namespace {

const Rgb kLight(0.95f, 0.72f, 0.1f);      // rays of light
const Rgb kLightDim(0.72f, 0.52f, 0.16f);  // indirect light: darker than the direct rays, and still seen on a projector

constexpr double deg(double d) { return d * M_PI / 180.0; }

// A direction at `a` radians from "up", clockwise on screen (a > 0 leans right).
Vec2 fromUp(double a) { return {static_cast<float>(std::sin(a)), static_cast<float>(-std::cos(a))}; }

void label(Canvas& c, const std::string& markup, double x, double y, double size, Rgb col, Align al = Align::Left, double w = 200) {
    const double x0 = al == Align::Center ? x - w / 2 : al == Align::Right ? x - w : x;
    c.text(markup, x0, y, w, size, col, al);
}

// A text as markup (a translation may hold "&" or "<"), and the same in bold.
std::string txt(const char* text) { return escapeMarkup(text); }
std::string bold(const char* text) { return "<b>" + escapeMarkup(text) + "</b>"; }

// A label on a box of paper, for text over shapes.
void tag(Canvas& c, const std::string& markup, double x, double y, double size, Rgb col) {
    const double w = c.textWidth(markup, size), h = c.textHeight(markup, 400, size);
    c.rect(x - 2, y, w + 4, h, Rgb(0.99f), true);
    c.text(markup, x, y, w + 4, size, col);
}

// A name in bold at 13 units with its note at 12 under it, in a box `w` wide; and their height.
double namedHeight(Canvas& c, const char* name, const char* note, double w) {
    return c.textHeight(bold(name), w, 13) + c.textHeight(txt(note), w, 12);
}

void named(Canvas& c, const char* name, const char* note, double x, double y, double w, Rgb col, Align al = Align::Left) {
    label(c, bold(name), x, y, 13, col, al, w);
    label(c, txt(note), x, y + c.textHeight(bold(name), w, 13), 12, col, al, w);
}

// The narrowest width, at most `width`, that sets `markup` in as few lines as `width` does: its
// lines as even as they go, no word left alone on the last one.
double evenWidth(Canvas& c, const std::string& markup, double width, double size) {
    const double h = c.textHeight(markup, width, size);
    double lo = 0, hi = width;
    while (hi - lo > 1) {
        const double m = (lo + hi) / 2;
        (c.fittedSize(markup, m, size) < size || c.textHeight(markup, m, size) > h ? lo : hi) = m;
    }
    return hi;
}

// An arrow from a point along a direction, with its symbol at the tip.
void vec(Canvas& c, Vec2 o, Vec2 d, double len, Rgb col, const std::string& sym, double width = 2.5) {
    const double tx = o.x + d.x * len, ty = o.y + d.y * len;
    c.arrow(o.x, o.y, tx, ty, col, width);
    label(c, "<b>" + sym + "</b>", tx + d.x * 10, ty + d.y * 10 - 9, 15, col, Align::Center, 60);
}

// An angle between two directions from "up" (radians), marked with its symbol.
void angle(Canvas& c, Vec2 o, double a0, double a1, double r, Rgb col, const std::string& sym) {
    c.arc(o.x, o.y, r, -M_PI / 2 + std::min(a0, a1), -M_PI / 2 + std::max(a0, a1), col, 1.5);
    const Vec2 m = fromUp((a0 + a1) / 2);
    label(c, sym, o.x + m.x * (r + 11), o.y + m.y * (r + 11) - 9, 14, col, Align::Center, 40);
}

// The sun: a disc with rays.
void sun(Canvas& c, double x, double y, double r) {
    for (int k = 0; k < 12; ++k) {
        const double a = k * M_PI / 6;
        c.line(x + 1.3 * r * std::cos(a), y + 1.3 * r * std::sin(a), x + 1.8 * r * std::cos(a), y + 1.8 * r * std::sin(a), kLight, 2.0);
    }
    c.circle(x, y, r, kLight, true);
}

// An eye, the viewer: an almond with its iris and pupil (the rays drawn to it say where it looks).
void eye(Canvas& c, double x, double y, double /*dir*/, double s = 12) {
    std::vector<Vec2> lid;
    for (int i = 0; i <= 32; ++i) {
        const double t = -1 + 2.0 * (i <= 16 ? i : 32 - i) / 16, h = (1 - t * t) * s * 0.6 * (i <= 16 ? -1 : 1);
        lid.push_back({static_cast<float>(x + t * s * 1.3), static_cast<float>(y + h)});
    }
    c.polygon(lid, Rgb(1.0f), true);
    c.circle(x, y, s * 0.5, Rgb(0.3f, 0.5f, 0.75f), true);
    c.circle(x, y, s * 0.22, kInk, true);
    c.polygon(lid, kInk, false, 1.5);
}

// A lit disc (a sphere seen from the front) drawn pixel by pixel with the chapter's model:
// Ka·Ia + Kd·(N·L), L the direction to the light in screen terms (x right, y up, z out).
void sphere(Canvas& c, double cx, double cy, double r, Vec3 L, Rgb kd, float ambient, Vec3 L2 = Vec3(0.0f), float k2 = 0.0f) {
    // In the surface's pixels, r · zoom of them.
    const double rp = r * c.zoom();
    const int n = static_cast<int>(std::ceil(2 * rp)) + 2;
    Image img(n, n);
    L = glm::normalize(L);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            std::uint8_t* p = img.pixel(i, j);
            const double x = (i + 0.5 - n / 2.0) / rp, y = -(j + 0.5 - n / 2.0) / rp, rr = x * x + y * y;
            const float* bg = &kPlotBack.r;
            // The share of the pixel inside the disc, from its distance to the rim (the edge
            // anti-aliased over one pixel).
            const double cover = std::clamp((1.0 - std::sqrt(rr)) * rp + 0.5, 0.0, 1.0);
            if (cover <= 0) {
                p[0] = p[1] = p[2] = static_cast<std::uint8_t>(std::lround(255 * bg[0]));
                continue;
            }
            const double inside = std::min(rr, 1.0);
            const Vec3 N(static_cast<float>(x), static_cast<float>(y), static_cast<float>(std::sqrt(1 - inside)));
            // The second light, if any, lights by its own cosine (indirect light from one side).
            const float d = std::max(0.0f, glm::dot(N, L)) + (k2 > 0 ? k2 * std::max(0.0f, glm::dot(N, glm::normalize(L2))) : 0.0f);
            for (int k = 0; k < 3; ++k) {
                const double lit = std::min(1.0f, (&kd.r)[k] * (ambient + d));
                p[k] = static_cast<std::uint8_t>(std::lround(255 * (bg[k] + cover * (lit - bg[k]))));
            }
        }
    c.image(img, cx - n / 2.0 / c.zoom(), cy - n / 2.0 / c.zoom());
}

// ----- 10.1 ------------------------------------------------------------------------------------

// A stage's words in its box: its name at 13 units (bold where it has a note), under it the note
// at 12. Measured in the language drawn, so that every box can be as tall as the tallest needs.
struct BoxText {
    std::string name, note;
    double nameH, height;
};

BoxText boxText(Canvas& c, const char* name, const char* note, double width) {
    BoxText t{note ? bold(name) : txt(name), note ? txt(note) : "", 0, 0};
    t.nameH = c.textHeight(t.name, width, 13);
    t.height = t.nameH + (note ? 2 + c.textHeight(t.note, width, 12) : 0);
    return t;
}

void pipeline(Canvas& c, int W, int H) {
    struct Stage {
        const char *name, *note;  // the stage, and for the two the figure is about what happens there
        bool lit;
    };
    // The stages in the context "gallery": "shading" is the chapter's 음영 here, not a menu's word.
    const Stage stages[] = {{NC_("gallery", "vertices, normals"), nullptr, false},
                            {NC_("gallery", "modelview transform"), nullptr, false},
                            {NC_("gallery", "lighting"), N_("Gouraud shading: here, per vertex (object space)"), true},
                            {NC_("gallery", "projection, clipping"), nullptr, false},
                            {NC_("gallery", "viewport, rasterization"), nullptr, false},
                            {NC_("gallery", "shading"), N_("Gouraud shading: the vertices' colours interpolated\nPhong shading: lighting per fragment (image space)"), true},
                            {NC_("gallery", "frame buffer"), nullptr, false}};
    const int n = 7, perRow = 4;
    const double gap = 26, pad = 8, bw = (W - 24 - (perRow - 1) * gap) / perRow, tw = bw - 2 * pad;
    std::vector<BoxText> texts;
    double tallest = 0;
    for (const Stage& s : stages) {
        texts.push_back(boxText(c, trc("gallery", s.name), s.note ? tr(s.note) : nullptr, tw));
        tallest = std::max(tallest, texts.back().height);
    }
    const double bh = std::max(62.0, tallest + 2 * pad);
    const std::string title = bold(tr("the GL pipeline"));
    const std::string note = txt(tr("Lighting gives a colour to points of the object (object space); shading uses it to colour the faces in "
                                    "the image (image space). Gouraud shading lights the vertices and interpolates their colours; Phong "
                                    "shading interpolates the normals and lights every fragment."));
    // The title, the two rows and the note, as tall as the language drawn makes them, in the
    // middle of the drawing.
    // The rows 40 units apart, or as little as 24 where a language's longer notes make the boxes
    // tall (English), so that the note under them stays in the drawing.
    const double titleH = c.textHeight(title, W - 24, 15), noteH = c.textHeight(note, W - 24, 12);
    const double rowGap = std::clamp(H - 20 - (titleH + 14 + 2 * bh + 18 + noteH), 24.0, 40.0);
    const double top = std::max(10.0, (H - (titleH + 14 + 2 * bh + rowGap + 18 + noteH)) / 2);
    const double rowY[] = {top + titleH + 14, top + titleH + 14 + bh + rowGap};
    label(c, title, 12, top, 15, kInk, Align::Left, W - 24);
    std::vector<Vec2> centre;
    for (int i = 0; i < n; ++i) {
        const int row = i / perRow, col = row == 0 ? i : (perRow - 1) - (i - perRow);  // the second row runs back
        const double x = 12 + col * (bw + gap), y = rowY[row];
        c.rect(x, y, bw, bh, stages[i].lit ? Rgb(1.0f, 0.93f, 0.7f) : Rgb(1.0f), true);
        c.rect(x, y, bw, bh, stages[i].lit ? Rgb(0.85f, 0.6f, 0.1f) : kMuted, false, stages[i].lit ? 2.5 : 1.2);
        const BoxText& t = texts[static_cast<std::size_t>(i)];
        const double ty = y + (bh - t.height) / 2;  // in the middle of its box
        c.text(t.name, x + pad, ty, tw, 13, kInk, Align::Center);
        if (!t.note.empty()) c.text(t.note, x + pad, ty + t.nameH + 2, tw, 12, kInk, Align::Center);
        centre.push_back({static_cast<float>(x + bw / 2), static_cast<float>(y + bh / 2)});
    }
    for (int i = 0; i + 1 < n; ++i) {
        const Vec2 a = centre[i], b = centre[i + 1];
        if (a.y == b.y) {
            const double dir = b.x > a.x ? 1 : -1;
            c.arrow(a.x + dir * bw / 2, a.y, b.x - dir * bw / 2, b.y, kInk, 1.8);
        } else {
            c.arrow(a.x, a.y + bh / 2, b.x, b.y - bh / 2, kInk, 1.8);
        }
    }
    c.text(note, 12, rowY[1] + bh + 18, W - 24, 12, kMuted);
}

void pathsOfLight(Canvas& c, int W, int H) {
    const double sy = H * 0.56, bottom = H * 0.86;  // the slab's top and bottom
    c.rect(0, sy, W, bottom - sy, Rgb(0.8f, 0.86f, 0.93f), true);
    c.line(0, sy, W, sy, kInk, 2.0);
    c.line(0, bottom, W, bottom, kMuted, 1.0);
    label(c, escapeMarkup(trc("gallery", "object")), W - 10, sy + 6, 13, kMuted, Align::Right);
    const Vec2 P(static_cast<float>(W * 0.4), static_cast<float>(sy));
    const double sx = W * 0.16, sunY = H * 0.14, r = 13;
    sun(c, sx, sunY, r);
    // Its name under it, no further right than the disc: the ray it sends leaves to the right.
    const std::string source = txt(tr("light source"));
    label(c, source, std::min(sx + c.textWidth(source, 13) / 2, sx + r), sunY + 1.8 * r + 4, 13, kInk, Align::Right, 2 * sx);
    c.arrow(sx + 14, sunY + 10, P.x, P.y, kLight, 3.0);
    // Reflection, towards an eye; what the eye makes of it beside the eye, clear of the ray.
    const Vec2 in = glm::normalize(P - Vec2(static_cast<float>(sx), static_cast<float>(sunY)));
    const Vec2 out(in.x, -in.y);
    const float len = static_cast<float>(W * 0.34);
    const Vec2 eyeAt = P + out * len, mid = P + out * (len / 2);
    c.arrow(P.x, P.y, eyeAt.x - out.x * 16, eyeAt.y - out.y * 16, kLight, 2.5);
    eye(c, eyeAt.x, eyeAt.y, std::atan2(-out.y, -out.x), 13);
    label(c, bold(trc("gallery", "reflection")), mid.x + 12, mid.y, 13, kInk);
    const std::string seen = txt(tr("we see the light that enters the eye"));
    const double noteX = eyeAt.x + 13 * 1.3 + 12, noteW = evenWidth(c, seen, W - 10 - noteX, 12);
    c.text(seen, noteX, eyeAt.y - c.textHeight(seen, noteW, 12) / 2, noteW, 12, kMuted);
    // Refraction: bent towards the normal inside, out through the bottom (transmission).
    const double sinIn = in.x, sinOut = sinIn / 1.5;
    const Vec2 t(static_cast<float>(sinOut), static_cast<float>(std::sqrt(1 - sinOut * sinOut)));
    const Vec2 exitAt = P + t * static_cast<float>((bottom - sy) / t.y);
    c.line(P.x, P.y, exitAt.x, exitAt.y, Rgb(0.9f, 0.6f, 0.1f), 2.2);
    c.arrow(exitAt.x, exitAt.y, exitAt.x + in.x * 40, exitAt.y + in.y * 40, Rgb(0.9f, 0.6f, 0.1f), 2.2);
    label(c, bold(tr("transmission, refraction")), exitAt.x + 14, exitAt.y - 32, 13, kInk, Align::Left, W - exitAt.x - 24);
    // Absorption: a ray that fades out inside.
    const Vec2 ab = glm::normalize(Vec2(-0.45f, 1.0f));
    for (int k = 0; k < 7; ++k) {  // a ray that weakens and ends inside, turned into heat
        const float f = k / 7.0f;
        const Vec2 a = P + ab * (5.0f + 8.0f * k), b = P + ab * (10.0f + 8.0f * k);
        c.line(a.x, a.y, b.x, b.y, Rgb(0.9f - 0.3f * f, 0.55f - 0.4f * f, 0.1f), 3.0 - 0.35 * k);
    }
    const Vec2 end = P + ab * 66.0f;
    c.text("≋", end.x - 8, end.y - 4, 20, 14, Rgb(0.7f, 0.2f, 0.1f));
    named(c, tr("absorption"), tr("(becomes heat)"), end.x - 14, end.y - 10, end.x - 24, kInk, Align::Right);
    c.circle(P.x, P.y, 3.5, kInk, true);
}

// A ray of light along `points`, solid or dashed: each leg shows its direction by a head at its
// middle, so that the legs meet cleanly where the ray is reflected, and the last one ends in a
// head where the ray arrives (at the eye).
void ray(Canvas& c, const std::vector<Vec2>& points, Rgb col, double width, bool dashed) {
    const float head = static_cast<float>(4.0 + 3.0 * width);  // the length of the canvas's arrowheads
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        const Vec2 a = points[i], b = points[i + 1], d = glm::normalize(b - a);
        const Vec2 tip = i + 2 == points.size() ? b : (a + b) * 0.5f + d * (head / 2), neck = tip - d * head;
        if (dashed) {
            c.dashed(a.x, a.y, b.x, b.y, col, width, 6);
        } else {
            c.line(a.x, a.y, b.x, b.y, col, width);
        }
        c.arrow(neck.x, neck.y, tip.x, tip.y, col, width);
    }
}

// The viewer stands on the light's side, so that the two paths to the eye never cross: the
// solid one passes over the eye to the sphere's lit side and comes back; the dashed one comes
// down behind the eye to the floor, goes along it to the sphere and comes back from below.
void illuminationModel(Canvas& c, int W, int H) {
    const double floorY = H * 0.8;
    c.rect(0, floorY, W, H - floorY, Rgb(0.86f, 0.84f, 0.8f), true);
    c.line(0, floorY, W, floorY, kInk, 1.5);
    const Vec2 sun0(static_cast<float>(W * 0.2), static_cast<float>(H * 0.2));
    sun(c, sun0.x, sun0.y, 12);
    const std::string source = txt(tr("light source"));
    label(c, source, sun0.x, sun0.y - 26 - c.textHeight(source, 400, 13), 13, kInk, Align::Center, 160);
    const float orr = 40;
    const Vec2 ball(static_cast<float>(W * 0.72), static_cast<float>(floorY) - orr - 2);
    // Lit by the source from the upper left and, less, by the floor from the lower left.
    sphere(c, ball.x, ball.y, orr, Vec3(-0.88f, 0.48f, 0.4f), Rgb(0.35f, 0.5f, 0.85f), 0.12f, Vec3(-0.35f, -1.0f, 0.35f), 0.4f);  // the floor's light on its underside
    const Vec2 eyeAt(static_cast<float>(W * 0.37), static_cast<float>(H * 0.56));
    eye(c, eyeAt.x, eyeAt.y, 0, 12);
    const std::string viewer = txt(tr("viewer"));
    label(c, viewer, eyeAt.x, eyeAt.y - 14 - c.textHeight(viewer, 400, 13), 13, kInk, Align::Center, 160);
    // Where each ray meets the sphere, and where it ends at the eye: on a circle round the eye,
    // so that the two heads stand apart.
    const Vec2 lit = ball + fromUp(deg(-30)) * orr, under = ball + fromUp(deg(-115)) * orr;
    auto atEye = [&](Vec2 from) { return eyeAt + glm::normalize(from - eyeAt) * 24.0f; };
    ray(c, {sun0 + Vec2(12, 6), lit, atEye(lit)}, kLight, 2.6, false);  // direct: source → sphere → eye
    // Indirect: source → the floor behind the eye → the sphere's lower side → eye.
    const Vec2 bounce(static_cast<float>(W * 0.27), static_cast<float>(floorY));
    ray(c, {sun0 + Vec2(2, 14), bounce, under, atEye(under)}, kLightDim, 2.2, true);
    // Each model's name by the ray it follows: the local one over the direct ray, the global
    // one on the floor, under the ray the floor reflects.
    const Vec2 mid = (sun0 + lit) * 0.5f;
    const char *local = tr("local illumination model"), *direct = tr("light straight from the source");
    named(c, local, direct, mid.x + 16, mid.y - 16 - namedHeight(c, local, direct, 240), 240, kInk);
    named(c, tr("global illumination model"), tr("also the light other surfaces reflect (dashed)"), bounce.x, floorY + 8, W - bounce.x - 10, kInk);
}

// ----- 10.2 ------------------------------------------------------------------------------------

void ambient(Canvas& c, int W, int H) {
    const double r = std::min(W / 4.0, H / 2.0) * 0.52;
    const double y = H * 0.5;
    // The real light: direct from the left, indirect from everywhere onto the unlit side.
    const double x0 = W * 0.25;
    sphere(c, x0, y, r, Vec3(-1.0f, 0.3f, 0.4f), Rgb(0.85f, 0.55f, 0.3f), 0.0f, Vec3(0.8f, -0.6f, 0.3f), 0.3f);
    c.arrow(x0 - r * 1.9, y - r * 0.6, x0 - r * 1.05, y - r * 0.25, kLight, 2.6);
    for (int k = 0; k < 5; ++k) {
        const double a = deg(-40 + 20 * k);  // around the unlit side
        const double dx = std::cos(a), dy = std::sin(a);
        c.arrow(x0 + dx * r * 1.9, y + dy * r * 1.9, x0 + dx * r * 1.08, y + dy * r * 1.08, kLightDim, 1.4);
    }
    label(c, txt(tr("countless indirect paths, uneven")), x0, H - 34, 12, kInk, Align::Center, W / 2.0 - 10);
    // The model: one constant everywhere.
    const double x1 = W * 0.75;
    sphere(c, x1, y, r, Vec3(-1.0f, 0.3f, 0.4f), Rgb(0.85f, 0.55f, 0.3f), 0.25f);
    c.arrow(x1 - r * 1.6, y - r * 0.6, x1 - r * 1.05, y - r * 0.25, kLight, 2.6);
    c.circle(x1, y, r * 1.25, kLightDim, false);
    label(c, "+ Ka·Ia", x1 + r * 0.9, y - r * 1.35, 13, kInk, Align::Left, 90);
    label(c, txt(tr("one constant, no direction")), x1, H - 34, 12, kInk, Align::Center, W / 2.0 - 10);
    c.line(W / 2.0, 10, W / 2.0, H - 10, Rgb(0.85f), 1.0);
    label(c, escapeMarkup(trc("gallery", "real")), x0, 8, 12, kMuted, Align::Center, 120);
    label(c, escapeMarkup(trc("gallery", "model")), x1, 8, 12, kMuted, Align::Center, 120);
}

void distance(Canvas& c, int W, int H) {
    const double lx = 40, ly = H * 0.4, d = (W - 130) / 2.0;
    const double spread = deg(13);
    for (int s : {-1, 1}) c.line(lx, ly, lx + 2.1 * d * std::cos(spread), ly + s * 2.1 * d * std::sin(spread), kLightDim, 1.2);
    c.dashed(lx, ly, lx + 2 * d, ly, kMuted, 1.0, 3);
    for (int k = 1; k <= 2; ++k) {
        const double rr = k * d;
        c.arc(lx, ly, rr, -deg(17), deg(17), Rgb(0.85f), 0.8);
        c.arc(lx, ly, rr, -spread, spread, kLight, 5.0);
        label(c, k == 1 ? txt(tr("area A")) : txt(tr("area 4A")), lx + rr + 8, ly - 24, 12, kInk, Align::Left, 80);
        // The patch seen face on: 1 cell at D, 2 × 2 cells of the same size at 2D.
        const double cell = 13, px = lx + rr + 8, py = ly + 16;
        for (int j = 0; j < k; ++j)
            for (int i = 0; i < k; ++i) c.rect(px + i * cell, py + j * cell, cell, cell, kLight, false, 1.2);
        // The distance, below the cone.
        const double y = ly + 2.1 * d * std::sin(spread) + 6 + 16 * (k - 1);
        c.line(lx, y, lx + rr, y, kInk, 1.0);
        c.line(lx, y - 3, lx, y + 3, kInk, 1.0);
        c.line(lx + rr, y - 3, lx + rr, y + 3, kInk, 1.0);
        label(c, k == 1 ? "D" : "2D", lx + rr / 2 + (k == 1 ? 0 : d / 2), y - 14, 12, kInk, Align::Center, 30);
    }
    c.circle(lx, ly, 6, kLight, true);
    label(c, txt(tr("light source")), lx - 24, ly - 30, 12, kInk, Align::Left, 90);
    // At the bottom, as many lines as it takes in the image's language.
    const std::string note = txt(tr("twice as far: twice as wide and twice as tall, 4× the area, ¼ the intensity, 1/D²")) + "\n" +
                             txt(tr("Ambient reflection = Ka·Ia / D²  (10.2)"));
    c.text(note, 12, H - 8 - c.textHeight(note, W - 24, 12), W - 24, 12, kMuted);
}

void diffuseCosine(Canvas& c, int W, int H) {
    const double sy = H * 0.7;
    // Two cases side by side: the same beam at θ = 0 and at θ = 60°.
    const double beam = W * 0.11;
    for (int k = 0; k < 2; ++k) {
        const double cx = W * (k == 0 ? 0.25 : 0.7), th = deg(k == 0 ? 0 : 60);
        c.line(cx - W * 0.2, sy, cx + W * 0.2, sy, kInk, 2.0);
        const Vec2 P(static_cast<float>(cx), static_cast<float>(sy));
        const Vec2 Ld = fromUp(-th);
        const double foot = beam / std::cos(th);  // the beam's footprint on the surface
        c.rect(cx - foot / 2, sy - 3, foot, 6, kLight, true);
        // The beam: five parallel rays, `beam` wide across, landing `foot` apart. They start on
        // one wavefront (a line across the beam), where the beam's width w is marked.
        const Vec2 u(1.0f, 0.0f);
        const float along = glm::dot(u, Ld);  // how much further back the right-hand rays start
        const float s0 = static_cast<float>(H * (k == 0 ? 0.3 : 0.46));
        const auto start = [&](double t) {
            return Vec2(static_cast<float>(cx + t * foot), static_cast<float>(sy)) + Ld * (s0 - along * static_cast<float>(foot * (t + 0.5)));
        };
        for (int i = 0; i <= 4; ++i) {
            if (k == 1 && i == 2) continue;  // the middle ray is where L is drawn: L alone stands for it
            const double t = -0.5 + i / 4.0;
            const Vec2 from = start(t);
            c.arrow(from.x, from.y, cx + t * foot, sy - 3, kLight, 1.4);
        }
        // The width across the beam, just behind its wavefront, and the footprint under the surface.
        // (Its name beside the line's middle; at θ = 0 left of the line, where N's arrow is not.)
        const auto dimension = [&](Vec2 a, Vec2 b, Vec2 out, Vec2 at, const std::string& name, double w) {
            c.line(a.x, a.y, b.x, b.y, kInk, 1.2);
            for (const Vec2 e : {a, b}) c.line(e.x - out.x * 5, e.y - out.y * 5, e.x + out.x * 5, e.y + out.y * 5, kInk, 1.2);
            label(c, name, at.x, at.y - 9, 13, kInk, Align::Center, w);
        };
        const Vec2 a = start(-0.5) + Ld * 8.0f, b = start(0.5) + Ld * 8.0f;
        dimension(a, b, Ld, k == 0 ? a - Vec2(14.0f, 0.0f) : (a + b) * 0.5f + Ld * 16.0f, "w", 30);
        dimension(Vec2(static_cast<float>(cx - foot / 2), static_cast<float>(sy + 12)), Vec2(static_cast<float>(cx + foot / 2), static_cast<float>(sy + 12)),
                  Vec2(0.0f, 1.0f), Vec2(static_cast<float>(cx), static_cast<float>(sy + 28)), k == 0 ? "w" : "w / cos θ", 100);
        // Short enough that N's name stays clear of the equations at the top.
        vec(c, P, fromUp(0), H * 0.44, kVecN, "N", 2.0);
        if (k == 1) {
            vec(c, P, Ld, H * 0.44, kVecL, "L", 2.0);
            angle(c, P, -th, 0, H * 0.22, kInk, "θ");
        } else {  // L = N: towards the light, straight up
            // Left of its own beam (on the right it would read as the other drawing's).
            label(c, "<b>L</b> = <b>N</b>", cx - foot / 2 - 12, sy - H * 0.17, 14, kVecL, Align::Right, 60);
        }
        label(c, k == 0 ? txt(tr("θ = 0: the whole beam on a width w")) + "\ncos 0 = 1" : txt(tr("θ = 60°: spread over w / cos θ = 2w")) + "\n" + txt(tr("half as bright: cos 60° = 0.5")),
              cx, sy + 40, 12, kInk, Align::Center, W * 0.42);
    }
    c.text(txt(tr("Lambert's law: brightness ∝ cos θ = N·L  (10.3)")) + "\n" + txt(tr("Diffuse reflection = Kd·Id·(N·L) / D²  (10.4)")), 12, 8,
           W - 24, 12, kMuted);
}

void mirror(Canvas& c, int W, int H) {
    const double sy = H * 0.78;
    c.rect(20, sy, W - 40, 8, Rgb(0.75f, 0.8f, 0.88f), true);
    c.line(20, sy, W - 20, sy, kInk, 2.0);
    label(c, txt(tr("mirror")), W - 24, sy + 10, 12, kMuted, Align::Right, 120);
    const Vec2 P(static_cast<float>(W / 2.0), static_cast<float>(sy));
    const double th = deg(45), len = H * 0.6;
    vec(c, P, fromUp(0), len * 0.82, kVecN, "N");  // shorter: its name stays under the note
    vec(c, P, fromUp(-th), len, kVecL, "L");
    vec(c, P, fromUp(th), len, kVecR, "R");
    sun(c, P.x + fromUp(-th).x * (len + 40), P.y + fromUp(-th).y * (len + 40), 8);
    angle(c, P, -th, 0, 40, kVecL, "θ");
    angle(c, P, 0, th, 40, kVecR, "θ");
    const Vec2 e1 = P + fromUp(th) * static_cast<float>(len + 40);
    eye(c, e1.x, e1.y, std::atan2(P.y - e1.y, P.x - e1.x), 11);
    label(c, txt(tr("on R: seen")), e1.x, e1.y - 28, 12, kInk, Align::Center, 130);
    const Vec2 e2 = P + fromUp(deg(72)) * static_cast<float>(len * 0.75);
    eye(c, e2.x, e2.y, std::atan2(P.y - e2.y, P.x - e2.x), 11);
    label(c, txt(tr("off R: not seen")), e2.x - 60, e2.y + 14, 12, kMuted, Align::Left, 150);
    c.text(txt(tr("angle of incidence = angle of reflection")) + "\n" + txt(tr("the viewer sees the mirrored light only along R")), 12, 8, W - 24,
           12, kMuted);
}

void phongAngle(Canvas& c, int W, int H) {
    const std::string note = txt(tr("Specular reflection = Ks·Is·cosⁿ φ / D² = Ks·Is·(R·V)ⁿ / D²  (10.5)")) + "\n" +
                             txt(tr("φ: the angle between R and V"));
    const double noteH = c.textHeight(note, W - 24, 12);
    const double sy = H * 0.8;
    c.line(20, sy, W - 20, sy, kInk, 2.0);
    const Vec2 P(static_cast<float>(W / 2.0), static_cast<float>(sy));
    // The vectors reach up to just under the note (it wraps to three lines in English).
    const double th = deg(40), ph = deg(22), len = std::min(H * 0.58, sy - 8 - noteH - 26);
    vec(c, P, fromUp(0), len, kVecN, "N");
    vec(c, P, fromUp(-th), len, kVecL, "L");
    vec(c, P, fromUp(th), len, kVecR, "R");
    vec(c, P, fromUp(th + ph), len * 0.9, kVecV, "V");
    angle(c, P, -th, 0, 36, kVecL, "θ");
    angle(c, P, 0, th, 36, kVecR, "θ");
    angle(c, P, th, th + ph, len * 0.62, kVecV, "φ");
    c.text(note, 12, 8, W - 24, 12, kMuted);
}

// ----- 10.3 ------------------------------------------------------------------------------------

// An orthographic view from azimuth `az` and elevation `el` (radians): x right, y up, z out of
// the page before the turn.
struct View {
    double cx, cy, scale, az, el;
    Vec3 turn(Vec3 p) const {
        const double x = p.x * std::cos(az) + p.z * std::sin(az), z = -p.x * std::sin(az) + p.z * std::cos(az);
        const double y = p.y * std::cos(el) - z * std::sin(el), zz = p.y * std::sin(el) + z * std::cos(el);
        return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(zz)};
    }
    Vec2 operator()(Vec3 p) const {
        const Vec3 t = turn(p);
        return {static_cast<float>(cx + scale * t.x), static_cast<float>(cy - scale * t.y)};
    }
};

void vertexNormal(Canvas& c, int W, int H) {
    // Four triangular faces around one vertex: a low square pyramid, its apex the vertex.
    const Vec3 apex(0.0f, 0.75f, 0.0f);
    const Vec3 base[4] = {{-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, {-1, 0, -1}};
    const View view{W * 0.42, H * 0.6, std::min(W, H) * 0.29, deg(30), deg(40)};
    const Vec3 light = glm::normalize(Vec3(-0.5f, 1.0f, 0.7f));
    struct Face {
        Vec3 n, centre;
        float depth;
        int index;
    };
    std::vector<Face> faces;
    Vec3 sum(0.0f);
    for (int k = 0; k < 4; ++k) {
        const Vec3 a = base[k], b = base[(k + 1) % 4];
        const Vec3 n = glm::normalize(glm::cross(b - a, apex - a));
        sum += n;
        const Vec3 centre = (a + b + apex) / 3.0f;
        faces.push_back({n, centre, view.turn(centre).z, k});
    }
    std::sort(faces.begin(), faces.end(), [](const Face& x, const Face& y) { return x.depth < y.depth; });  // far first
    for (const Face& f : faces) {
        const Vec3 a = base[f.index], b = base[(f.index + 1) % 4];
        const float s = 0.3f + 0.65f * std::max(0.0f, glm::dot(f.n, light));
        const std::vector<Vec2> tri{view(a), view(b), view(apex)};
        c.polygon(tri, Rgb(0.5f * s + 0.25f, 0.58f * s + 0.25f, 0.78f * s + 0.2f), true);
        c.polygon(tri, kInk, false, 1.0);
        const Vec2 p = view(f.centre), q = view(f.centre + 0.8f * f.n);
        c.circle(p.x, p.y, 2.5, kInk, true);
        c.arrow(p.x, p.y, q.x, q.y, kVecL, 2.0);
        // The name beyond the arrowhead, along the arrow, clear of its tip whichever way it points.
        const std::string name = fmt::format("<b>n{}</b>", f.index + 1);
        const double w = c.textWidth(name, 13), h = c.textHeight(name, 400, 13);
        const Vec2 d = glm::normalize(q - p);
        tag(c, name, q.x + d.x * (w / 2 + 6) - w / 2, q.y + d.y * (h / 2 + 6) - h / 2, 13, kVecL);
    }
    const Vec3 n = glm::normalize(sum);
    const Vec2 p = view(apex), q = view(apex + 1.0f * n);
    c.circle(p.x, p.y, 4, kInk, true);
    c.arrow(p.x, p.y, q.x, q.y, kVecR, 3.2);
    label(c, "<b>n</b>", q.x + 6, q.y - 10, 15, kVecR, Align::Left, 30);
    c.text(txt(tr("the vertex normal: the normalized sum of the normals of the faces that share the vertex")), 12, 8, W - 24, 12, kMuted);
    c.text("n = (n1 + n2 + n3 + n4) / |n1 + n2 + n3 + n4|   (10.9)", 12, H - 24, W - 24, 12, kInk, Align::Center);
}

// The classic scanline figure (Hearn & Baker's): vertices 1 (top), 2 (lower left), 3 (right);
// the scanline ys meets edge 1–2 at point 4 and edge 1–3 at point 5; p lies between. `value`
// fills the triangle.
struct ScanTriangle {
    Vec2 p1, p2, p3;
    double ys;
    Vec2 p4() const { return lerpY(p1, p2); }
    Vec2 p5() const { return lerpY(p1, p3); }
    Vec2 lerpY(Vec2 u, Vec2 w) const {
        const double t = (ys - u.y) / (w.y - u.y);
        return {static_cast<float>(u.x + t * (w.x - u.x)), static_cast<float>(ys)};
    }
    // Barycentric weights of (x, y), and whether it is inside.
    bool weights(double x, double y, double& w1, double& w2, double& w3) const {
        const double d = (p2.y - p3.y) * (p1.x - p3.x) + (p3.x - p2.x) * (p1.y - p3.y);
        w1 = ((p2.y - p3.y) * (x - p3.x) + (p3.x - p2.x) * (y - p3.y)) / d;
        w2 = ((p3.y - p1.y) * (x - p3.x) + (p1.x - p3.x) * (y - p3.y)) / d;
        w3 = 1 - w1 - w2;
        return w1 >= 0 && w2 >= 0 && w3 >= 0;
    }
};

void fillTriangle(Canvas& c, const ScanTriangle& t, const std::function<Rgb(double, double, double)>& color) {
    Image img(c.width(), c.height());  // every pixel of the surface, at the drawing's points (x, y) / zoom
    const double z = c.zoom();
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            double w1, w2, w3;
            std::uint8_t* p = img.pixel(x, y);
            const Rgb col = t.weights((x + 0.5) / z, (y + 0.5) / z, w1, w2, w3) ? color(w1, w2, w3) : kPlotBack;
            p[0] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(col.r, 0.0f, 1.0f)));
            p[1] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(col.g, 0.0f, 1.0f)));
            p[2] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(col.b, 0.0f, 1.0f)));
        }
    c.image(img, 0, 0);
    c.polygon({t.p1, t.p2, t.p3}, kInk, false, 1.5);
}

// The triangle with its vertices spanning [x0, x1] × [y0, y1]: the same shape in both drawings,
// each giving it the room its labels leave.
ScanTriangle scanTriangle(double x0, double x1, double y0, double y1) {
    auto at = [&](double u, double v) { return Vec2(static_cast<float>(x0 + u * (x1 - x0)), static_cast<float>(y0 + v * (y1 - y0))); };
    return {at(0.25, 0), at(0, 1), at(1, 0.7), y0 + 0.52 * (y1 - y0)};
}

// The scanline, from the left edge to `x1`, named at its left end (the right one meets the edge
// vectors), and the points 4 and 5 where it crosses the edges.
void scanline(Canvas& c, const ScanTriangle& t, double x1) {
    c.dashed(4, t.ys, x1, t.ys, kInk, 1.0, 4);
    label(c, "ys", 6, t.ys - 19, 13, kMuted, Align::Left, 30);
    for (Vec2 q : {t.p4(), t.p5()}) c.circle(q.x, q.y, 3.5, kInk, true);
}

// The formulas beside the triangle, at 12 units in a column from x to the drawing's right edge,
// in the middle of the drawing's height.
void formulas(Canvas& c, const std::string& text, double x, int W, int H) {
    const double w = W - 6 - x;
    c.text(text, x, std::max(8.0, (H - c.textHeight(text, w, 12)) / 2), w, 12, kInk);
}

void gouraudInterpolation(Canvas& c, int W, int H) {
    const ScanTriangle t = scanTriangle(W * 0.16, W * 0.4, H * 0.24, H * 0.9);
    const double I1 = 0.95, I2 = 0.2, I3 = 0.6;
    fillTriangle(c, t, [&](double w1, double w2, double w3) { return Rgb(static_cast<float>(w1 * I1 + w2 * I2 + w3 * I3)); });
    scanline(c, t, W * 0.46);
    const Vec2 p4 = t.p4(), p5 = t.p5();
    const Vec2 p(static_cast<float>(p4.x + 0.55 * (p5.x - p4.x)), p4.y);
    c.circle(p.x, p.y, 3.5, kVecR, true);
    label(c, "<b>I1</b>", t.p1.x, t.p1.y - 18, 13, kInk, Align::Center, 40);
    label(c, "<b>I2</b>", t.p2.x + 4, t.p2.y + 2, 13, kInk, Align::Left, 40);
    label(c, "<b>I3</b>", t.p3.x + 6, t.p3.y - 8, 13, kInk, Align::Left, 40);
    label(c, "<b>I4</b>", p4.x - 6, p4.y - 20, 13, kVecL, Align::Right, 40);
    label(c, "<b>I5</b>", p5.x + 6, p5.y - 20, 13, kVecL, Align::Left, 40);
    label(c, "<b>Ip</b>", p.x, p.y + 4, 13, kVecR, Align::Center, 40);
    // The values at 4, 5 and p by the formulas printed (their ratios are the same in the drawing's
    // downward y): the fill's values there, so that the numbers are the picture's.
    const double ys = t.ys;
    const double i4 = I1 - (I1 - I2) * (t.p1.y - ys) / (t.p1.y - t.p2.y), i5 = I1 - (I1 - I3) * (t.p1.y - ys) / (t.p1.y - t.p3.y);
    const double ip = i5 - (i5 - i4) * (p5.x - p.x) / (p5.x - p4.x);
    formulas(c,
             fmt::format("{}\n"
                         "I4 = I1 − (I1 − I2)·\n        (y1 − ys)/(y1 − y2)\n"
                         "I5 = I1 − (I1 − I3)·\n        (y1 − ys)/(y1 − y3)\n\n"
                         "{}\n"
                         "Ip = I5 − (I5 − I4)·\n        (x5 − xp)/(x5 − x4)\n\n"
                         "{}\n"
                         "I4 = {:.3f}, I5 = {:.3f}, Ip = {:.3f}",
                         bold(tr("along the edges")), bold(tr("along the scanline")),
                         escapeMarkup(fmt::format("{}\nI1 = {:.2f}, I2 = {:.2f}, I3 = {:.2f}", tr("the values of this drawing"), I1, I2, I3)), i4,
                         i5, ip),
             W * 0.5, W, H);
}

void edgeNormals(Canvas& c, int W, int H) {
    // The formulas take the right half (at 12 units "then normalized: Np / |Np|" needs 161 of its
    // 164), the triangle and its normals the left.
    const double column = W * 0.5;
    // A little left of 10-44's, so that N3 can lean out to the right, away from the scanline and
    // N5, and still end short of the formulas.
    const ScanTriangle t = scanTriangle(W * 0.14, W * 0.355, H * 0.2, H * 0.9);
    // The vertex normals as the chapter draws them: arrows in the plane of the page (x right,
    // y up), each leaning its own way; lit as if they also pointed out of the page (z = 0.8).
    const Vec2 N1(0.15f, 1.0f), N2(-0.75f, 0.62f), N3(0.8f, 0.6f);
    auto unit = [](Vec2 v) { return v / glm::length(v); };
    const Vec3 light = glm::normalize(Vec3(-0.6f, 0.5f, 0.6f));
    auto lit = [&](Vec2 n2) {
        const Vec3 n = glm::normalize(Vec3(n2.x, n2.y, 0.8f));
        const float d = std::max(0.0f, glm::dot(n, light));
        return Rgb(0.15f + 0.72f * d, 0.17f + 0.74f * d, 0.24f + 0.7f * d);
    };
    fillTriangle(c, t, [&](double w1, double w2, double w3) {  // Phong shading of these normals
        return lit(unit(float(w1) * unit(N1) + float(w2) * unit(N2) + float(w3) * unit(N3)));
    });
    scanline(c, t, t.p5().x + 14);
    const Vec2 p4 = t.p4(), p5 = t.p5();
    const float t4 = float((t.ys - t.p1.y) / (t.p2.y - t.p1.y)), t5 = float((t.ys - t.p1.y) / (t.p3.y - t.p1.y));
    const Vec2 N4 = unit((1 - t4) * unit(N1) + t4 * unit(N2)), N5 = unit((1 - t5) * unit(N1) + t5 * unit(N3));
    const Vec2 p(p4.x + 0.55f * (p5.x - p4.x), p4.y);
    const Vec2 Np = unit(0.45f * N4 + 0.55f * N5);
    const double len = H * 0.12;
    auto draw = [&](Vec2 at, Vec2 n, Rgb col, const std::string& sym) { vec(c, at, Vec2(n.x, -n.y), len, col, sym, 2.2); };
    draw(t.p1, unit(N1), kVecN, "N1");
    draw(t.p2, unit(N2), kVecN, "N2");
    draw(t.p3, unit(N3), kVecN, "N3");
    draw(p4, N4, kVecL, "N4");
    draw(p5, N5, kVecL, "N5");
    draw(p, Np, kVecR, "");
    {  // Np's name on paper: it sits over the triangle's edge
        const Vec2 tip = p + Vec2(Np.x, -Np.y) * static_cast<float>(len + 10);
        const std::string name = "<b>Np</b>";
        tag(c, name, tip.x - c.textWidth(name, 15) / 2, tip.y - 9, 15, kVecR);
    }
    c.circle(p.x, p.y, 3.5, kVecR, true);
    formulas(c,
             bold(tr("normals on the edges")) + "\n" + txt(tr("N4: N1 → N2 along the edge 1–2")) + "\n" + txt(tr("N5: N1 → N3 along the edge 1–3")) +
                 "\n" + txt(tr("(as I4 and I5 in Gouraud shading)")) + "\n\n" + bold(tr("along the scanline")) +
                 "\nNp = N5 − (N5 − N4)·\n        (x5 − xp)/(x5 − x4)\n" + txt(tr("then normalized: Np / |Np|")) + "\n\n" +
                 txt(tr("The lighting model is evaluated with Np at every pixel: so the triangle is shaded.")),
             column, W, H);
}

// The drawings, by the name figures.json gives them.
struct Entry {
    const char* name;
    void (*draw)(Canvas&, int, int);
    const char *label, *alt;
    bool words = true;  ///< the label has words to translate (false: symbols only, the same in every language)
};
const Entry kEntries[] = {
    {"pipeline", pipeline, N_("lighting and shading in the GL pipeline"),
     N_("the GL pipeline as boxes: vertices, modelview transform, lighting (highlighted), projection and clipping, viewport and "
        "rasterization, shading (highlighted), frame buffer")},
    {"paths-of-light", pathsOfLight, N_("at a surface: absorbed, reflected, transmitted"),
     N_("a ray from the sun meets a slab: part is reflected to an eye, part is refracted through it, part is absorbed")},
    {"illumination-model", illuminationModel, N_("direct light (local) and light from other surfaces (global)"),
     N_("a light, a sphere on a floor and an eye; a solid ray goes light–sphere–eye, a dashed one light–floor–sphere–eye")},
    {"ambient", ambient, N_("many indirect paths, modelled as one constant"),
     N_("left, a sphere lit from the left with many small arrows of indirect light onto its dark side; right, the same sphere "
        "with a constant Ka·Ia lifting the dark side")},
    {"distance", distance, N_("twice as far: four times the area"),
     N_("rays from a point light cut an arc of area A at distance D and of area 4A at distance 2D")},
    {"diffuse-cosine", diffuseCosine, N_("a beam of width w covers w / cos θ"),
     N_("the same beam of parallel rays hits a surface head on and at 60°: at 60° it covers twice the length, half as bright")},
    {"mirror", mirror, N_("angle of incidence = angle of reflection"),
     N_("L and R at equal angles θ on either side of N on a mirror; an eye on R sees the light, one off R does not")},
    {"phong-angle", phongAngle, N_("φ: the angle between R and V"),
     N_("N, L and R with their angles θ, and V at the angle φ from R")},
    {"vertex-normal", vertexNormal, N_("n: the average of n1 … n4"),
     N_("four shaded faces meet at a raised vertex; each has its normal n1 to n4, the vertex has their normalized sum n")},
    {"gouraud-interpolation", gouraudInterpolation, "I1, I2, I3 → I4, I5 → Ip",
     N_("a triangle filled by interpolating vertex intensities I1, I2, I3; a scanline crosses its edges at I4 and I5, Ip between, "
        "with the formulas"),
     false},
    {"edge-normals", edgeNormals, "N1, N2, N3 → N4, N5 → Np",
     N_("a triangle with vertex normals N1 to N3; on a scanline the edge normals N4 and N5 and between them Np, with the formulas"),
     false},
};

}  // namespace

const std::vector<std::string>& diagramNames() {
    static const std::vector<std::string> names = namesOf(kEntries);
    return names;
}

void addDiagram(const json& plot, FigureContext& fc) {
    const std::string name = plot.at("name").get<std::string>();
    for (const Entry& e : kEntries)
        if (name == e.name) {
            // Drawn at the manifest's size (in its units), zoomed to the cell's.
            Canvas c = fc.canvas(kPlotBack);
            e.draw(c, static_cast<int>(std::floor(fc.drawW() + 1e-6)), static_cast<int>(std::floor(fc.drawH() + 1e-6)));
            Cell cell = fc.cell(plot, "diagram", e.words ? tr(e.label) : e.label, tr(e.alt));
            cell.take(c);
            fc.cells.push_back(std::move(cell));
            return;
        }
}

}  // namespace shadelab::gallery
