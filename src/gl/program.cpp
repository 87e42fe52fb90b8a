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

std::string shaderLibrary() {
    return std::string(kVersionLine) + kGlsl_common_glsl + kGlsl_lighting_glsl + kGlsl_reflection_glsl;
}

namespace {

GLuint compile(GLenum stage, const std::string& body, const std::string& defines, const std::string& afterLibrary) {
    const std::string src = std::string(kVersionLine) + defines + kGlsl_common_glsl + kGlsl_lighting_glsl +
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
    float type = 0.0f;  // lighting.glsl's kLightPoint, kLightDirectional, kLightSpot
    switch (l.type) {
        case PunctualLight::Type::Point: type = 0.0f; break;
        case PunctualLight::Type::Directional: type = 1.0f; break;
        case PunctualLight::Type::Spot: type = 2.0f; break;
    }
    const float t[24] = {l.position.x,    l.position.y,    l.position.z,    type,
                         l.direction.x,   l.direction.y,   l.direction.z,   l.cosCutoff,
                         l.color.ia.r,    l.color.ia.g,    l.color.ia.b,    l.hasCone ? 1.0f : 0.0f,
                         l.color.id.r,    l.color.id.g,    l.color.id.b,    l.exponent,
                         l.color.is.r,    l.color.is.g,    l.color.is.b,    static_cast<float>(shadowLayer),
                         l.attenuation.a, l.attenuation.b, l.attenuation.c, 0.0f};
    out.insert(out.end(), std::begin(t), std::end(t));
}

}  // namespace shadelab::gl
