// shadelab probe: the illumination equation at one pixel, term by term, in the chapter's
// symbols (Ka·Ia, Kd·Id·(N·L), Ks·Is·(R·V)^n, …), or as JSON (docs/probe.md).
#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include <shadelab/error.h>
#include <shadelab/material.h>
#include <shadelab/probe.h>
#include <shadelab/probe_json.h>
#include <shadelab/shapes.h>

#include "commands.h"
#include <shadelab/i18n_format.h>

namespace shadelab::cli {

namespace {

std::string v3(Vec3 v) { return fmt::format("({:.4f}, {:.4f}, {:.4f})", v.x, v.y, v.z); }

const char* specularSymbol(ReflectionModel m) {
    switch (m) {
        case ReflectionModel::Phong: return "Ks·Is·(R·V)^n";
        case ReflectionModel::BlinnPhong:
        case ReflectionModel::OrenNayar: return "Ks·Is·(N·H)^n";
        case ReflectionModel::CookTorrance: return "π·Is·D·G·F/(4 N·V)";
        case ReflectionModel::Lambert: return tr("(none)");
    }
    return "?";
}

const char* diffuseSymbol(ReflectionModel m) {
    switch (m) {
        case ReflectionModel::OrenNayar: return "Kd·Id·(N·L)·ON";  // times Oren–Nayar's factor
        case ReflectionModel::Phong:
        case ReflectionModel::BlinnPhong:
        case ReflectionModel::CookTorrance:
        case ReflectionModel::Lambert: return "Kd·Id·(N·L)";
    }
    return "?";
}

// "light 2 (spot)", "light 3 (area sample 1 of light 2)".
std::string lightName(std::size_t i, const PunctualLight& l) {
    if (l.sample >= 0) return trf("light {} (area sample {} of light {})", i, l.sample, l.source);
    return trf("light {} ({})", i, displayName(l.type));
}

// A material as the reader knows it: a preset by the chapter's word, GL's default, or the name.
std::string materialShown(const std::string& name) {
    if (name.empty()) return tr("GL default");
    if (name == "(inline)") return tr("(inline)");
    if (name == "(glTF default)") return tr("(glTF default)");
    if (const char* preset = materialDisplayName(name)) return preset;
    return name;
}

// A row "label = value", the '=' in the column the English rows put it in (the label padded by
// its display width: a Korean label lines up too).
std::string row(const std::string& label, std::size_t width, const std::string& value) {
    return padRight(label, width) + "= " + value;
}

// A row that prints as (0.0000, 0.0000, 0.0000).
bool isZero(Rgb c) { return std::max({std::abs(c.r), std::abs(c.g), std::abs(c.b)}) < 0.00005f; }

// One evaluation of eq. 10.7, a line per term. `brief`: rows that are 0 left out, and a light
// that adds nothing in one line that says why.
void printEvaluation(const ProbeResult& r, const Evaluation& e, Rgb clamped, const std::string& indent, bool brief) {
    const ReflectionModel m = r.reflection.model;
    fmt::print("{}P = {}   N = {}   V = {}\n", indent, v3(e.at.P), v3(e.at.N), v3(e.at.V));
    const char* diffuse = diffuseSymbol(m);
    for (std::size_t i = 0; i < e.lights.size(); ++i) {
        const LightTerms& t = e.lights[i];
        const PunctualLight& l = r.lights[i];
        const std::string what = lightName(i, l);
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
            for (const auto& [name, v] : {std::pair<const char*, Rgb>{NC_("probe term", "ambient"), amb},
                                          {NC_("probe term", "diffuse"), dif},
                                          {NC_("probe term", "specular"), spec}})
                if (!(brief && isZero(v))) sums += fmt::format("  Σ {} = {}", trc("probe term", name), v3(v));
            fmt::print("{}{}\n", indent,
                       sums.empty() ? trf("area light {} ({} samples):  adds nothing", l.source, n)
                                    : trf("area light {} ({} samples):{}", l.source, n, sums));
        };
        if (brief && isZero(t.ambient) && isZero(t.diffuse) && isZero(t.specular)) {
            fmt::print("{}{}\n", indent, because.empty() ? trf("{}: adds nothing", what) : trf("{}: adds nothing: {}", what, because));
            areaSum();
            continue;
        }
        fmt::print("{}{}: L = {}", indent, what, v3(t.inc.L));
        if (l.type != PunctualLight::Type::Directional) fmt::print("  D = {:.4f}", t.inc.distance);
        fmt::print("  f_att = {:.5f}  f_spot = {:.5f}  N·L = {:.5f}{}\n", t.inc.fAtt, t.inc.fSpot, t.NoL,
                   !t.shadowed ? std::string()
                   : t.occluder >= 0
                       ? trf("  in shadow: object {} blocks it (no diffuse, no specular)", t.occluder)
                       : std::string(tr("  in shadow: the segment to the light is blocked (no diffuse, no specular)")));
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
        if (specular) fmt::print("{}    {}= {}\n", indent, padRight(std::string("f_att·f_spot·") + specularSymbol(m), 31), v3(t.specular));
        areaSum();
    }
    if (!(brief && isZero(e.emission))) fmt::print("{}Ke                               = {}\n", indent, v3(e.emission));
    if (!(brief && isZero(e.globalAmbient))) fmt::print("{}Ka·A                             = {}\n", indent, v3(e.globalAmbient));
    fmt::print("{}I = Ke + Ka·A + Σ(…)             = {}\n", indent, v3(e.sum));
    fmt::print("{}{}\n", indent, row(tr("clamped"), 33, v3(clamped)));
}

void printHuman(const ProbeResult& r, bool brief) {
    // Supersampled: the terms are the centre sample's, and so is this 8-bit value; the pixel's
    // (their mean) comes last.
    const std::array<std::uint8_t, 3>& b8 = r.supersample ? r.supersample->sample : r.rgb8;
    if (r.supersample)
        fmt::print("{}", trf("pixel ({}, {}), its sample ({}, {}) of {}: ", r.x, r.y, r.supersample->sampleX, r.supersample->sampleY,
                             r.supersample->k * r.supersample->k));
    else
        fmt::print("{}", trf("pixel ({}, {}): ", r.x, r.y));
    auto supersampled = [&] {
        if (r.supersample) fmt::print("{}\n", trf("supersampled: {}", describe(*r.supersample, r.rgb8)));
    };
    if (!r.hit) {
        fmt::print("{}\n", trf("no surface; background {} → 8-bit ({}, {}, {})", v3(r.background), b8[0], b8[1], b8[2]));
        supersampled();
        return;
    }
    const std::string shape = shapeDisplayName(r.shape), material = materialShown(r.material);
    fmt::print("{}\n", r.frontFacing ? trf("object {} ({}, material {}), face {}, triangle {}, front face", r.object, shape, material,
                                           r.face, r.triangle)
                                     : trf("object {} ({}, material {}), face {}, triangle {}, back face", r.object, shape, material,
                                           r.face, r.triangle));
    fmt::print("{}", trf("shading {}, reflection {}", displayName(r.shading), displayName(r.reflection.model)));
    if (r.reflection.model == ReflectionModel::CookTorrance)
        fmt::print("{}", trf(" ({} D, {} G)", displayName(r.reflection.microfacet.distribution),
                             displayName(r.reflection.microfacet.geometry)));
    fmt::print("\n{}\n", trf("surface point seen: {}", v3(r.position)));
    if (r.texture) {
        const ProbeTexture& t = *r.texture;
        const TextureSample& s = t.sample;
        fmt::print("{}\n", trf("texture '{}' ({}×{}, {} levels) at (s, t) = ({:.5f}, {:.5f}): ρ = {:.4f} texels per pixel, λ = log2 ρ = {:.4f}",
                               t.name, t.width, t.height, t.levels, s.st.x, s.st.y, s.rho, s.lambda));
        if (!(s.lambda > 0.0f)) fmt::print("{}", tr("  magnified: bilinear on level 0"));
        else if (s.level == s.level2) fmt::print("{}", trf("  minified past the last level: bilinear on level {}", s.level));
        else fmt::print("{}", trf("  minified: bilinear on levels {} and {}, mixed {:.4f} : {:.4f}", s.level, s.level2, 1.0f - s.mix, s.mix));
        fmt::print("{}\n", trf(" → texel {} (linear)", v3(s.value)));
        fmt::print("{}\n", trf("  Kd × texel = {}", v3(t.kd)));
    }
    switch (r.shading) {
        case ShadingMode::Phong:
            fmt::print("{}\n", tr("Phong shading: N interpolated from the vertex normals and renormalized, lit here:"));
            printEvaluation(r, r.evaluations[0], r.evaluationsClamped[0], "  ", brief);
            break;
        case ShadingMode::Flat:
            fmt::print("{}\n", r.flatSource == FlatSource::Provoking
                                   ? tr("flat shading: the whole face has one colour, lit at its last vertex with that vertex's normal "
                                        "(GL's rule):")
                                   : tr("flat shading: the whole face has one colour, lit at its centroid with the face normal (the "
                                        "chapter's rule):"));
            printEvaluation(r, r.evaluations[0], r.evaluationsClamped[0], "  ", brief);
            break;
        case ShadingMode::Gouraud:
            fmt::print("{}\n", trf("Gouraud shading: the three vertices are lit, clamped, and interpolated with weights "
                                   "({:.5f}, {:.5f}, {:.5f}):", r.weights.x, r.weights.y, r.weights.z));
            for (int k = 0; k < 3; ++k) {
                fmt::print("  {}\n", trf("vertex {} (weight {:.5f}):", k, r.weights[k]));
                printEvaluation(r, r.evaluations[k], r.evaluationsClamped[k], "    ", brief);
            }
            if (!r.texture) fmt::print("{}\n", row(tr("Σ weightᵢ·clampedᵢ"), 35, v3(r.color)));
            break;
    }
    if (r.texture && r.shading != ShadingMode::Phong) {
        fmt::print("{}\n", trf("textured {}: the diffuse terms were lit apart (Kd, no texel) and the rest without them, each clamped;",
                               displayName(r.shading)));
        fmt::print("{}\n", trf("  rest (Ke + Ka·A + Σ ambient + specular) = {}", v3(r.texture->rest)));
        fmt::print("{}\n", trf("  diffuse (Σ f_att·f_spot·Kd·Id·max(N·L, 0)) = {}", v3(r.texture->diffuse)));
        fmt::print("{}\n", trf("  rest + texel × diffuse = {}", v3(r.color)));
    }
    fmt::print("{}\n", r.srgb ? trf("8-bit (sRGB-encoded): ({}, {}, {})", b8[0], b8[1], b8[2])
                              : trf("8-bit: ({}, {}, {})", b8[0], b8[1], b8[2]));
    fmt::print("{}\n", trf("why: {}", describe(dominantTerm(r))));
    supersampled();
}

}  // namespace

Command addProbe(CLI::App& app) {
    auto* cmd = app.add_subcommand("probe", tr("Explain one pixel: the illumination equation, term by term"));
    cmd->footer(tr("Runs the CPU renderer's own pipeline for one pixel and prints every term of eq. 10.7 that\n"
                   "made its colour; the 8-bit value is what `shadelab render` writes there. In a supersampled\n"
                   "scene (render.supersample K) it explains the sample nearest the pixel centre, and says the\n"
                   "pixel is the mean of K² samples, with their smallest and largest value per channel.\n"
                   "Examples:\n"
                   "  shadelab probe scenes/shading.json --pixel 450,130\n"
                   "  shadelab probe scenes/shading.json --pixel 450,130 --brief\n"
                   "  shadelab probe scenes/shading.json --pixel 450,130 --shading gouraud --json\n"
                   "Each light says why its terms are zero where they are (outside the cone, with the angle\n"
                   "beside the cutoff; facing away; in shadow; attenuated), and the last line names the term\n"
                   "that makes most of the colour."));
    auto opts = std::make_shared<SceneOptions>();
    auto pixel = std::make_shared<std::string>();
    auto asJson = std::make_shared<bool>(false);
    auto brief = std::make_shared<bool>(false);
    addSceneOptions(*cmd, *opts, false);
    cmd->add_option("--pixel", *pixel, tr("The pixel X,Y (row 0 at the top)"))->required();
    cmd->add_flag("--json", *asJson, tr("Print one JSON object (schema: docs/probe.schema.json)"));
    cmd->add_flag("--brief", *brief, tr("Leave out the terms that are 0; a light that adds nothing in one line that says why"));
    return {cmd, [opts, pixel, asJson, brief] {
                // Two integers that fit an image side (sscanf's %d would wrap 99999999999 silently).
                long long xl = 0, yl = 0;
                char tail = 0;
                if (std::sscanf(pixel->c_str(), "%lld,%lld%c", &xl, &yl, &tail) != 2)
                    throw InputError(trf("--pixel {}: expected X,Y, two integers, e.g. --pixel 120,80", *pixel));
                if (xl < 0 || yl < 0 || xl >= kMaxImageSide || yl >= kMaxImageSide)
                    throw InputError(trf("--pixel {}: expected X,Y in 0..{} (an image has at most {} pixels a side)", *pixel,
                                         kMaxImageSide - 1, kMaxImageSide));
                const int x = static_cast<int>(xl), y = static_cast<int>(yl);
                const Scene scene = loadScene(*opts);
                const ProbeResult r = probePixel(scene, x, y, opts->simd);
                if (*asJson) fmt::print("{}\n", probeToJson(r).dump(2));
                else printHuman(r, *brief);
                return 0;
            }};
}

}  // namespace shadelab::cli
