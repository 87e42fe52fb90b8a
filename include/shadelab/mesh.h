// shadelab/mesh.h — polygon meshes: faces as the source gave them, plus vertex normals.
//
// Positions and normals are in object space. A face is a polygon of ≥ 3 corners (an OBJ quad
// stays one face: flat shading gives it one colour); it is drawn as a fan of triangles from its
// first corner. Front faces are counter-clockwise seen from outside.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include <shadelab/math.h>

namespace shadelab {

/// How vertex normals are made from face normals (chapter eq. 10.9).
enum class NormalWeighting {
    Area,     ///< sum of raw cross products (each face weighted by its area); the default
    Uniform,  ///< sum of unit face normals: eq. 10.9 read literally
    Angle,    ///< unit face normals weighted by the corner angle (Thürmer & Wüthrich 1998)
};

/// What a mesh is known to be (set by the shapes that are; files say nothing): the closed
/// boundary of a convex body, or flat (all in one plane). The local model with shadows uses it:
/// a convex object cannot shadow a point on itself that faces the light (occlusion.h).
enum class Convexity : std::uint8_t { None, Closed, Flat };

struct Mesh {
    std::vector<Vec3> positions;        ///< per vertex
    std::vector<Vec3> normals;          ///< per vertex, unit; empty until given or computed
    std::vector<Vec2> uvs;              ///< per vertex texture coordinates (s, t), t up; empty when none
    std::vector<std::uint32_t> corners; ///< vertex index of each face corner, face after face
    std::vector<std::uint32_t> faceStart{0};  ///< face f is corners[faceStart[f] .. faceStart[f+1])
    /// Optional: vertices with the same `smoothGroup` id are one point for normal averaging
    /// (e.g. an OBJ position that appears with several texture coordinates). Empty: the
    /// vertex index itself.
    std::vector<std::uint32_t> smoothGroup;
    Convexity convexity = Convexity::None;

    std::size_t faceCount() const { return faceStart.size() - 1; }
    std::size_t triangleCount() const;  ///< Σ (corners − 2)
    std::uint32_t addVertex(Vec3 p, Vec3 n);
    void addFace(std::initializer_list<std::uint32_t> c);
    void addFace(const std::vector<std::uint32_t>& c);
};

/// The polygon's area vector by Newell's method: its direction is the face normal and its
/// length twice the area (for a triangle, exactly (p1 − p0) × (p2 − p0)).
Vec3 newellNormal(const Mesh& m, std::size_t face);

/// The mean of the face's corner positions (the chapter's flat-shading point).
Vec3 faceCentroid(const Mesh& m, std::size_t face);

/// Replaces m.normals by the normalized sum of adjacent face normals (eq. 10.9) under the
/// given weighting. A vertex whose sum vanishes gets the normal of its first face.
void computeVertexNormals(Mesh& m, NormalWeighting w);

/// The mesh with vertex normals: `m` itself when it has them, else a copy in `storage` with
/// normals from eq. 10.9 (the source gave none).
const Mesh& withVertexNormals(const Mesh& m, NormalWeighting w, Mesh& storage);

/// Object-space vertex normals for the meshes of a scene that lack them (eq. 10.9), one entry
/// per object index, kept while the mesh's content is unchanged: what every backend draws with.
/// A reference returned stays valid while later objects are asked for (a frame holds one per
/// object).
class NormalCache {
public:
    const std::vector<Vec3>& normalsFor(std::size_t object, const Mesh& mesh, NormalWeighting w);

private:
    struct Entry {
        std::vector<Vec3> positions;
        std::vector<std::uint32_t> corners, faceStart, smoothGroup;
        NormalWeighting weighting = NormalWeighting::Area;
        std::vector<Vec3> normals;
    };
    std::deque<Entry> entries_;  // a deque: growing it keeps the references already handed out
};

}  // namespace shadelab
