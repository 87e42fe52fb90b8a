// glTF 2.0 (.gltf with embedded or external buffers, .glb) through tinygltf.
//
// tinygltf parses the JSON and the buffers; every index and byte range read here is checked
// again (an accessor's elements inside its buffer view, the view inside its buffer, indices
// below the vertex count), since the loader reads files from anywhere. The node hierarchy is
// walked with an explicit stack, each node at most once. docs/models.md gives the mappings.
#include <shadelab/model.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <string_view>

#include <fmt/format.h>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include <shadelab/error.h>
#include <shadelab/microfacet.h>

#include <shadelab/i18n_format.h>

#include "io/gltf_validate.h"

namespace shadelab {

namespace {

namespace tg = tinygltf;

// Files named by the glTF (buffers, images): regular files within the size limit only.
bool readWhole(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* allowFiles) {
    if (!allowFiles) {
        if (err) *err += trf("external file '{}' not read (parsing from memory)", path);
        return false;
    }
    try {
        const std::string bytes = readModelBytes(path, NC_("file kind", "glTF buffer"));
        out->assign(bytes.begin(), bytes.end());
        return true;
    } catch (const InputError& e) {
        if (err) *err += e.what();
        return false;
    }
}
bool exists(const std::string& path, void*) {
    std::error_code ec;
    return std::filesystem::exists(path, ec);
}
std::string expand(const std::string& path, void*) { return path; }
bool noWrite(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }
// Images are kept encoded as they are read; only those a material uses as its base colour are
// decoded, later (decodeTexture checks the size before decoding). tinygltf hands over an image
// in a bufferView without checking that the view lies inside its buffer (fuzz_gltf found the
// overread): `model` is the model being read, whose buffers and views are there by then.
bool keepImage(tg::Image* image, const int index, std::string* err, std::string*, int, int, const unsigned char* bytes, int size,
               void* model) {
    if (size < 0) return false;
    if (image->bufferView >= 0) {
        const auto* m = static_cast<const tg::Model*>(model);
        const tg::BufferView& v = m->bufferViews[static_cast<std::size_t>(image->bufferView)];  // checked by tinygltf
        const tg::Buffer& b = m->buffers[static_cast<std::size_t>(v.buffer)];
        if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset) {
            if (err) *err += trf("image {}: bufferView {} reaches past the end of its buffer", index, image->bufferView);
            return false;
        }
    }
    image->image.assign(bytes, bytes + size);
    return true;
}

class Reader {
public:
    Reader(const tg::Model& m, const std::string& name) : m_(m), name_(name) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(trf("mesh file '{}': {}", name_, what));
    }

    // The texture coordinates of an accessor (TEXCOORD_n: float, or normalized unsigned byte or
    // short, VEC2), with t turned up: glTF's (0, 0) is the image's top-left corner.
    std::vector<Vec2> uv(int index, const std::string& where) const {
        const tg::Accessor& a = accessor(index, where);
        if (a.type != TINYGLTF_TYPE_VEC2) fail(trf("{}: expected a VEC2 accessor", where));
        std::size_t size = 0;
        switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: size = 4; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: size = 1; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: size = 2; break;
        default: fail(trf("{}: texture coordinates must be floats or normalized unsigned bytes or shorts", where));
        }
        if (size != 4 && !a.normalized) fail(trf("{}: integer texture coordinates must be normalized", where));
        const auto [data, stride] = span(a, 2 * size, where);
        std::vector<Vec2> out(a.count);
        for (std::size_t i = 0; i < a.count; ++i) {
            const unsigned char* p = data + i * stride;
            float v[2];
            for (int k = 0; k < 2; ++k) {
                if (size == 4) std::memcpy(&v[k], p + 4 * k, 4);
                else if (size == 1) v[k] = static_cast<float>(p[k]) / 255.0f;
                else {
                    std::uint16_t s;
                    std::memcpy(&s, p + 2 * k, 2);
                    v[k] = static_cast<float>(s) / 65535.0f;
                }
                if (!std::isfinite(v[k]) || std::abs(v[k]) > 1e9f)
                    fail(trf("{}: element {} is not a finite number within ±1e9", where, i));
            }
            out[i] = Vec2(v[0], 1.0f - v[1]);
        }
        return out;
    }

    // The float VEC3 elements of an accessor (POSITION, NORMAL).
    std::vector<Vec3> vec3(int index, const std::string& where) const {
        const tg::Accessor& a = accessor(index, where);
        if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
            fail(trf("{}: expected an accessor of float VEC3 (quantized attributes are not supported)", where));
        const auto [data, stride] = span(a, 12, where);
        std::vector<Vec3> out(a.count);
        for (std::size_t i = 0; i < a.count; ++i) {
            float v[3];
            std::memcpy(v, data + i * stride, 12);
            for (int k = 0; k < 3; ++k)
                if (!std::isfinite(v[k]) || std::abs(v[k]) > 1e9f)
                    fail(trf("{}: element {} is not a finite number within ±1e9", where, i));
            out[i] = Vec3(v[0], v[1], v[2]);
        }
        return out;
    }

    // The indices of a primitive (unsigned byte, short or int scalars).
    std::vector<std::uint32_t> indices(int index, const std::string& where) const {
        const tg::Accessor& a = accessor(index, where);
        int size = 0;
        switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: size = 1; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: size = 2; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: size = 4; break;
        default: fail(trf("{}: indices must be unsigned bytes, shorts or ints", where));
        }
        if (a.type != TINYGLTF_TYPE_SCALAR) fail(trf("{}: indices must be scalars", where));
        const auto [data, stride] = span(a, static_cast<std::size_t>(size), where);
        std::vector<std::uint32_t> out(a.count);
        for (std::size_t i = 0; i < a.count; ++i) {
            const unsigned char* p = data + i * stride;
            if (size == 1) out[i] = p[0];
            else if (size == 2) {
                std::uint16_t v;
                std::memcpy(&v, p, 2);
                out[i] = v;
            } else std::memcpy(&out[i], p, 4);
        }
        return out;
    }

private:
    const tg::Accessor& accessor(int index, const std::string& where) const {
        if (index < 0 || static_cast<std::size_t>(index) >= m_.accessors.size())
            fail(trf("{}: accessor {} does not exist (the file has {})", where, index, m_.accessors.size()));
        const tg::Accessor& a = m_.accessors[static_cast<std::size_t>(index)];
        if (a.sparse.isSparse) fail(trf("{}: sparse accessors are not supported", where));
        if (a.bufferView < 0) fail(trf("{}: accessor {} has no bufferView", where, index));
        return a;
    }

    // The accessor's first byte and stride, with every element checked to lie in its buffer.
    std::pair<const unsigned char*, std::size_t> span(const tg::Accessor& a, std::size_t element, const std::string& where) const {
        if (static_cast<std::size_t>(a.bufferView) >= m_.bufferViews.size())
            fail(trf("{}: bufferView {} does not exist", where, a.bufferView));
        const tg::BufferView& v = m_.bufferViews[static_cast<std::size_t>(a.bufferView)];
        if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= m_.buffers.size())
            fail(trf("{}: buffer {} does not exist", where, v.buffer));
        const tg::Buffer& b = m_.buffers[static_cast<std::size_t>(v.buffer)];
        const std::size_t stride = v.byteStride ? v.byteStride : element;
        if (stride < element) fail(trf("{}: byteStride {} is smaller than an element ({} bytes)", where, stride, element));
        if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset)
            fail(trf("{}: bufferView {} reaches past the end of its buffer", where, a.bufferView));
        if (a.count == 0) return {b.data.data(), stride};
        const std::size_t count = a.count;
        if (a.byteOffset > v.byteLength || (count - 1) > (v.byteLength - a.byteOffset) / stride ||
            a.byteOffset + (count - 1) * stride + element > v.byteLength)
            fail(trf("{}: accessor of {} elements reaches past the end of its bufferView", where, count));
        return {b.data.data() + v.byteOffset + a.byteOffset, stride};
    }

    const tg::Model& m_;
    const std::string& name_;
};

double num(const tg::Value& v, const char* key, double def) {
    if (!v.IsObject() || !v.Has(key)) return def;
    const tg::Value& x = v.Get(key);
    return x.IsNumber() ? x.GetNumberAsDouble() : def;
}

Rgb rgbOf(const std::vector<double>& c, Rgb def) {
    if (c.size() < 3) return def;
    Rgb r;
    for (int i = 0; i < 3; ++i) r[i] = std::isfinite(c[i]) ? static_cast<float>(std::clamp(c[i], 0.0, 1.0)) : def[i];  // glTF's range
    return r;
}

// glTF's metallic-roughness material as the chapter's coefficients for cook-torrance.
Material materialOf(const tg::Material& g) {
    const auto& pbr = g.pbrMetallicRoughness;
    const Rgb base = rgbOf(pbr.baseColorFactor, Rgb(1.0f));
    const float metallic = static_cast<float>(std::clamp(std::isfinite(pbr.metallicFactor) ? pbr.metallicFactor : 1.0, 0.0, 1.0));
    const float rough = static_cast<float>(std::clamp(std::isfinite(pbr.roughnessFactor) ? pbr.roughnessFactor : 1.0, 0.0, 1.0));
    Material m;
    m.kd = base * (1.0f - metallic);                              // metals have no diffuse term
    m.ks = Rgb(0.04f) * (1.0f - metallic) + base * metallic;      // F0: 4 % for dielectrics, the base colour for metals
    m.ka = m.kd;                                                  // glTF has no ambient: the diffuse colour
    float strength = 1.0f;
    if (const auto it = g.extensions.find("KHR_materials_emissive_strength"); it != g.extensions.end())
        strength = static_cast<float>(std::clamp(num(it->second, "emissiveStrength", 1.0), 0.0, 1e9));
    m.ke = rgbOf(g.emissiveFactor, Rgb(0.0f)) * strength;
    m.roughness = rough;
    // For the Phong models, the Blinn–Phong exponent of the same α: n = 2/α² − 2 (within GL's 128).
    const float alpha = alphaFromRoughness(rough);
    m.shininess = std::clamp(2.0f / (alpha * alpha) - 2.0f, 0.0f, 128.0f);
    return m;
}

Mat4 localMatrix(const tg::Node& n) {
    if (n.matrix.size() == 16) {
        Mat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = static_cast<float>(n.matrix[static_cast<std::size_t>(4 * c + r)]);
        return m;
    }
    Mat4 m(1.0f);
    if (n.translation.size() == 3)
        m = glm::translate(m, Vec3(static_cast<float>(n.translation[0]), static_cast<float>(n.translation[1]),
                                   static_cast<float>(n.translation[2])));
    if (n.rotation.size() == 4) {
        const glm::quat q(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]), static_cast<float>(n.rotation[1]),
                          static_cast<float>(n.rotation[2]));  // glTF: x, y, z, w
        m = m * glm::mat4_cast(glm::normalize(q));
    }
    if (n.scale.size() == 3)
        m = glm::scale(m, Vec3(static_cast<float>(n.scale[0]), static_cast<float>(n.scale[1]), static_cast<float>(n.scale[2])));
    return m;
}

bool finiteMatrix(const Mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r]) || std::abs(m[c][r]) > 1e9f) return false;
    return true;
}

// The chapter's spot: f_spot = (cos α)^e inside the cutoff. glTF's cone falls linearly in
// cos α from 1 at the inner angle to 0 at the outer one; the exponent is chosen so that
// (cos α)^e = ½ where glTF's falloff is ½ (cos α_mid = (cos inner + cos outer) / 2), and the
// cutoff is the outer angle. Equal angles give a hard edge (e = 0).
float spotExponent(double inner, double outer) {
    const double ci = std::cos(inner), co = std::cos(outer);
    if (!(ci > co)) return 0.0f;
    const double mid = 0.5 * (ci + co);
    if (mid >= 1.0) return 0.0f;
    return static_cast<float>(std::clamp(std::log(0.5) / std::log(mid), 0.0, 128.0));
}

}  // namespace

Model loadGltf(const std::string& path) {
    const std::filesystem::path p(path);
    return parseGltf(readModelBytes(path), path, p.has_parent_path() ? p.parent_path().string() : ".");
}

Model parseGltf(const std::string& bytes, const std::string& path, const std::string& base) {
    if (bytes.size() > 0xFFFFFFFFu) throw InputError(trf("mesh file '{}' is too large for glTF", path));
    detail::GltfFindings findings = detail::validateGltf(bytes, path);
    tg::TinyGLTF loader;
    static int allow = 1;
    loader.SetFsCallbacks(tg::FsCallbacks{exists, expand, readWhole, noWrite, base.empty() ? nullptr : &allow});
    tg::Model g;
    loader.SetImageLoader(keepImage, &g);
    std::string err, warn;
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    const bool ok = binary ? loader.LoadBinaryFromMemory(&g, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                         static_cast<unsigned int>(bytes.size()), base)
                           : loader.LoadASCIIFromString(&g, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()), base);
    if (!ok) {
        std::string what = err.empty() ? warn : err;
        while (!what.empty() && (what.back() == '\n' || what.back() == ' ')) what.pop_back();
        std::replace(what.begin(), what.end(), '\n', ';');
        throw InputError(trf("cannot read glTF file '{}': {}", path, what.empty() ? std::string(tr("unknown error")) : what));
    }
    for (const std::string& e : g.extensionsRequired)
        if (e != "KHR_lights_punctual" && e != "KHR_materials_emissive_strength")
            throw InputError(trf("glTF file '{}' requires extension {}, which shadelab does not support", path, e));

    const Reader r(g, path);
    Model model;
    model.format = "gltf";
    model.warnings = std::move(findings.warnings);
    model.notes = std::move(findings.notes);
    // Base-colour textures, decoded once per (texture) the first time a material uses one; one
    // that cannot be decoded leaves the base colour factor, with a note.
    std::map<int, std::shared_ptr<const Texture>> textures;
    auto textureOf = [&](const tg::TextureInfo& info, const std::string& where) -> std::shared_ptr<const Texture> {
        if (info.index < 0) return nullptr;
        auto [it, fresh] = textures.try_emplace(info.index);
        if (!fresh) return it->second;
        if (static_cast<std::size_t>(info.index) >= g.textures.size()) r.fail(trf("{}: texture {} does not exist", where, info.index));
        const tg::Texture& tex = g.textures[static_cast<std::size_t>(info.index)];
        if (tex.source < 0 || static_cast<std::size_t>(tex.source) >= g.images.size()) {
            model.notes.push_back(trf("{}: texture {} has no image it can use; texture not used", where, info.index));
            return nullptr;
        }
        const tg::Image& img = g.images[static_cast<std::size_t>(tex.source)];
        const std::string name = img.uri.empty() || img.uri.rfind("data:", 0) == 0 ? trf("{} image {}", path, tex.source)
                                                                                   : img.uri;
        try {
            auto t = decodeTexture(std::string(img.image.begin(), img.image.end()), name);
            if (tex.sampler >= 0 && static_cast<std::size_t>(tex.sampler) < g.samplers.size()) {
                const tg::Sampler& s = g.samplers[static_cast<std::size_t>(tex.sampler)];
                auto wrap = [](int w) {
                    return w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? Wrap::ClampToEdge
                           : w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? Wrap::MirroredRepeat
                                                                        : Wrap::Repeat;
                };
                t->wrapS = wrap(s.wrapS);
                t->wrapT = wrap(s.wrapT);
            }
            it->second = std::move(t);
        } catch (const InputError& e) {
            model.notes.push_back(trf("{}: texture not used: {}", where, e.what()));
        }
        return it->second;
    };
    auto baseColorTexture = [&](const tg::Material& gm, const std::string& where) -> std::shared_ptr<const Texture> {
        const tg::TextureInfo& info = gm.pbrMetallicRoughness.baseColorTexture;
        if (info.index < 0) return nullptr;
        if (info.texCoord != 0) {
            model.notes.push_back(trf("{}: baseColorTexture uses TEXCOORD_{}; only TEXCOORD_0 is read, texture not used", where,
                                              info.texCoord));
            return nullptr;
        }
        if (info.extensions.count("KHR_texture_transform"))
            model.notes.push_back(trf("{}: KHR_texture_transform is not applied", where));
        return textureOf(info, where + "/pbrMetallicRoughness/baseColorTexture");
    };
    bool skippedModes = false, skippedRange = false;
    std::set<int> doubleSided;  // the materials that say doubleSided, by index

    // The nodes of the scene to draw (the default one, else the first, else every root node).
    std::vector<int> roots;
    const int sceneIndex = g.defaultScene >= 0 ? g.defaultScene : 0;
    if (!g.scenes.empty()) {
        if (static_cast<std::size_t>(sceneIndex) >= g.scenes.size()) r.fail(trf("scene {} does not exist", sceneIndex));
        roots = g.scenes[static_cast<std::size_t>(sceneIndex)].nodes;
    } else {
        std::vector<bool> child(g.nodes.size(), false);
        for (const auto& n : g.nodes)
            for (const int c : n.children)
                if (c >= 0 && static_cast<std::size_t>(c) < g.nodes.size()) child[static_cast<std::size_t>(c)] = true;
        for (std::size_t i = 0; i < g.nodes.size(); ++i)
            if (!child[i]) roots.push_back(static_cast<int>(i));
    }
    std::vector<bool> visited(g.nodes.size(), false);
    std::vector<std::pair<int, Mat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, Mat4(1.0f));
    std::size_t triangles = 0;
    while (!stack.empty()) {
        const auto [ni, parent] = stack.back();
        stack.pop_back();
        if (ni < 0 || static_cast<std::size_t>(ni) >= g.nodes.size())
            r.fail(trf("node {} does not exist (the file has {})", ni, g.nodes.size()));
        if (visited[static_cast<std::size_t>(ni)])
            r.fail(trf("node {} appears twice in the scene's hierarchy (glTF's nodes form a tree)", ni));
        visited[static_cast<std::size_t>(ni)] = true;
        const tg::Node& node = g.nodes[static_cast<std::size_t>(ni)];
        const Mat4 world = parent * localMatrix(node);
        if (!finiteMatrix(world)) r.fail(trf("node {}: its transform is not finite (or exceeds ±1e9)", ni));
        for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, world);

        const Vec3 origin = Vec3(world * Vec4(0, 0, 0, 1));
        const Vec3 forward = Vec3(world * Vec4(0, 0, -1, 0)), up = Vec3(world * Vec4(0, 1, 0, 0));
        if (node.camera >= 0) {
            if (static_cast<std::size_t>(node.camera) >= g.cameras.size()) r.fail(trf("node {}: camera {} does not exist", ni, node.camera));
            const tg::Camera& c = g.cameras[static_cast<std::size_t>(node.camera)];
            if (c.type == "perspective" && glm::length(forward) > 0.0f && glm::length(up) > 0.0f) {
                ModelCamera mc;
                mc.name = c.name;
                mc.camera.eye = origin;
                mc.camera.target = origin + glm::normalize(forward);
                mc.camera.up = glm::normalize(up);
                const double yfov = c.perspective.yfov * 180.0 / std::numbers::pi;
                mc.camera.fovY = static_cast<float>(std::isfinite(yfov) && yfov > 0.01 && yfov < 179.0 ? yfov : 45.0);
                const double zn = c.perspective.znear, zf = c.perspective.zfar;
                mc.camera.nearPlane = static_cast<float>(std::isfinite(zn) && zn > 1e-6 ? zn : 0.1);
                mc.camera.farPlane = static_cast<float>(std::isfinite(zf) && zf > mc.camera.nearPlane ? zf : 0.0);  // 0: infinite
                mc.aspect = static_cast<float>(std::isfinite(c.perspective.aspectRatio) ? std::max(c.perspective.aspectRatio, 0.0) : 0.0);
                model.cameras.push_back(mc);
            } else if (c.type != "perspective") {
                model.notes.push_back(trf("camera {} is {}: only perspective cameras are used", node.camera, c.type));
            }
        }
        if (const auto ext = node.extensions.find("KHR_lights_punctual"); ext != node.extensions.end()) {
            const int li = static_cast<int>(num(ext->second, "light", -1));
            if (li < 0 || static_cast<std::size_t>(li) >= g.lights.size()) r.fail(trf("node {}: light {} does not exist", ni, li));
            const tg::Light& gl = g.lights[static_cast<std::size_t>(li)];
            const double intensity = std::isfinite(gl.intensity) ? std::clamp(gl.intensity, 0.0, 1e9) : 1.0;
            const Rgb c = rgbOf(gl.color, Rgb(1.0f)) * static_cast<float>(intensity);
            LightColor color;
            color.ia = Rgb(0.0f);
            color.id = c;
            color.is = c;
            const Vec3 dir = glm::length(forward) > 0.0f ? glm::normalize(forward) : Vec3(0, 0, -1);
            if (gl.range > 0.0) skippedRange = true;
            if (gl.type == "directional") {
                DirectionalLight l;
                l.direction = dir;
                l.color = color;
                model.lights.emplace_back(l);
            } else if (gl.type == "point" || gl.type == "spot") {
                const Attenuation inverseSquare{0.0f, 0.0f, 1.0f};  // glTF's punctual lights fall off as 1/d²
                if (gl.type == "point") {
                    PointLight l;
                    l.position = origin;
                    l.color = color;
                    l.attenuation = inverseSquare;
                    model.lights.emplace_back(l);
                } else {
                    SpotLight l;
                    l.position = origin;
                    l.direction = dir;
                    l.color = color;
                    l.attenuation = inverseSquare;
                    const double outer = std::clamp(std::isfinite(gl.spot.outerConeAngle) ? gl.spot.outerConeAngle : 0.785, 0.0, std::numbers::pi / 2);
                    const double inner = std::clamp(std::isfinite(gl.spot.innerConeAngle) ? gl.spot.innerConeAngle : 0.0, 0.0, outer);
                    l.cutoff = static_cast<float>(outer * 180.0 / std::numbers::pi);
                    l.exponent = spotExponent(inner, outer);
                    model.lights.emplace_back(l);
                }
            } else {
                model.notes.push_back(trf("light {} has unknown type '{}'; left out", li, gl.type));
            }
        }
        if (node.mesh < 0) continue;
        if (static_cast<std::size_t>(node.mesh) >= g.meshes.size()) r.fail(trf("node {}: mesh {} does not exist", ni, node.mesh));
        const tg::Mesh& gm = g.meshes[static_cast<std::size_t>(node.mesh)];
        const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(world)));
        const bool mirrored = mirrors(world);
        for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
            const tg::Primitive& prim = gm.primitives[pi];
            const std::string where = fmt::format("meshes/{}/primitives/{}", node.mesh, pi);
            if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
                prim.mode != TINYGLTF_MODE_TRIANGLE_FAN && prim.mode != -1) {
                skippedModes = true;
                model.notes.push_back(trf("{}: mode {} (points or lines) has no surface; left out", where, prim.mode));
                continue;
            }
            const auto pos = prim.attributes.find("POSITION");
            if (pos == prim.attributes.end()) continue;  // the validator's warning says so
            const std::vector<Vec3> P = r.vec3(pos->second, where + "/attributes/POSITION");
            std::vector<Vec3> N;
            if (const auto nit = prim.attributes.find("NORMAL"); nit != prim.attributes.end()) {
                N = r.vec3(nit->second, where + "/attributes/NORMAL");
                if (N.size() != P.size()) r.fail(trf("{}: {} normals for {} positions", where, N.size(), P.size()));
            }
            std::vector<Vec2> UV;
            if (const auto tit = prim.attributes.find("TEXCOORD_0"); tit != prim.attributes.end()) {
                UV = r.uv(tit->second, where + "/attributes/TEXCOORD_0");
                if (UV.size() != P.size()) r.fail(trf("{}: {} texture coordinates for {} positions", where, UV.size(), P.size()));
            }
            std::vector<std::uint32_t> idx;
            if (prim.indices >= 0) {
                idx = r.indices(prim.indices, where + "/indices");
                for (std::size_t i = 0; i < idx.size(); ++i)
                    if (idx[i] >= P.size())
                        r.fail(trf("{}/indices: element {} is {}, but there are {} vertices", where, i, idx[i], P.size()));
            } else {
                idx.resize(P.size());
                for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
            }
            ModelPart part;
            Mesh& mesh = part.mesh;
            mesh.positions.reserve(P.size());
            for (const Vec3& q : P) mesh.positions.push_back(Vec3(world * Vec4(q, 1.0f)));
            // A normal of length 0 points nowhere: eq. 10.9 gives the primitive's normals instead.
            std::size_t zeroNormals = 0;
            for (const Vec3& n : N) {
                const Vec3 w = normalMatrix * n;
                const float len = glm::length(w);
                if (!(len > 0.0f && std::isfinite(len))) ++zeroNormals;
                mesh.normals.push_back(len > 0.0f && std::isfinite(len) ? w / len : Vec3(0.0f, 1.0f, 0.0f));
            }
            if (zeroNormals) {
                mesh.normals.clear();
                model.notes.push_back(trnf("{}/attributes/NORMAL: {} normal of length 0: eq. 10.9 gives the normals in place of the file's",
                                           "{}/attributes/NORMAL: {} normals of length 0: eq. 10.9 gives the normals in place of the file's",
                                           zeroNormals, where, zeroNormals));
            }
            mesh.uvs = std::move(UV);
            auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
                if (a == b || b == c || a == c) return;  // degenerate (strips use them as joints)
                if (mirrored) std::swap(b, c);
                mesh.addFace({a, b, c});
            };
            const int mode = prim.mode == -1 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
            if (mode == TINYGLTF_MODE_TRIANGLES) {
                for (std::size_t i = 0; i + 2 < idx.size(); i += 3) tri(idx[i], idx[i + 1], idx[i + 2]);
            } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                for (std::size_t i = 0; i + 2 < idx.size(); ++i)
                    if (i % 2 == 0) tri(idx[i], idx[i + 1], idx[i + 2]);
                    else tri(idx[i + 1], idx[i], idx[i + 2]);
            } else {
                for (std::size_t i = 1; i + 1 < idx.size(); ++i) tri(idx[0], idx[i], idx[i + 1]);
            }
            if (mesh.faceCount() == 0) continue;
            triangles += mesh.faceCount();
            if (triangles > kMaxModelTriangles) r.fail(trf("more than {} triangles (the limit for one model)", kMaxModelTriangles));
            if (prim.material >= 0 && static_cast<std::size_t>(prim.material) < g.materials.size()) {
                const tg::Material& gmat = g.materials[static_cast<std::size_t>(prim.material)];
                part.material = materialOf(gmat);
                part.materialName = gmat.name.empty() ? trf("material {}", prim.material) : gmat.name;
                if (gmat.doubleSided) doubleSided.insert(prim.material);
                // An emissive texture is not drawn; its mean colour (the 1 × 1 level) scales the
                // emissive factor, so that a label that glows in places does not glow all over.
                if (gmat.emissiveTexture.index >= 0 && std::max({part.material->ke.r, part.material->ke.g, part.material->ke.b}) > 0.0f)
                    if (const auto t = textureOf(gmat.emissiveTexture, fmt::format("materials/{}/emissiveTexture", prim.material)))
                        part.material->ke *= t->levels.back().texel(0, 0);
                if (!mesh.uvs.empty()) part.texture = baseColorTexture(gmat, fmt::format("materials/{}", prim.material));
                else if (gmat.pbrMetallicRoughness.baseColorTexture.index >= 0)
                    model.notes.push_back(trf("{}: baseColorTexture not used: the primitive has no TEXCOORD_0", where));
            } else {
                part.material = materialOf(tg::Material{});  // glTF's default material
                part.materialName = "(glTF default)";
            }
            part.reflection = ReflectionModel::CookTorrance;
            model.parts.push_back(std::move(part));
        }
    }
    if (skippedRange) model.notes.push_back(tr("light range is not used: the chapter's f_att has no cut-off (docs/models.md)"));
    if (!doubleSided.empty()) {
        std::string which;
        for (const int m : doubleSided) which += fmt::format("{}materials/{}", which.empty() ? "" : ", ", m);
        model.notes.push_back(trnf("{} is double-sided: culling and two-sided lighting are the scene's, not a material's; "
                                   "render.cull_backfaces false and render.two_sided true show both sides (docs/models.md)",
                                   "{} are double-sided: culling and two-sided lighting are the scene's, not a material's; "
                                   "render.cull_backfaces false and render.two_sided true show both sides (docs/models.md)",
                                   doubleSided.size(), which));
    }
    if (model.parts.empty() && roots.empty())
        throw InputError(g.scenes.empty() ? trf("glTF file '{}' has no triangles in its scene: it has no nodes", path)
                                          : trf("glTF file '{}' has no triangles in its scene: scenes/{} lists no nodes", path, sceneIndex));
    if (model.parts.empty())
        throw InputError(skippedModes ? trf("glTF file '{}' has no triangles in its scene (only points or lines, which have no "
                                            "surface to shade)", path)
                                      : trf("glTF file '{}' has no triangles in its scene", path));
    return model;
}

}  // namespace shadelab
