#include <shadelab/mesh.h>

#include <cmath>

namespace shadelab {

std::size_t Mesh::triangleCount() const {
    // Σ (faceStart[f+1] − faceStart[f] − 2) telescopes to faceStart[F] − faceStart[0] − 2F.
    return faceStart.back() - faceStart.front() - 2 * faceCount();
}

std::uint32_t Mesh::addVertex(Vec3 p, Vec3 n) {
    positions.push_back(p);
    normals.push_back(n);
    return static_cast<std::uint32_t>(positions.size() - 1);
}

void Mesh::addFace(std::initializer_list<std::uint32_t> c) {
    corners.insert(corners.end(), c.begin(), c.end());
    faceStart.push_back(static_cast<std::uint32_t>(corners.size()));
}

void Mesh::addFace(const std::vector<std::uint32_t>& c) {
    corners.insert(corners.end(), c.begin(), c.end());
    faceStart.push_back(static_cast<std::uint32_t>(corners.size()));
}

Vec3 newellNormal(const Mesh& m, std::size_t face) {
    const std::uint32_t b = m.faceStart[face], e = m.faceStart[face + 1];
    const std::uint32_t n = e - b;
    if (n == 3) {  // exact cross product for triangles
        const Vec3& p0 = m.positions[m.corners[b]];
        return glm::cross(m.positions[m.corners[b + 1]] - p0, m.positions[m.corners[b + 2]] - p0);
    }
    Vec3 s(0.0f);
    for (std::uint32_t i = 0; i < n; ++i) {
        const Vec3& a = m.positions[m.corners[b + i]];
        const Vec3& c = m.positions[m.corners[b + (i + 1) % n]];
        s += Vec3((a.y - c.y) * (a.z + c.z), (a.z - c.z) * (a.x + c.x), (a.x - c.x) * (a.y + c.y));
    }
    return s;
}

Vec3 faceCentroid(const Mesh& m, std::size_t face) {
    Vec3 s(0.0f);
    const std::uint32_t b = m.faceStart[face], e = m.faceStart[face + 1];
    for (std::uint32_t i = b; i < e; ++i) s += m.positions[m.corners[i]];
    return s / static_cast<float>(e - b);
}

void computeVertexNormals(Mesh& m, NormalWeighting w) {
    const std::size_t nv = m.positions.size();
    auto group = [&](std::uint32_t v) { return m.smoothGroup.empty() ? v : m.smoothGroup[v]; };
    std::size_t groups = nv;
    if (!m.smoothGroup.empty()) {
        groups = 0;
        for (auto g : m.smoothGroup) groups = std::max<std::size_t>(groups, g + 1);
    }
    std::vector<Vec3> sum(groups, Vec3(0.0f));
    std::vector<Vec3> firstFace(groups, Vec3(0.0f));
    std::vector<char> seen(groups, 0);

    for (std::size_t f = 0; f < m.faceCount(); ++f) {
        const Vec3 area = newellNormal(m, f);
        const float len = glm::length(area);
        const Vec3 unit = len > 0.0f ? area / len : Vec3(0.0f);
        const std::uint32_t b = m.faceStart[f], e = m.faceStart[f + 1], n = e - b;
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::uint32_t v = m.corners[b + i];
            const std::uint32_t g = group(v);
            Vec3 contribution(0.0f);
            switch (w) {
                case NormalWeighting::Area: contribution = area; break;
                case NormalWeighting::Uniform: contribution = unit; break;
                case NormalWeighting::Angle: {
                    const Vec3& p = m.positions[v];
                    const Vec3 e1 = m.positions[m.corners[b + (i + n - 1) % n]] - p;
                    const Vec3 e2 = m.positions[m.corners[b + (i + 1) % n]] - p;
                    const float l1 = glm::length(e1), l2 = glm::length(e2);
                    if (l1 > 0.0f && l2 > 0.0f) {
                        const float c = glm::clamp(glm::dot(e1, e2) / (l1 * l2), -1.0f, 1.0f);
                        contribution = std::acos(c) * unit;
                    }
                    break;
                }
            }
            sum[g] += contribution;
            if (!seen[g] && len > 0.0f) {
                firstFace[g] = unit;
                seen[g] = 1;
            }
        }
    }
    m.normals.assign(nv, Vec3(0.0f, 1.0f, 0.0f));
    for (std::uint32_t v = 0; v < nv; ++v) {
        const std::uint32_t g = group(v);
        const float len = glm::length(sum[g]);
        if (len > 0.0f) m.normals[v] = sum[g] / len;
        else if (seen[g]) m.normals[v] = firstFace[g];
    }
}

const Mesh& withVertexNormals(const Mesh& m, NormalWeighting w, Mesh& storage) {
    if (m.normals.size() == m.positions.size()) return m;
    storage = m;
    computeVertexNormals(storage, w);
    return storage;
}

const std::vector<Vec3>& NormalCache::normalsFor(std::size_t object, const Mesh& mesh, NormalWeighting w) {
    if (entries_.size() <= object) entries_.resize(object + 1);
    Entry& e = entries_[object];
    if (e.normals.size() == mesh.positions.size() && e.weighting == w && e.positions == mesh.positions &&
        e.corners == mesh.corners && e.faceStart == mesh.faceStart && e.smoothGroup == mesh.smoothGroup)
        return e.normals;
    Mesh copy;
    copy.positions = mesh.positions;
    copy.corners = mesh.corners;
    copy.faceStart = mesh.faceStart;
    copy.smoothGroup = mesh.smoothGroup;
    computeVertexNormals(copy, w);
    e.positions = mesh.positions;
    e.corners = mesh.corners;
    e.faceStart = mesh.faceStart;
    e.smoothGroup = mesh.smoothGroup;
    e.weighting = w;
    e.normals = std::move(copy.normals);
    return e.normals;
}

}  // namespace shadelab
