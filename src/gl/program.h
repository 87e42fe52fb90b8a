// GLSL programs assembled from the embedded shaders/*.glsl files.
#pragma once

#include <string>
#include <vector>

#include <shadelab/light.h>
#include <shadelab/scene.h>
#include <shadelab/shade.h>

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

/// How an object's vertices reach GL (the gl backend, and `export --glsl`).
enum class Layout {
    Indexed,       ///< Gouraud and Phong: shared vertices, a fan from each face's first corner
    ProvokingFan,  ///< flat, GL's rule: shared vertices, a fan round each face's last corner
    Expanded,      ///< flat at the centroid: three vertices per triangle with the face's point and normal
};
Layout layoutFor(const Scene& scene, const Object& obj);

/// Whether the object is drawn with its texture (one with levels, and a (s, t) per vertex).
bool textured(const Object& obj);

/// Each face as a fan of triangles, three vertex indices each: from the face's first corner, or
/// (provokingFan) round its last, so that the last corner is every triangle's provoking vertex,
/// whose colour GL_FLAT and flat outputs take. What the GL backends and the exported programs draw.
std::vector<std::uint32_t> triangleIndices(const Mesh& mesh, bool provokingFan);

/// The most lights a program takes from the uniform block (6 vec4 each within GL 3.3's
/// guaranteed 16 KiB); more go through the buffer texture in a loop.
inline constexpr std::size_t kMaxBlockLights = 160;

/// What one GLSL program is specialized for (the gl backend compiles one per combination and
/// `shadelab export --glsl` writes the one each object needs): the shading mode, the reflection
/// model, the render settings it reads, and the light list as one letter a light (P, D, S; lower
/// case without an ambient intensity) and one a light's colours ('=': Id equals Is).
struct ProgramChoice {
    ShadingMode shading = ShadingMode::Phong;
    Reflection reflection;
    bool twoSided = false, localViewer = true, srgb = false, centroid = false;
    std::string lightTypes, lightColors;
    bool block = true;  ///< the lights in the uniform block (else the buffer texture, in a loop)
    bool positiveShininess = false, shadows = false, textured = false;
};

/// The light list's letters of a ProgramChoice: each light's type (lower case when it has no
/// ambient intensity: the program leaves its ambient term out) and '=' where its Id equals its Is
/// (the program reads one colour).
void lightLetters(const std::vector<PunctualLight>& lights, std::string& types, std::string& colors);

/// The text a program adds to the library: its #defines (after the version line) and the GLSL
/// after the library (its uniforms and shadeAll: eq. 10.7 with the lights and model as constants).
struct ProgramText {
    std::string defines, afterLibrary;
};
ProgramText programText(const ProgramChoice& choice);

/// One stage's whole source as it is compiled: the version line (the build's, unless given), the
/// defines, the light unpacking macro, the library, `afterLibrary`, then the stage's body.
std::string stageSource(const std::string& body, const ProgramText& text, const char* versionLine = nullptr);

/// Appends one light's 6 RGBA32F texels, the layout lighting.glsl's fetchLight reads;
/// `shadowLayer` is the first layer of its shadow map, or −1.
void packLight(const PunctualLight& light, std::vector<float>& out, int shadowLayer = -1);

}  // namespace shadelab::gl
