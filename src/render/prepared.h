// The scene as the GL backend consumes it: world-space vertex arrays for all objects, faces and
// punctual lights.
#pragma once

#include <cstdint>
#include <vector>

#include <shadelab/raster.h>
#include <shadelab/scene.h>

namespace shadelab::detail {

struct PreparedObject {
    ShadingMode shading;
    Reflection reflection;  ///< model and microfacet parameters
    Material material;
    std::uint32_t firstVertex = 0, vertexCount = 0;
    std::uint32_t firstFace = 0, faceCount = 0;
};

struct PreparedScene {
    int width = 0, height = 0;
    Rgb background{0.0f};
    bool srgb = false;
    bool twoSided = false;
    raster::Cull cull = raster::Cull::Back;
    FlatSource flatSource = FlatSource::Centroid;
    Viewer viewer = Viewer::Local;
    Vec3 eye{0.0f}, backward{0.0f, 0.0f, 1.0f};
    Rgb ambient{0.0f};
    Mat4 viewProj{1.0f};
    std::vector<PunctualLight> lights;
    std::vector<PreparedObject> objects;

    std::vector<Vec3> P, N;                  ///< world position and unit normal, per vertex
    std::vector<std::uint32_t> triVertex;    ///< 3 global vertex indices per triangle
    std::vector<std::uint32_t> triFace;      ///< global face index per triangle
    std::vector<std::uint32_t> faceObject;   ///< object index per face
    std::vector<Vec3> faceCentroid, faceNormal;  ///< world space, per face (normal unit)
    std::vector<std::uint32_t> faceLast;     ///< the face's last vertex (GL's provoking vertex)

    /// V at a world point: towards the eye (local viewer) or the camera's backward axis.
    Vec3 viewVector(Vec3 p) const {
        return viewer == Viewer::Local ? glm::normalize(eye - p) : backward;
    }
};

/// Builds the prepared scene (world-space geometry for the GL backend; it lights on the GPU).
PreparedScene prepareScene(const Scene& scene, int threads);

}  // namespace shadelab::detail
