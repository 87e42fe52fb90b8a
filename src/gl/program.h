// GLSL programs assembled from the embedded shaders/*.glsl files.
#pragma once

#include <string>
#include <vector>

#include <shadelab/light.h>

#include "gl/context.h"

namespace shadelab::gl {

// The embedded sources (generated from shaders/ by cmake/EmbedShaders.cmake).
extern const char* const kGlsl_common_glsl;
extern const char* const kGlsl_lighting_glsl;
extern const char* const kGlsl_reflection_glsl;
extern const char* const kGlsl_shade_vert;
extern const char* const kGlsl_shade_frag;
extern const char* const kGlsl_shadow_vert;
extern const char* const kGlsl_shadow_frag;

/// "#version 330 core" + common + lighting + reflection: the library every stage includes.
std::string shaderLibrary();

/// Compiles and links a program from a vertex and a fragment source (each prefixed with
/// shaderLibrary(), with `prelude` — #defines, and code that uses the library — spliced in
/// after the version line and after the library respectively); throws IoError with the
/// compiler's log.
GLuint buildProgram(const std::string& vertex, const std::string& fragment,
                    const std::vector<std::pair<GLuint, const char*>>& attributes, const std::string& defines = "",
                    const std::string& afterLibrary = "");

/// Appends one light's 6 RGBA32F texels, the layout lighting.glsl's fetchLight reads;
/// `shadowLayer` is the first layer of its shadow map, or −1.
void packLight(const PunctualLight& light, std::vector<float>& out, int shadowLayer = -1);

}  // namespace shadelab::gl
