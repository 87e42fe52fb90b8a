#include <shadelab/probe.h>


#include <shadelab/error.h>

#include "render/frame.h"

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

}  // namespace

ProbeResult probePixel(const Scene& scene, int x, int y, std::string_view simd) {
    if (x < 0 || y < 0 || x >= scene.image.width || y >= scene.image.height)
        throw InputError("--pixel " + std::to_string(x) + "," + std::to_string(y) + " is outside the " +
                         std::to_string(scene.image.width) + "×" + std::to_string(scene.image.height) + " image (x in 0.." +
                         std::to_string(scene.image.width - 1) + ", y in 0.." + std::to_string(scene.image.height - 1) +
                         ", row 0 at the top)");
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
        if (o.firstVertex + mesh.corners[c] == t.vertex[1] && o.firstVertex + mesh.corners[c + 1] == t.vertex[2]) break;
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

}  // namespace shadelab
