#include "gl/program.h"
#include <shadelab/i18n_format.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <fmt/format.h>

namespace shadelab::gl {

// The one line that differs between GLSL 3.30 and GLSL ES 3.00: the version, and ES's default
// precisions (highp throughout, as the CPU's floats). Everything else is the same source;
// lighting.glsl's #ifdef GL_ES picks ES's light texture.
const char* const kVersionLine =
#ifdef SHADELAB_GLES
    "#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler2D;\nprecision highp sampler2DArray;\n";
#else
    "#version 330 core\n";
#endif

namespace {

// The light packing, one table for both ends: 6 RGBA32F texels a light. Each row is one field:
// where it goes (texel, first component, how many), how packLight takes it from the light, and
// the GLSL statement that reads it back from texels t0 … t5 (SL_UNPACK_LIGHT, which lighting.glsl's
// fetchLight and blockLight expand). A field added here reaches both, or neither.
struct LightSlot {
    int texel, component, count;
    const char* glsl;
    void (*pack)(const PunctualLight& l, int shadowLayer, float* out);
};

float typeCode(PunctualLight::Type t) {  // lighting.glsl's kLightPoint, kLightDirectional, kLightSpot
    switch (t) {
        case PunctualLight::Type::Point: return 0.0f;
        case PunctualLight::Type::Directional: return 1.0f;
        case PunctualLight::Type::Spot: return 2.0f;
    }
    return 0.0f;
}

void put3(Vec3 v, float* o) {
    o[0] = v.x;
    o[1] = v.y;
    o[2] = v.z;
}

constexpr LightSlot kLightPacking[] = {
    {0, 0, 3, "l.position = t0.xyz;", [](const PunctualLight& l, int, float* o) { put3(l.position, o); }},
    {0, 3, 1, "l.type = int(t0.w + 0.5);", [](const PunctualLight& l, int, float* o) { o[0] = typeCode(l.type); }},
    {1, 0, 3, "l.direction = t1.xyz;", [](const PunctualLight& l, int, float* o) { put3(l.direction, o); }},
    {1, 3, 1, "l.cosCutoff = t1.w;", [](const PunctualLight& l, int, float* o) { o[0] = l.cosCutoff; }},
    {2, 0, 3, "l.ia = t2.rgb;", [](const PunctualLight& l, int, float* o) { put3(l.color.ia, o); }},
    {2, 3, 1, "l.hasCone = t2.w > 0.5;", [](const PunctualLight& l, int, float* o) { o[0] = l.hasCone ? 1.0f : 0.0f; }},
    {3, 0, 3, "l.id = t3.rgb;", [](const PunctualLight& l, int, float* o) { put3(l.color.id, o); }},
    {3, 3, 1, "l.exponent = t3.w;", [](const PunctualLight& l, int, float* o) { o[0] = l.exponent; }},
    {4, 0, 3, "l.is = t4.rgb;", [](const PunctualLight& l, int, float* o) { put3(l.color.is, o); }},
    {4, 3, 1, "l.shadow = int(floor(t4.w + 0.5));", [](const PunctualLight&, int layer, float* o) { o[0] = static_cast<float>(layer); }},
    {5, 0, 3, "l.attenuation = t5.xyz;",
     [](const PunctualLight& l, int, float* o) { put3(Vec3(l.attenuation.a, l.attenuation.b, l.attenuation.c), o); }},
};

constexpr int kLightTexels = 6;

// "#define SL_UNPACK_LIGHT(l, t0, …, t5) …": the table's GLSL side, before the library.
std::string unpackLightMacro() {
    std::string m = "#define SL_UNPACK_LIGHT(l, t0, t1, t2, t3, t4, t5)";
    for (const LightSlot& s : kLightPacking) m += std::string(" ") + s.glsl;
    return m + "\n";
}

}  // namespace

std::string shaderLibrary() {
    return std::string(kVersionLine) + unpackLightMacro() + kGlsl_common_glsl + kGlsl_lighting_glsl + kGlsl_reflection_glsl;
}

namespace {

GLuint compile(GLenum stage, const std::string& body, const std::string& defines, const std::string& afterLibrary) {
    const std::string src = stageSource(body, {defines, afterLibrary});
    const GLuint sh = glCreateShader(stage);
    const char* p = src.c_str();
    glShaderSource(sh, 1, &p, nullptr);
    glCompileShader(sh);
    GLint ok = 0;
    glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        GLint len = 0;
        glGetShaderiv(sh, GL_INFO_LOG_LENGTH, &len);
        std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
        glGetShaderInfoLog(sh, len, nullptr, log.data());
        glDeleteShader(sh);
        throw IoError(stage == GL_VERTEX_SHADER ? trf("GLSL vertex shader does not compile: {}", log)
                                                   : trf("GLSL fragment shader does not compile: {}", log));
    }
    return sh;
}

}  // namespace

GLuint buildProgram(const std::string& vertex, const std::string& fragment,
                    const std::vector<std::pair<GLuint, const char*>>& attributes, const std::string& defines,
                    const std::string& afterLibrary) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex, defines, afterLibrary);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, defines, afterLibrary);
    const GLuint prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    for (const auto& [index, name] : attributes) glBindAttribLocation(prog, index, name);
#ifndef SHADELAB_GLES  // ES: a fragment shader's only output is at location 0
    glBindFragDataLocation(prog, 0, "fragColor");
#endif
    glLinkProgram(prog);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(prog, GL_LINK_STATUS, &ok);
    if (!ok) {
        GLint len = 0;
        glGetProgramiv(prog, GL_INFO_LOG_LENGTH, &len);
        std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
        glGetProgramInfoLog(prog, len, nullptr, log.data());
        glDeleteProgram(prog);
        throw IoError(trf("GLSL program does not link: {}", log));
    }
    return prog;
}

namespace {

// A light's type as one letter of a program's key, and the GLSL constant that letter selects
// (shaders/lighting.glsl); a new type fails to compile here (-Wswitch) or throws, never falls
// through to another type's arithmetic.
char typeLetter(PunctualLight::Type t) {
    switch (t) {
    case PunctualLight::Type::Point: return 'P';
    case PunctualLight::Type::Directional: return 'D';
    case PunctualLight::Type::Spot: return 'S';
    }
    throw std::logic_error("typeLetter: a light type without its letter");
}

const char* glslLightType(char letter) {
    switch (letter) {
    case 'P': return "kLightPoint";
    case 'D': return "kLightDirectional";
    case 'S': return "kLightSpot";
    default: throw std::logic_error(fmt::format("glslLightType: no light type '{}'", letter));
    }
}

}  // namespace

void lightLetters(const std::vector<PunctualLight>& lights, std::string& types, std::string& colors) {
    types.clear();
    colors.clear();
    for (const PunctualLight& l : lights) {
        const char c = typeLetter(l.type);
        types += l.color.ia != Rgb(0.0f) ? c : static_cast<char>(c - 'A' + 'a');
        colors += l.color.id == l.color.is ? '=' : '+';
    }
}

ProgramText programText(const ProgramChoice& c) {
    std::string defines = fmt::format(
        "#define SL_SHADING {}\n#define SL_TWO_SIDED {}\n#define SL_LOCAL_VIEWER {}\n#define SL_SRGB {}\n"
        "#define SL_FLAT_CENTROID {}\n",
        static_cast<int>(c.shading), c.twoSided ? 1 : 0, c.localViewer ? 1 : 0, c.srgb ? 1 : 0, c.centroid ? 1 : 0);
    if (c.block) defines += fmt::format("#define SL_LIGHT_BLOCK {}\n", std::max<std::size_t>(c.lightTypes.size(), 1));
    if (c.positiveShininess) defines += "#define SL_POSITIVE_SHININESS\n";
    if (c.shadows) defines += "#define SL_SHADOWS\n";
    if (c.textured) defines += "#define SL_TEXTURE\n";
    // eq. 10.7 for this object: the model and the light types are constants, so the
    // compiler keeps only the branches they take.
    // By their names in reflection.glsl (kModelPhong, kDistributionBeckmann, …): what a reader of
    // the exported program sees.
    static const char* const kModels[] = {"kModelLambert", "kModelPhong", "kModelBlinnPhong", "kModelCookTorrance", "kModelOrenNayar"};
    static const char* const kDistributions[] = {"kDistributionBeckmann", "kDistributionGGX"};
    static const char* const kGeometries[] = {"kGeometryCookTorrance", "kGeometrySmith"};
    const std::string model = fmt::format("{}, {}, {}", kModels[static_cast<int>(c.reflection.model)],
                                          kDistributions[static_cast<int>(c.reflection.microfacet.distribution)],
                                          kGeometries[static_cast<int>(c.reflection.microfacet.geometry)]);
    std::string shade = c.block ? fmt::format("uniform vec4 uLightProducts[{}];\nuniform vec3 uBase;\n",
                                            3 * std::max<std::size_t>(c.lightTypes.size(), 1))
                              : std::string();
    shade += "uniform Material uMaterial;\nuniform vec3 uAmbient;\n";
    // A textured object: shadeWith(P, N, V, m) for any material (Kd × texel per pixel, or Kd =
    // 0 for the vertices' colour without the diffuse terms), whose products Kd·Id are then
    // formed per point; and shadeDiffuse, the diffuse terms alone.
    shade += c.textured ? "vec3 shadeWith(vec3 P, vec3 N, vec3 V, Material m) {\n"
                      : "vec3 shadeAll(vec3 P, vec3 N, vec3 V) {\n    Material m = uMaterial;\n";
    // Ke + Ka·A: per object in the specialized programs (the same float operations).
    shade += "    // eq. 10.7 for this object: Ke + Ka·A, then each light's terms (its type and the reflection model\n"
             "    // are constants; hasAmbient false: the light's Ia is 0)\n";
    shade += c.block ? "    vec3 I = uBase;\n" : "    vec3 I = m.ke + m.ka * uAmbient;\n";
    std::string diffuse = "vec3 shadeDiffuse(vec3 P, vec3 N, vec3 V) {\n    Material m = uMaterial;\n    vec3 I = vec3(0.0);\n";
    const char* const modelIndex = kModels[static_cast<int>(c.reflection.model)];
    if (c.block) {
        for (std::size_t i = 0; i < c.lightTypes.size(); ++i) {
            const char t = static_cast<char>(std::toupper(static_cast<unsigned char>(c.lightTypes[i])));
            const char* type = glslLightType(t);
            if (c.textured) {
                shade += fmt::format("    I += lightTermsWith(P, N, V, m, {}, blockLight({}, {}), {});\n", model, i, type,
                                     t == c.lightTypes[i] ? "true" : "false");
                diffuse += fmt::format("    I += diffuseTermOnly(P, N, V, m, {}, blockLight({}, {}));\n", modelIndex, i, type);
                continue;
            }
            shade += fmt::format(
                "    I += lightTermsProducts(P, N, V, m, {}, blockLight({}, {}), {}, {}, uLightProducts[{}].rgb, "
                "uLightProducts[{}].rgb, uLightProducts[{}].rgb);\n",
                model, i, type, t == c.lightTypes[i] ? "true" : "false", c.lightColors[i] == '=' ? "true" : "false", 3 * i,
                3 * i + 1, 3 * i + 2);
        }
    } else {
        shade += fmt::format("    for (int i = 0; i < uLightCount; ++i) I += lightTerms(P, N, V, m, {}, fetchLight(i));\n", model);
        diffuse += fmt::format("    for (int i = 0; i < uLightCount; ++i) I += diffuseTermOnly(P, N, V, m, {}, fetchLight(i));\n",
                               modelIndex);
    }
    shade += "    return I;\n}\n";
    if (c.textured) {
        shade += diffuse + "    return I;\n}\n";
        shade += "vec3 shadeAll(vec3 P, vec3 N, vec3 V) { return shadeWith(P, N, V, uMaterial); }\n";
        shade += "vec3 shadeRest(vec3 P, vec3 N, vec3 V) {\n    Material m = uMaterial;\n    m.kd = vec3(0.0);\n"
                 "    return shadeWith(P, N, V, m);\n}\n";
    }
    return {defines, shade};
}

std::string stageSource(const std::string& body, const ProgramText& text, const char* versionLine) {
    return std::string(versionLine ? versionLine : kVersionLine) + text.defines + unpackLightMacro() + kGlsl_common_glsl +
           kGlsl_lighting_glsl + kGlsl_reflection_glsl + text.afterLibrary + body;
}

Layout layoutFor(const Scene& scene, const Object& obj) {
    const ShadingMode shading = obj.shading.value_or(scene.render.shading);
    return shading != ShadingMode::Flat ? Layout::Indexed
           : scene.render.flatSource == FlatSource::Provoking ? Layout::ProvokingFan
                                                               : Layout::Expanded;
}

bool textured(const Object& obj) {
    return obj.texture && !obj.texture->levels.empty() && obj.mesh.uvs.size() == obj.mesh.positions.size();
}

std::vector<std::uint32_t> triangleIndices(const Mesh& mesh, bool provokingFan) {
    std::vector<std::uint32_t> idx;
    idx.reserve(3 * mesh.triangleCount());
    for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
        const std::uint32_t b = mesh.faceStart[f], e = mesh.faceStart[f + 1];
        for (std::uint32_t k = b + 1; k + 1 < e; ++k) {
            if (provokingFan) idx.insert(idx.end(), {mesh.corners[k - 1], mesh.corners[k], mesh.corners[e - 1]});
            else idx.insert(idx.end(), {mesh.corners[b], mesh.corners[k], mesh.corners[k + 1]});
        }
    }
    return idx;
}

void packLight(const PunctualLight& l, std::vector<float>& out, int shadowLayer) {
    float t[4 * kLightTexels] = {};  // a component no row fills stays 0
    for (const LightSlot& s : kLightPacking) s.pack(l, shadowLayer, t + 4 * s.texel + s.component);
    out.insert(out.end(), std::begin(t), std::end(t));
}

}  // namespace shadelab::gl
