#include "gl/program.h"
#include <shadelab/i18n_format.h>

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
    const std::string src = std::string(kVersionLine) + defines + unpackLightMacro() + kGlsl_common_glsl + kGlsl_lighting_glsl +
                            kGlsl_reflection_glsl + afterLibrary + body;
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

void packLight(const PunctualLight& l, std::vector<float>& out, int shadowLayer) {
    float t[4 * kLightTexels] = {};  // a component no row fills stays 0
    for (const LightSlot& s : kLightPacking) s.pack(l, shadowLayer, t + 4 * s.texel + s.component);
    out.insert(out.end(), std::begin(t), std::end(t));
}

}  // namespace shadelab::gl
