#include <shadelab/probe.h>

#include <fmt/format.h>

#include <shadelab/error.h>

#include "render/pipeline.h"

namespace shadelab {

namespace {

Evaluation evaluate(const detail::PreparedScene& s, const detail::PreparedObject& o, const SurfacePoint& at) {
    RecordingSink sink;
    Evaluation e;
    e.at = at;
    e.sum = shadePoint(at, o.material, o.reflection, s.lights, s.ambient, sink);
    e.emission = o.material.ke;
    e.globalAmbient = o.material.ka * s.ambient;
    e.lights = std::move(sink.lights);
    return e;
}

}  // namespace

ProbeResult probePixel(const Scene& scene, int x, int y) {
    if (x < 0 || y < 0 || x >= scene.image.width || y >= scene.image.height)
        throw InputError(fmt::format("--pixel {},{} is outside the {}×{} image (x in 0..{}, y in 0..{}, row 0 at the top)",
                                     x, y, scene.image.width, scene.image.height, scene.image.width - 1,
                                     scene.image.height - 1));
    const detail::PreparedScene s = detail::prepareScene(scene, 1);
    const std::vector<raster::ScreenTriangle> tris = detail::setupTriangles(s, 1);
    ProbeResult r;
    r.x = x;
    r.y = y;
    r.background = s.background;
    r.srgb = s.srgb;
    r.lights = s.lights;
    const auto hit = detail::visibleAt(tris, x, y);
    if (!hit) {
        r.color = r.clamped = saturate(s.background);
        for (int c = 0; c < 3; ++c) r.rgb8[c] = toByte(s.background[c], s.srgb);
        return r;
    }
    const raster::ScreenTriangle& t = tris[hit->index];
    const Vec3 b = hit->weights;
    const std::uint32_t gface = s.triFace[t.id];
    const std::uint32_t oi = s.faceObject[gface];
    const detail::PreparedObject& o = s.objects[oi];
    const std::uint32_t* v = &s.triVertex[3 * t.id];
    const int side = detail::sideOf(s, t);

    r.hit = true;
    r.object = static_cast<int>(oi);
    r.shape = scene.objects[oi].shape;
    r.material = scene.objects[oi].materialName;
    r.face = gface - o.firstFace;
    std::uint32_t firstTriangle = 0;  // the object's first triangle: triangles are in object order
    while (s.faceObject[s.triFace[firstTriangle]] != oi) ++firstTriangle;
    r.triangle = t.id - firstTriangle;
    r.frontFacing = t.frontFacing;
    r.shading = o.shading;
    r.flatSource = s.flatSource;
    r.reflection = o.reflection;
    r.weights = b;
    for (int k = 0; k < 3; ++k) r.triangleVertices[k] = s.P[v[k]];
    r.position = b.x * s.P[v[0]] + b.y * s.P[v[1]] + b.z * s.P[v[2]];

    // The same evaluations, and the same combination of them, as the renderer's.
    switch (o.shading) {
        case ShadingMode::Phong:
            r.evaluations.push_back(evaluate(s, o, detail::phongSurface(s, t, b)));
            r.color = r.evaluations[0].sum;
            break;
        case ShadingMode::Flat:
            r.evaluations.push_back(evaluate(s, o, detail::flatSurface(s, gface, side)));
            r.color = r.evaluations[0].sum;
            break;
        case ShadingMode::Gouraud:
            for (int k = 0; k < 3; ++k) r.evaluations.push_back(evaluate(s, o, detail::vertexSurface(s, v[k], side)));
            r.color = b.x * saturate(r.evaluations[0].sum) + b.y * saturate(r.evaluations[1].sum) +
                      b.z * saturate(r.evaluations[2].sum);
            break;
    }
    for (const auto& e : r.evaluations) r.evaluationsClamped.push_back(saturate(e.sum));
    r.clamped = saturate(r.color);
    for (int c = 0; c < 3; ++c) r.rgb8[c] = toByte(r.color[c], s.srgb);
    return r;
}

}  // namespace shadelab
