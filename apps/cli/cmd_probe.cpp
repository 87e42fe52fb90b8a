// shadelab probe: the illumination equation at one pixel, term by term, in the chapter's
// symbols (Ka·Ia, Kd·Id·(N·L), Ks·Is·(R·V)^n, …), or as JSON (docs/probe.md).
#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include <shadelab/error.h>
#include <shadelab/probe.h>
#include <shadelab/probe_json.h>

#include "commands.h"

namespace shadelab::cli {

namespace {

std::string v3(Vec3 v) { return fmt::format("({:.4f}, {:.4f}, {:.4f})", v.x, v.y, v.z); }

const char* specularSymbol(ReflectionModel m) {
    switch (m) {
        case ReflectionModel::Phong: return "Ks·Is·(R·V)^n";
        case ReflectionModel::BlinnPhong:
        case ReflectionModel::OrenNayar: return "Ks·Is·(N·H)^n";
        case ReflectionModel::CookTorrance: return "π·Is·D·G·F/(4 N·V)";
        case ReflectionModel::Lambert: return "(none)";
    }
    return "?";
}

const char* lightName(const PunctualLight& l) {
    if (l.sample >= 0) return "area sample";
    return nameOf(l.type).data();  // the table's names are literals
}

// A row that prints as (0.0000, 0.0000, 0.0000).
bool isZero(Rgb c) { return std::max({std::abs(c.r), std::abs(c.g), std::abs(c.b)}) < 0.00005f; }

// One evaluation of eq. 10.7, a line per term. `brief`: rows that are 0 left out, and a light
// that adds nothing in one line that says why.
void printEvaluation(const ProbeResult& r, const Evaluation& e, Rgb clamped, const std::string& indent, bool brief) {
    const ReflectionModel m = r.reflection.model;
    fmt::print("{}P = {}   N = {}   V = {}\n", indent, v3(e.at.P), v3(e.at.N), v3(e.at.V));
    const char* diffuse = m == ReflectionModel::OrenNayar ? "Kd·Id·(N·L)·ON" : "Kd·Id·(N·L)";
    for (std::size_t i = 0; i < e.lights.size(); ++i) {
        const LightTerms& t = e.lights[i];
        const PunctualLight& l = r.lights[i];
        std::string what = fmt::format("light {} ({}", i, lightName(l));
        if (l.sample >= 0) what += fmt::format(" {} of light {}", l.sample, l.source);
        what += ")";
        const LightWhy why = explainLight(l, t);
        const std::string because = describe(why);
        // After an area light's last sample: the sums of its samples' terms.
        auto areaSum = [&] {
            if (l.sample < 0 || (i + 1 < e.lights.size() && r.lights[i + 1].source == l.source)) return;
            Rgb amb(0.0f), dif(0.0f), spec(0.0f);
            std::size_t n = 0;
            for (std::size_t k = i + 1; k-- > 0 && r.lights[k].source == l.source && r.lights[k].sample >= 0;) {
                amb += e.lights[k].ambient;
                dif += e.lights[k].diffuse;
                spec += e.lights[k].specular;
                ++n;
            }
            std::string sums;
            for (const auto& [name, v] : {std::pair<const char*, Rgb>{"ambient", amb}, {"diffuse", dif}, {"specular", spec}})
                if (!(brief && isZero(v))) sums += fmt::format("  Σ {} = {}", name, v3(v));
            fmt::print("{}area light {} ({} samples):{}\n", indent, l.source, n, sums.empty() ? std::string("  adds nothing") : sums);
        };
        if (brief && isZero(t.ambient) && isZero(t.diffuse) && isZero(t.specular)) {
            fmt::print("{}{}: adds nothing{}\n", indent, what, because.empty() ? "" : ": " + because);
            areaSum();
            continue;
        }
        fmt::print("{}{}: L = {}", indent, what, v3(t.inc.L));
        if (l.type != PunctualLight::Type::Directional) fmt::print("  D = {:.4f}", t.inc.distance);
        fmt::print("  f_att = {:.5f}  f_spot = {:.5f}  N·L = {:.5f}{}\n", t.inc.fAtt, t.inc.fSpot, t.NoL,
                   !t.shadowed ? std::string()
                   : t.occluder >= 0
                       ? fmt::format("  in shadow: object {} blocks it (no diffuse, no specular)", t.occluder)
                       : std::string("  in shadow: the segment to the light is blocked (no diffuse, no specular)"));
        if (!because.empty() && why.zero != LightWhy::Zero::Shadowed) fmt::print("{}    {}\n", indent, because);
        const bool specular = !(brief && isZero(t.specular));
        switch (m) {
            case ReflectionModel::Phong:
                if (specular) fmt::print("{}    R = {}  R·V = {:.5f}  (R·V)^n = {:.6f}\n", indent, v3(t.R), t.RoV, t.specFactor);
                break;
            case ReflectionModel::OrenNayar:
                fmt::print("{}    ON = A + B·max(0, cos(φi−φr))·sin a·tan b = {:.5f}\n", indent, t.orenNayar);
                [[fallthrough]];
            case ReflectionModel::BlinnPhong:
                if (specular) fmt::print("{}    H = {}  N·H = {:.5f}  (N·H)^n = {:.6f}\n", indent, v3(t.H), t.NoH, t.specFactor);
                break;
            case ReflectionModel::CookTorrance:
                if (!specular) break;
                fmt::print("{}    H = {}  N·H = {:.5f}  N·V = {:.5f}  V·H = {:.5f}\n", indent, v3(t.H), t.NoH, t.NoV, t.VoH);
                fmt::print("{}    D = {:.5f}  G = {:.5f}  F = {}\n", indent, t.D, t.G, v3(t.F));
                break;
            case ReflectionModel::Lambert: break;
        }
        if (!(brief && isZero(t.ambient))) fmt::print("{}    f_att·f_spot·Ka·Ia             = {}\n", indent, v3(t.ambient));
        if (!(brief && isZero(t.diffuse))) fmt::print("{}    f_att·f_spot·{:<18}= {}\n", indent, diffuse, v3(t.diffuse));
        if (specular) fmt::print("{}    f_att·f_spot·{:<18}= {}\n", indent, specularSymbol(m), v3(t.specular));
        areaSum();
    }
    if (!(brief && isZero(e.emission))) fmt::print("{}Ke                               = {}\n", indent, v3(e.emission));
    if (!(brief && isZero(e.globalAmbient))) fmt::print("{}Ka·A                             = {}\n", indent, v3(e.globalAmbient));
    fmt::print("{}I = Ke + Ka·A + Σ(…)             = {}\n", indent, v3(e.sum));
    fmt::print("{}clamped                          = {}\n", indent, v3(clamped));
}

void printHuman(const ProbeResult& r, bool brief) {
    fmt::print("pixel ({}, {}): ", r.x, r.y);
    if (!r.hit) {
        fmt::print("no surface; background {} → 8-bit ({}, {}, {})\n", v3(r.background), r.rgb8[0], r.rgb8[1], r.rgb8[2]);
        return;
    }
    fmt::print("object {} ({}, material {}), face {}, triangle {}, {} face\n", r.object, r.shape,
               r.material.empty() ? "GL default" : r.material, r.face, r.triangle, r.frontFacing ? "front" : "back");
    fmt::print("shading {}, reflection {}", nameOf(r.shading), nameOf(r.reflection.model));
    if (r.reflection.model == ReflectionModel::CookTorrance)
        fmt::print(" ({} D, {} G)", nameOf(r.reflection.microfacet.distribution), nameOf(r.reflection.microfacet.geometry));
    fmt::print("\nsurface point seen: {}\n", v3(r.position));
    if (r.texture) {
        const ProbeTexture& t = *r.texture;
        const TextureSample& s = t.sample;
        fmt::print("texture '{}' ({}×{}, {} levels) at (s, t) = ({:.5f}, {:.5f}): ρ = {:.4f} texels per pixel, λ = log2 ρ = {:.4f}\n",
                   t.name, t.width, t.height, t.levels, s.st.x, s.st.y, s.rho, s.lambda);
        if (!(s.lambda > 0.0f)) fmt::print("  magnified: bilinear on level 0");
        else if (s.level == s.level2) fmt::print("  minified past the last level: bilinear on level {}", s.level);
        else fmt::print("  minified: bilinear on levels {} and {}, mixed {:.4f} : {:.4f}", s.level, s.level2, 1.0f - s.mix, s.mix);
        fmt::print(" → texel {} (linear)\n", v3(s.value));
        fmt::print("  Kd × texel = {}\n", v3(t.kd));
    }
    switch (r.shading) {
        case ShadingMode::Phong:
            fmt::print("Phong shading: N interpolated from the vertex normals and renormalized, lit here:\n");
            printEvaluation(r, r.evaluations[0], r.evaluationsClamped[0], "  ", brief);
            break;
        case ShadingMode::Flat:
            fmt::print("flat shading: the whole face has one colour, lit {}:\n",
                       r.flatSource == FlatSource::Provoking ? "at its last vertex with that vertex's normal (GL's rule)"
                                                              : "at its centroid with the face normal (the chapter's rule)");
            printEvaluation(r, r.evaluations[0], r.evaluationsClamped[0], "  ", brief);
            break;
        case ShadingMode::Gouraud:
            fmt::print("Gouraud shading: the three vertices are lit, clamped, and interpolated with weights "
                       "({:.5f}, {:.5f}, {:.5f}):\n", r.weights.x, r.weights.y, r.weights.z);
            for (int k = 0; k < 3; ++k) {
                fmt::print("  vertex {} (weight {:.5f}):\n", k, r.weights[k]);
                printEvaluation(r, r.evaluations[k], r.evaluationsClamped[k], "    ", brief);
            }
            if (!r.texture) fmt::print("Σ weightᵢ·clampedᵢ                 = {}\n", v3(r.color));
            break;
    }
    if (r.texture && r.shading != ShadingMode::Phong) {
        fmt::print("textured {}: the diffuse terms were lit apart (Kd, no texel) and the rest without them, each clamped;\n",
                   nameOf(r.shading));
        fmt::print("  rest (Ke + Ka·A + Σ ambient + specular) = {}\n", v3(r.texture->rest));
        fmt::print("  diffuse (Σ f_att·f_spot·Kd·Id·max(N·L, 0)) = {}\n", v3(r.texture->diffuse));
        fmt::print("  rest + texel × diffuse = {}\n", v3(r.color));
    }
    fmt::print("8-bit{}: ({}, {}, {})\n", r.srgb ? " (sRGB-encoded)" : "", r.rgb8[0], r.rgb8[1], r.rgb8[2]);
    fmt::print("why: {}\n", describe(dominantTerm(r)));
}

}  // namespace

Command addProbe(CLI::App& app) {
    auto* cmd = app.add_subcommand("probe", "Explain one pixel: the illumination equation, term by term");
    cmd->footer(
        "Runs the CPU renderer's own pipeline for one pixel and prints every term of eq. 10.7 that\n"
        "made its colour; the 8-bit value is what `shadelab render` writes there.\n"
        "Examples:\n"
        "  shadelab probe scenes/shading.json --pixel 450,130\n"
        "  shadelab probe scenes/shading.json --pixel 450,130 --brief\n"
        "  shadelab probe scenes/shading.json --pixel 450,130 --shading gouraud --json\n"
        "Each light says why its terms are zero where they are (outside the cone, with the angle\n"
        "beside the cutoff; facing away; in shadow; attenuated), and the last line names the term\n"
        "that makes most of the colour.");
    auto opts = std::make_shared<SceneOptions>();
    auto pixel = std::make_shared<std::string>();
    auto asJson = std::make_shared<bool>(false);
    auto brief = std::make_shared<bool>(false);
    addSceneOptions(*cmd, *opts, false);
    cmd->add_option("--pixel", *pixel, "The pixel X,Y (row 0 at the top)")->required();
    cmd->add_flag("--json", *asJson, "Print one JSON object (schema: docs/probe.schema.json)");
    cmd->add_flag("--brief", *brief, "Leave out the terms that are 0; a light that adds nothing in one line that says why");
    return {cmd, [opts, pixel, asJson, brief] {
                // Two integers that fit an image side (sscanf's %d would wrap 99999999999 silently).
                long long xl = 0, yl = 0;
                char tail = 0;
                if (std::sscanf(pixel->c_str(), "%lld,%lld%c", &xl, &yl, &tail) != 2)
                    throw InputError(fmt::format("--pixel {}: expected X,Y, two integers, e.g. --pixel 120,80", *pixel));
                if (xl < 0 || yl < 0 || xl >= kMaxImageSide || yl >= kMaxImageSide)
                    throw InputError(fmt::format("--pixel {}: expected X,Y in 0..{} (an image has at most {} pixels a side)",
                                                 *pixel, kMaxImageSide - 1, kMaxImageSide));
                const int x = static_cast<int>(xl), y = static_cast<int>(yl);
                const Scene scene = loadScene(*opts);
                const ProbeResult r = probePixel(scene, x, y, opts->simd);
                if (*asJson) fmt::print("{}\n", probeToJson(r).dump(2));
                else printHuman(r, *brief);
                return 0;
            }};
}

}  // namespace shadelab::cli
