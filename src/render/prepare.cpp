#include "render/prepared.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "util/parallel.h"

namespace shadelab {

Mat4 modelMatrix(const Transform& t) {
    Mat4 m = glm::translate(Mat4(1.0f), t.translate);
    m = glm::rotate(m, glm::radians(t.rotate.z), Vec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(t.rotate.y), Vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(t.rotate.x), Vec3(1, 0, 0));
    return glm::scale(m, t.scale);
}

namespace detail {

namespace {

Vec3 safeNormalize(Vec3 v) {
    const float len = glm::length(v);
    return len > 0.0f ? v / len : Vec3(0.0f);
}

}  // namespace

PreparedScene prepareScene(const Scene& scene, int threads) {
    PreparedScene s;
    s.width = scene.image.width;
    s.height = scene.image.height;
    s.background = scene.image.background;
    s.srgb = scene.render.encoding == Encoding::Srgb;
    s.twoSided = scene.render.twoSided;
    s.cull = scene.render.cullBackfaces ? raster::Cull::Back : raster::Cull::None;
    s.flatSource = scene.render.flatSource;
    s.viewer = scene.render.viewer;
    s.eye = scene.camera.eye;
    s.backward = backwardAxis(scene.camera);
    s.ambient = scene.ambient;
    s.viewProj = projectionMatrix(scene.camera, static_cast<float>(s.width) / static_cast<float>(s.height)) *
                 viewMatrix(scene.camera);
    s.lights = expandLights(scene.lights);

    std::size_t nv = 0, nf = 0, nt = 0;
    for (const auto& o : scene.objects) {
        nv += o.mesh.positions.size();
        nf += o.mesh.faceCount();
        nt += o.mesh.triangleCount();
    }
    s.P.resize(nv);
    s.N.resize(nv);
    s.triVertex.reserve(3 * nt);
    s.triFace.reserve(nt);
    s.faceObject.resize(nf);
    s.faceCentroid.resize(nf);
    s.faceNormal.resize(nf);
    s.faceLast.resize(nf);

    std::uint32_t vBase = 0, fBase = 0;
    for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) {
        const Object& obj = scene.objects[oi];
        PreparedObject po;
        po.shading = obj.shading.value_or(scene.render.shading);
        po.reflection = {obj.reflection.value_or(scene.render.reflection),
                         obj.microfacet.value_or(scene.render.microfacet)};
        po.material = obj.material;
        po.firstVertex = vBase;
        po.vertexCount = static_cast<std::uint32_t>(obj.mesh.positions.size());
        po.firstFace = fBase;
        po.faceCount = static_cast<std::uint32_t>(obj.mesh.faceCount());

        Mesh storage;
        const Mesh* mesh = &withVertexNormals(obj.mesh, scene.render.normalWeighting, storage);
        const Mat4 M = modelMatrix(obj.transform);
        const Mat3 normalMatrix = glm::inverseTranspose(Mat3(M));  // normals transform by M^-T
        detail::parallelFor(mesh->positions.size(), threads, 4096, [&](std::size_t b, std::size_t e) {
            for (std::size_t v = b; v < e; ++v) {
                s.P[vBase + v] = Vec3(M * Vec4(mesh->positions[v], 1.0f));
                s.N[vBase + v] = safeNormalize(normalMatrix * mesh->normals[v]);
            }
        });
        for (std::size_t f = 0; f < mesh->faceCount(); ++f) {
            const std::uint32_t gf = fBase + static_cast<std::uint32_t>(f);
            s.faceObject[gf] = static_cast<std::uint32_t>(oi);
            s.faceCentroid[gf] = Vec3(M * Vec4(faceCentroid(*mesh, f), 1.0f));
            s.faceNormal[gf] = safeNormalize(normalMatrix * newellNormal(*mesh, f));
            const std::uint32_t b = mesh->faceStart[f], e = mesh->faceStart[f + 1];
            s.faceLast[gf] = vBase + mesh->corners[e - 1];
            for (std::uint32_t k = b + 1; k + 1 < e; ++k) {  // fan from the first corner
                s.triVertex.insert(s.triVertex.end(), {vBase + mesh->corners[b], vBase + mesh->corners[k],
                                                       vBase + mesh->corners[k + 1]});
                s.triFace.push_back(gf);
            }
        }
        s.objects.push_back(po);
        vBase += po.vertexCount;
        fBase += po.faceCount;
    }

    return s;
}

}  // namespace detail
}  // namespace shadelab
