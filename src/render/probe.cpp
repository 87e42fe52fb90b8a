#include <shadelab/probe.h>

#include <shadelab/error.h>
#include <shadelab/render.h>
#include <shadelab/supersample.h>

#include <algorithm>
#include <cmath>

#include "render/frame.h"
#include "util/i18n_text.h"

namespace shadelab {

namespace {

Evaluation evaluate(const detail::FrameData& f, const detail::KernelTable& k, const detail::ObjectFrame& o, Vec3 P, Vec3 N,
                    std::uint32_t face = detail::FrameData::kNoFace, const Rgb* texel = nullptr) {
    Evaluation e;
    e.sum = k.evaluate(f, o, P, N, face, texel, e.at, e.lights);
    e.emission = o.material.ke;
    e.globalAmbient = o.material.ka * f.ambient;
    return e;
}


// One sample: pixel (x, y) of the scene as rendered with one sample a pixel.
ProbeResult probeSample(const Scene& scene, int x, int y, std::string_view simd) {
    // The frame as the renderer builds it.
    const detail::KernelTable& k = detail::kernelsFor(simd);
    RenderOptions options;
    options.simd = std::string(simd);
    detail::FrameData f;
    NormalCache normals;
    detail::WorkerPool pool(1);
    detail::beginFrame(scene, options, k, normals, f);
    f.allPlanes = true;  // the weights are reported for flat shading too
    detail::runGeometry(f, k, pool);

    ProbeResult r;
    r.x = x;
    r.y = y;
    r.background = f.background;
    r.srgb = f.srgb;
    r.shadows = f.occlusion != nullptr;
    r.lights = f.lights;
    // The visible triangle: the renderer's tiles see their triangles in this order (chunks in
    // submission order, each chunk's triangles in order), and the first of equal depths wins.
    const raster::ScreenTriangle* hit = nullptr;
    float depth = 1.0f;
    for (const detail::TriangleChunk& ch : f.chunks)
        for (const raster::ScreenTriangle& t : ch.tris) {
            if (!raster::covers(t, x, y)) continue;
            const float z = raster::depthAt(t, x, y);
            if (raster::depthPasses(z, depth)) {
                depth = z;
                hit = &t;
            }
        }
    if (!hit) {
        r.color = r.clamped = saturate(f.background);
        for (int c = 0; c < 3; ++c) r.rgb8[c] = f.backgroundBytes[c];
        return r;
    }
    const raster::ScreenTriangle& t = *hit;
    const detail::ObjectFrame& o = f.objects[t.object];
    const Mesh& mesh = *o.mesh;
    const int side = (f.twoSided && !t.frontFacing()) ? 1 : 0;
    const std::uint32_t localFace = t.face - o.firstFace;

    r.hit = true;
    r.object = static_cast<int>(t.object);
    r.shape = scene.objects[t.object].shape;
    r.material = scene.objects[t.object].materialName;
    r.face = localFace;
    // The triangle's index in the object: the fans of the faces before, then its place in its fan.
    std::uint32_t triangle = 0;
    for (std::uint32_t lf = 0; lf < localFace; ++lf) triangle += mesh.faceStart[lf + 1] - mesh.faceStart[lf] - 2;
    for (std::uint32_t c = mesh.faceStart[localFace] + 1; c + 1 < mesh.faceStart[localFace + 1]; ++c, ++triangle)
        if (o.firstVertex + mesh.corners[c + (o.mirrored ? 1 : 0)] == t.vertex[1] &&
            o.firstVertex + mesh.corners[c + (o.mirrored ? 0 : 1)] == t.vertex[2])
            break;
    r.triangle = triangle;
    r.frontFacing = t.frontFacing();
    r.shading = o.shading;
    r.flatSource = f.flatSource;
    r.reflection = o.reflection;
    r.weights = raster::pixelWeights(t, x, y);
    for (int c = 0; c < 3; ++c) r.triangleVertices[c] = f.P[t.vertex[c]];
    const Vec3 b = r.weights;
    for (int c = 0; c < 3; ++c)
        r.position[c] = b.x * r.triangleVertices[0][c] + b.y * r.triangleVertices[1][c] + b.z * r.triangleVertices[2][c];

    // What the raster pass stored at this pixel, and the evaluations that made it.
    float attr[detail::kAttributes];
    k.interpolate(f, t, x, y, attr);
    const Vec3 first(attr[0], attr[1], attr[2]);
    const Rgb* texel = nullptr;
    if (o.texture) {
        ProbeTexture& pt = r.texture.emplace();
        pt.name = o.texture->name;
        pt.width = o.texture->width();
        pt.height = o.texture->height();
        pt.levels = static_cast<int>(o.texture->levels.size());
        sampleTexture(*o.texture, attr[6], attr[7], attr[8], &pt.sample);
        pt.kd = o.material.kd * pt.sample.value;
        texel = &pt.sample.value;
    }
    switch (o.shading) {
        case ShadingMode::Phong: {
            const Vec3 N = k.phongNormal(f, Vec3(attr[3], attr[4], attr[5]), t.face, side == 1);
            r.evaluations.push_back(evaluate(f, k, o, first, N, t.face, texel));  // a Phong pixel lies on its face
            r.color = r.evaluations[0].sum;
            break;
        }
        case ShadingMode::Flat: {
            const Vec3 N = side ? -f.faceN[t.face] : f.faceN[t.face];
            r.evaluations.push_back(evaluate(f, k, o, f.faceP[t.face], N));
            r.color = r.evaluations[0].sum;  // the pixel is the face's colour, clamp(sum)
            break;
        }
        case ShadingMode::Gouraud:
            for (int c = 0; c < 3; ++c) {
                const std::uint32_t v = t.vertex[c];
                r.evaluations.push_back(evaluate(f, k, o, f.P[v], side ? -f.N[v] : f.N[v]));
            }
            r.color = first;  // Σ weightᵢ·clamp(vertex colourᵢ)
            break;
    }
    if (texel && o.shading != ShadingMode::Phong) {  // the split colours, as the resolve pass adds them
        r.texture->rest = first;
        r.texture->diffuse = Vec3(attr[3], attr[4], attr[5]);
        r.color = first + *texel * r.texture->diffuse;
    }
    // Shadows: which object blocks each shadowed light (the probe's own question; the renderer
    // asks only whether one does).
    if (f.occlusion)
        for (Evaluation& e : r.evaluations)
            for (LightTerms& lt : e.lights) {
                if (!lt.shadowed) continue;
                const PunctualLight& l = f.lights[static_cast<std::size_t>(lt.index)];
                const auto blocker = l.type == PunctualLight::Type::Directional
                                         ? f.occlusion->firstOccluderTowards(e.at.P, -l.direction)
                                         : f.occlusion->firstOccluder(e.at.P, l.position);
                if (blocker) lt.occluder = static_cast<int>(blocker->object);
            }
    for (const auto& e : r.evaluations) r.evaluationsClamped.push_back(saturate(e.sum));
    r.clamped = saturate(r.color);
    k.toBytes(&r.color[0], 1, f.srgb, r.rgb8.data());
    return r;
}

}  // namespace

ProbeResult probePixel(const Scene& scene, int x, int y, std::string_view simd) {
    if (x < 0 || y < 0 || x >= scene.image.width || y >= scene.image.height)
        throw InputError(fillFields(i18n::tr("--pixel {},{} is outside the {}×{} image (x in 0..{}, y in 0..{}, row 0 at the top)"),
                                    {std::to_string(x), std::to_string(y), std::to_string(scene.image.width),
                                     std::to_string(scene.image.height), std::to_string(scene.image.width - 1),
                                     std::to_string(scene.image.height - 1)}));
    const int n = scene.render.supersample;
    if (n <= 1) return probeSample(scene, x, y, simd);
    // Supersampled: the sample nearest the pixel centre explained, and the pixel's k² samples
    // rendered (as renderCpu renders them) for their mean, which is the pixel, and their spread.
    const Scene samples = samplesScene(scene);
    const int c = centreSample(n);
    ProbeResult r = probeSample(samples, n * x + c, n * y + c, simd);
    RenderOptions options;
    options.simd = std::string(simd);
    CpuRenderer renderer(options);
    Image img;
    renderer.render(samples, img);
    ProbeSupersample ss;
    ss.k = n;
    ss.sampleX = n * x + c;
    ss.sampleY = n * y + c;
    ss.sample = r.rgb8;
    std::vector<std::uint8_t> block;
    for (int ch = 0; ch < 3; ++ch) {
        block.clear();
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) block.push_back(img.pixel(n * x + i, n * y + j)[ch]);
        ss.min[ch] = *std::min_element(block.begin(), block.end());
        ss.max[ch] = *std::max_element(block.begin(), block.end());
        r.rgb8[ch] = boxFilterValue(block.data(), static_cast<int>(block.size()), scene.render.encoding);
    }
    r.x = x;
    r.y = y;
    r.supersample = ss;
    return r;
}

// ----- explanations ------------------------------------------------------------------------

namespace {

constexpr float kStep = 1.0f / 255.0f;
constexpr double kDegrees = 180.0 / 3.14159265358979323846;

float channels(Rgb c) { return c.r + c.g + c.b; }

}  // namespace

LightWhy explainLight(const PunctualLight& light, const LightTerms& t) {
    LightWhy w;
    w.attenuation = t.inc.fAtt * t.inc.fSpot;
    if (light.hasCone) {
        const float cosAngle = glm::clamp(glm::dot(-t.inc.L, light.direction), -1.0f, 1.0f);
        w.spotAngle = static_cast<float>(std::acos(cosAngle) * kDegrees);
        w.cutoff = static_cast<float>(std::acos(glm::clamp(light.cosCutoff, -1.0f, 1.0f)) * kDegrees);
    }
    if (t.inc.fSpot <= 0.0f) w.zero = LightWhy::Zero::OutsideCone;
    else if (t.NoL <= 0.0f) w.zero = LightWhy::Zero::FacingAway;
    else if (t.shadowed) w.zero = LightWhy::Zero::Shadowed;
    else if (std::max({t.diffuse.r, t.diffuse.g, t.diffuse.b, t.specular.r, t.specular.g, t.specular.b}) < kStep &&
             w.attenuation < 1.0f && light.sample < 0)  // an area light's samples add up: each alone may be faint
        w.zero = LightWhy::Zero::Faint;
    return w;
}

std::string_view nameOf(LightWhy::Zero z) {
    switch (z) {
        case LightWhy::Zero::OutsideCone: return "outside_cone";
        case LightWhy::Zero::FacingAway: return "facing_away";
        case LightWhy::Zero::Shadowed: return "shadowed";
        case LightWhy::Zero::Faint: return "faint";
        case LightWhy::Zero::None: break;
    }
    return "lit";
}

DominantTerm dominantTerm(const ProbeResult& r) {
    DominantTerm d;
    if (!r.hit || r.evaluations.empty()) return d;
    // Each evaluation's weight in the pixel: Gouraud's vertex weights, else 1.
    std::vector<float> weight(r.evaluations.size(), 1.0f);
    if (r.shading == ShadingMode::Gouraud)
        for (std::size_t v = 0; v < weight.size() && v < 3; ++v) weight[v] = r.weights[static_cast<int>(v)];
    const std::size_t nl = r.evaluations.front().lights.size();
    // An area light's samples count together, as one light: group g of light i is the first
    // punctual light of its scene light (itself for the others).
    std::vector<std::size_t> group(nl);
    for (std::size_t i = 0; i < nl; ++i)
        group[i] = i > 0 && i < r.lights.size() && r.lights[i].sample > 0 && r.lights[i].source == r.lights[i - 1].source ? group[i - 1] : i;
    // Terms in a fixed order: Ke, Ka·A, then per light (group) ambient, diffuse, specular.
    std::vector<float> amount(2 + 3 * nl, 0.0f);
    float total = 0.0f;
    for (std::size_t e = 0; e < r.evaluations.size(); ++e) {
        const Evaluation& ev = r.evaluations[e];
        const float w = weight[e];
        amount[0] += w * channels(ev.emission);
        amount[1] += w * channels(ev.globalAmbient);
        for (std::size_t i = 0; i < nl && i < ev.lights.size(); ++i) {
            const std::size_t g = group[i];
            amount[2 + 3 * g] += w * channels(ev.lights[i].ambient);
            amount[3 + 3 * g] += w * channels(ev.lights[i].diffuse);
            amount[4 + 3 * g] += w * channels(ev.lights[i].specular);
        }
    }
    for (float a : amount) total += a;
    const std::size_t best = static_cast<std::size_t>(std::max_element(amount.begin(), amount.end()) - amount.begin());
    if (!(total > 0.0f) || !(amount[best] > 0.0f)) return d;
    d.share = amount[best] / total;
    if (best == 0) d.kind = DominantTerm::Kind::Emission;
    else if (best == 1) d.kind = DominantTerm::Kind::GlobalAmbient;
    else {
        d.light = static_cast<int>((best - 2) / 3);
        d.kind = (best - 2) % 3 == 0 ? DominantTerm::Kind::Ambient : (best - 2) % 3 == 1 ? DominantTerm::Kind::Diffuse
                                                                                          : DominantTerm::Kind::Specular;
        const std::size_t first = static_cast<std::size_t>(d.light);
        d.sceneLight = first < r.lights.size() ? r.lights[first].source : d.light;
        d.samples = static_cast<int>(std::count(group.begin(), group.end(), first));
        if (d.samples > 1) return d;  // an area light: its samples' factors differ
        // The factor at the evaluation that weighs most.
        const std::size_t e = static_cast<std::size_t>(std::max_element(weight.begin(), weight.end()) - weight.begin());
        const LightTerms& t = r.evaluations[e].lights[static_cast<std::size_t>(d.light)];
        if (d.kind == DominantTerm::Kind::Diffuse) {
            d.factor = "N·L";
            d.factorValue = t.NoL;
        } else if (d.kind == DominantTerm::Kind::Specular) {
            switch (r.reflection.model) {
                case ReflectionModel::Phong: d.factor = "(R·V)^n", d.factorValue = t.specFactor; break;
                case ReflectionModel::BlinnPhong:
                case ReflectionModel::OrenNayar: d.factor = "(N·H)^n", d.factorValue = t.specFactor; break;
                case ReflectionModel::CookTorrance:
                    d.factor = "D";
                    d.factorValue = t.D;
                    break;
                case ReflectionModel::Lambert: break;
            }
        }
    }
    return d;
}

std::vector<AreaSamples> areaSamples(const ProbeResult& r, const Evaluation& e) {
    std::vector<AreaSamples> out;
    for (std::size_t i = 0; i < e.lights.size(); ++i) {
        const LightTerms& t = e.lights[i];
        const std::size_t li = static_cast<std::size_t>(t.index);
        if (li >= r.lights.size() || r.lights[li].sample < 0) continue;
        if (out.empty() || out.back().sceneLight != r.lights[li].source || r.lights[li].sample == 0)
            out.push_back({r.lights[li].source, static_cast<int>(li), 0, 0, 0});
        AreaSamples& a = out.back();
        ++a.samples;
        a.shadowed += t.shadowed;
        a.visible += !t.shadowed && t.NoL > 0.0f && t.inc.fSpot > 0.0f;
    }
    return out;
}

std::optional<GouraudSpecular> gouraudSpecular(const Scene& scene, const ProbeResult& r) {
    if (!r.hit || r.shading != ShadingMode::Gouraud || r.evaluations.size() != 3) return std::nullopt;
    GouraudSpecular g;
    const ReflectionModel model = r.reflection.model;
    if (model == ReflectionModel::Lambert || model == ReflectionModel::OrenNayar) return std::nullopt;
    g.factor = model == ReflectionModel::Phong ? "(R·V)^n" : model == ReflectionModel::BlinnPhong ? "(N·H)^n" : "D";
    const auto factor = [&](const LightTerms& t) { return model == ReflectionModel::CookTorrance ? t.D : t.specFactor; };
    for (std::size_t v = 0; v < 3; ++v)
        for (const LightTerms& t : r.evaluations[v].lights) g.vertex[v] = std::max(g.vertex[v], factor(t));
    // The same pixel lit where it is: the object shaded with Phong's interpolated normal.
    if (r.object < 0 || static_cast<std::size_t>(r.object) >= scene.objects.size()) return g;
    Scene phong = scene;
    phong.objects[static_cast<std::size_t>(r.object)].shading = ShadingMode::Phong;
    const ProbeResult p = probePixel(phong, r.x, r.y);
    if (p.hit && p.object == r.object && !p.evaluations.empty())
        for (const LightTerms& t : p.evaluations.front().lights) g.atPixel = std::max(g.atPixel, factor(t));
    return g;
}

std::string_view nameOf(DominantTerm::Kind k) {
    switch (k) {
        case DominantTerm::Kind::Emission: return "emission";
        case DominantTerm::Kind::GlobalAmbient: return "global_ambient";
        case DominantTerm::Kind::Ambient: return "ambient";
        case DominantTerm::Kind::Diffuse: return "diffuse";
        case DominantTerm::Kind::Specular: return "specular";
        case DominantTerm::Kind::None: break;
    }
    return "none";
}

}  // namespace shadelab
