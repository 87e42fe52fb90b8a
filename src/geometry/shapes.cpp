#include <shadelab/shapes.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <span>

#include <shadelab/i18n.h>

namespace shadelab {

namespace {

// Adds a face and makes it counter-clockwise seen from the side its vertex normals point to,
// so each generator can list corners in whatever order its loops give them.
// (No allocation: a 1M-triangle sphere adds half a million faces.)
void addOrientedFace(Mesh& m, std::span<const std::uint32_t> c) {
    const std::size_t f = m.faceCount();
    m.corners.insert(m.corners.end(), c.begin(), c.end());
    m.faceStart.push_back(static_cast<std::uint32_t>(m.corners.size()));
    Vec3 n(0.0f);
    for (auto v : c) n += m.normals[v];
    if (glm::dot(newellNormal(m, f), n) < 0.0f) std::reverse(m.corners.begin() + m.faceStart[f], m.corners.end());
}

void addOrientedFace(Mesh& m, std::initializer_list<std::uint32_t> c) { addOrientedFace(m, std::span<const std::uint32_t>(c.begin(), c.size())); }

constexpr float kTwoPi = 2.0f * kPi;

}  // namespace

Mesh makeSphere(float radius, int segments, int rings) {
    Mesh m;
    // Vertex (r, s): polar angle θ = π·r/rings from +y, azimuth φ = 2π·s/segments; the seam
    // column s = segments repeats s = 0. Exact normal = position / radius.
    auto index = [&](int r, int s) { return static_cast<std::uint32_t>(r * (segments + 1) + s); };
    const std::size_t vertices = static_cast<std::size_t>(rings + 1) * static_cast<std::size_t>(segments + 1);
    const std::size_t faces = static_cast<std::size_t>(rings) * static_cast<std::size_t>(segments);
    m.positions.reserve(vertices);
    m.normals.reserve(vertices);
    m.uvs.reserve(vertices);
    m.corners.reserve(4 * faces);
    m.faceStart.reserve(faces + 1);
    for (int r = 0; r <= rings; ++r) {
        const float theta = kPi * static_cast<float>(r) / static_cast<float>(rings);
        for (int s = 0; s <= segments; ++s) {
            const float phi = kTwoPi * static_cast<float>(s) / static_cast<float>(segments);
            const Vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
            m.addVertex(radius * n, n);
            // An equirectangular map: s round the equator from +z towards +x, t = 1 at the north pole.
            m.uvs.emplace_back(static_cast<float>(s) / static_cast<float>(segments), 1.0f - static_cast<float>(r) / static_cast<float>(rings));
        }
    }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            const auto a = index(r, s), b = index(r + 1, s), c = index(r + 1, s + 1), d = index(r, s + 1);
            if (r == 0) addOrientedFace(m, {a, b, c});                 // cap triangle at +y
            else if (r == rings - 1) addOrientedFace(m, {a, b, d});    // cap triangle at −y
            else addOrientedFace(m, {a, b, c, d});                     // planar trapezoid
        }
    m.convexity = Convexity::Closed;
    return m;
}

Mesh makeIcosphere(float radius, int subdivisions) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<Vec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& v : p) v = glm::normalize(v);
    std::vector<glm::uvec3> tris = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                    {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<unsigned, unsigned>, unsigned> mid;
        auto midpoint = [&](unsigned a, unsigned b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            p.push_back(glm::normalize(p[a] + p[b]));
            const unsigned i = static_cast<unsigned>(p.size() - 1);
            mid.emplace(key, i);
            return i;
        };
        std::vector<glm::uvec3> next;
        next.reserve(tris.size() * 4);
        for (const auto& f : tris) {
            const unsigned a = midpoint(f.x, f.y), b = midpoint(f.y, f.z), c = midpoint(f.z, f.x);
            next.insert(next.end(), {{f.x, a, c}, {f.y, b, a}, {f.z, c, b}, {a, b, c}});
        }
        tris.swap(next);
    }
    Mesh m;
    for (const auto& v : p) m.addVertex(radius * v, v);
    for (const auto& f : tris) addOrientedFace(m, {f.x, f.y, f.z});
    m.convexity = Convexity::Closed;
    return m;
}

Mesh makeCube(float size) {
    Mesh m;
    const float h = 0.5f * size;
    // One quad per face with its own four vertices, so each corner carries the face normal.
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {1.0f, -1.0f}) {
            Vec3 n(0.0f);
            n[axis] = sign;
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            std::vector<std::uint32_t> c;
            for (auto [du, dv] : {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}}) {
                Vec3 p(0.0f);
                p[axis] = sign * h;
                p[u] = du * h;
                p[v] = dv * h;
                c.push_back(m.addVertex(p, n));
                // The whole image on each face, upright and unmirrored seen from outside: s along
                // sign·e_u, t along e_v (a right-handed frame with the outward normal).
                m.uvs.emplace_back(0.5f * (sign * du + 1.0f), 0.5f * (dv + 1.0f));
            }
            addOrientedFace(m, c);
        }
    m.convexity = Convexity::Closed;
    return m;
}

Mesh makePlane(float size, int subdivisions) {
    Mesh m;
    const int n = subdivisions;
    const Vec3 up(0.0f, 1.0f, 0.0f);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float x = size * (static_cast<float>(i) / static_cast<float>(n) - 0.5f);
            const float z = size * (static_cast<float>(j) / static_cast<float>(n) - 0.5f);
            m.addVertex({x, 0.0f, z}, up);
            // Seen from above with −z up the page: the image upright, t = 1 at the far edge.
            m.uvs.emplace_back(static_cast<float>(i) / static_cast<float>(n), 1.0f - static_cast<float>(j) / static_cast<float>(n));
        }
    auto index = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            addOrientedFace(m, {index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)});
    m.convexity = Convexity::Flat;
    return m;
}

namespace {

// A cap polygon at height y with outward normal ±y (one face, as flat shading should see it).
void addCap(Mesh& m, float radius, float y, float ny, int segments) {
    std::vector<std::uint32_t> c;
    for (int s = 0; s < segments; ++s) {
        const float phi = kTwoPi * static_cast<float>(s) / static_cast<float>(segments);
        c.push_back(m.addVertex({radius * std::sin(phi), y, radius * std::cos(phi)}, {0.0f, ny, 0.0f}));
    }
    addOrientedFace(m, c);
}

}  // namespace

Mesh makeCylinder(float radius, float height, int segments) {
    Mesh m;
    const float h = 0.5f * height;
    for (int s = 0; s <= segments; ++s) {
        const float phi = kTwoPi * static_cast<float>(s) / static_cast<float>(segments);
        const Vec3 n(std::sin(phi), 0.0f, std::cos(phi));
        m.addVertex({radius * n.x, -h, radius * n.z}, n);
        m.addVertex({radius * n.x, h, radius * n.z}, n);
    }
    for (int s = 0; s < segments; ++s) {
        const auto b = static_cast<std::uint32_t>(2 * s);
        addOrientedFace(m, {b, b + 2, b + 3, b + 1});
    }
    addCap(m, radius, h, 1.0f, segments);
    addCap(m, radius, -h, -1.0f, segments);
    m.convexity = Convexity::Closed;
    return m;
}

Mesh makeCone(float radius, float height, int segments) {
    Mesh m;
    const float h = 0.5f * height;
    // The side's normal at azimuth φ is normalize(height·(sin φ, 0, cos φ) + radius·ŷ). The apex
    // has one vertex per segment, with the normal of the segment's middle azimuth.
    auto sideNormal = [&](float phi) {
        return glm::normalize(Vec3(height * std::sin(phi), radius, height * std::cos(phi)));
    };
    for (int s = 0; s < segments; ++s) {
        const float p0 = kTwoPi * static_cast<float>(s) / static_cast<float>(segments);
        const float p1 = kTwoPi * static_cast<float>(s + 1) / static_cast<float>(segments);
        const auto a = m.addVertex({radius * std::sin(p0), -h, radius * std::cos(p0)}, sideNormal(p0));
        const auto b = m.addVertex({radius * std::sin(p1), -h, radius * std::cos(p1)}, sideNormal(p1));
        const auto t = m.addVertex({0.0f, h, 0.0f}, sideNormal(0.5f * (p0 + p1)));
        addOrientedFace(m, {a, b, t});
    }
    addCap(m, radius, -h, -1.0f, segments);
    m.convexity = Convexity::Closed;
    return m;
}

Mesh makeTorus(float R, float r, int segments, int rings) {
    Mesh m;
    // Segment s goes round the y axis (angle φ), ring k round the tube (angle θ).
    for (int s = 0; s <= segments; ++s) {
        const float phi = kTwoPi * static_cast<float>(s) / static_cast<float>(segments);
        const Vec3 radial(std::sin(phi), 0.0f, std::cos(phi));
        for (int k = 0; k <= rings; ++k) {
            const float theta = kTwoPi * static_cast<float>(k) / static_cast<float>(rings);
            const Vec3 n = std::cos(theta) * radial + Vec3(0.0f, std::sin(theta), 0.0f);
            m.addVertex(R * radial + r * n, n);
        }
    }
    auto index = [&](int s, int k) { return static_cast<std::uint32_t>(s * (rings + 1) + k); };
    for (int s = 0; s < segments; ++s)
        for (int k = 0; k < rings; ++k)
            addOrientedFace(m, {index(s, k), index(s + 1, k), index(s + 1, k + 1), index(s, k + 1)});
    return m;
}

namespace {

// Limits that keep a tessellation within memory: 4096 segments, an icosphere's 20·4^8 ≈ 1.3 M
// triangles, a teapot's 32·2·128² ≈ 1 M.
constexpr int kMaxSegments = 4096, kMaxSubdivisions = 8, kMaxPatchSubdivisions = 128;

ShapeParam size(const char* key, double def) { return {key, def}; }
ShapeParam count(const char* key, int def, int min, int max, int sliderMax) {
    return {key, static_cast<double>(def), true, static_cast<double>(min), static_cast<double>(max), static_cast<double>(min),
            static_cast<double>(sliderMax)};
}
float f(std::span<const double> v, std::size_t i) { return static_cast<float>(v[i]); }
int n(std::span<const double> v, std::size_t i) { return static_cast<int>(v[i]); }

}  // namespace

// The keys are marked for the catalogue: the viewer labels its sliders with them.
const std::vector<ShapeSpec>& shapeTable() {
    static const std::vector<ShapeSpec> table = {
        {NC_("shape", "sphere"),
         {size(N_("radius"), 1), count(N_("segments"), 64, 3, kMaxSegments, 512), count(N_("rings"), 32, 2, kMaxSegments, 512)},
         [](std::span<const double> v) { return makeSphere(f(v, 0), n(v, 1), n(v, 2)); }},
        {NC_("shape", "icosphere"),
         {size(N_("radius"), 1), count(N_("subdivisions"), 3, 0, kMaxSubdivisions, 6)},
         [](std::span<const double> v) { return makeIcosphere(f(v, 0), n(v, 1)); }},
        {NC_("shape", "cube"), {size(N_("size"), 1)}, [](std::span<const double> v) { return makeCube(f(v, 0)); }},
        {NC_("shape", "plane"),
         {size(N_("size"), 1), count(N_("subdivisions"), 1, 1, kMaxSegments, 256)},
         [](std::span<const double> v) { return makePlane(f(v, 0), n(v, 1)); }},
        {NC_("shape", "cylinder"),
         {size(N_("radius"), 0.5), size(N_("height"), 1), count(N_("segments"), 64, 3, kMaxSegments, 512)},
         [](std::span<const double> v) { return makeCylinder(f(v, 0), f(v, 1), n(v, 2)); }},
        {NC_("shape", "cone"),
         {size(N_("radius"), 0.5), size(N_("height"), 1), count(N_("segments"), 64, 3, kMaxSegments, 512)},
         [](std::span<const double> v) { return makeCone(f(v, 0), f(v, 1), n(v, 2)); }},
        {NC_("shape", "torus"),
         {size(N_("major_radius"), 1), size(N_("minor_radius"), 0.25), count(N_("segments"), 64, 3, kMaxSegments, 512),
          count(N_("rings"), 32, 3, kMaxSegments, 512)},
         [](std::span<const double> v) { return makeTorus(f(v, 0), f(v, 1), n(v, 2), n(v, 3)); }},
        {NC_("shape", "teapot"),
         {size(N_("size"), 1), count(N_("subdivisions"), 8, 1, kMaxPatchSubdivisions, 64)},
         [](std::span<const double> v) { return makeTeapot(f(v, 0), n(v, 1)); }},
    };
    return table;
}

const ShapeSpec* findShape(std::string_view name) {
    for (const ShapeSpec& s : shapeTable())
        if (name == s.name) return &s;
    return nullptr;
}

std::string shapeDisplayName(std::string_view shape) {
    if (const ShapeSpec* s = findShape(shape)) return i18n::trc("shape", s->name);
    if (shape == "mesh") return i18n::trc("shape", NC_("shape", "mesh"));
    return std::string(shape);
}

}  // namespace shadelab
