// A headless OpenGL context through EGL (Mesa's surfaceless platform, else the default
// display), rendering into framebuffer objects: no window and no X server. (In the browser
// build the page's WebGL 2 context is the only one: Context throws GlUnavailable there.)
#pragma once

#include <string>

#ifndef __EMSCRIPTEN__
#include <epoxy/egl.h>
#endif
#include <shadelab/gl_api.h>

#include <shadelab/error.h>

namespace shadelab::gl {

/// No usable GL: the message says what was tried. The CLI exits 1.
class GlUnavailable : public IoError {
public:
    using IoError::IoError;
};

enum class Profile {
    Core33,         ///< OpenGL 3.3 core (the GLSL backend)
    Compatibility,  ///< legacy fixed-function GL (glLight, glMaterial, glShadeModel)
};

class Context {
public:
    explicit Context(Profile profile);  ///< throws GlUnavailable
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    std::string vendor() const;
    std::string renderer() const;
    std::string version() const;

private:
#ifndef __EMSCRIPTEN__
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
#endif
};

/// An offscreen target: a colour and a depth renderbuffer of the given size, bound.
class Framebuffer {
public:
    Framebuffer(int width, int height, GLenum colorFormat = GL_RGBA8);
    ~Framebuffer();
    Framebuffer(const Framebuffer&) = delete;
    Framebuffer& operator=(const Framebuffer&) = delete;

    /// Binds it (read and draw) with a viewport covering it.
    void bind() const;
    GLuint id() const { return fbo_; }

private:
    GLuint fbo_ = 0, color_ = 0, depth_ = 0;
    int width_ = 0, height_ = 0;
};

/// Throws IoError naming `what` if GL has recorded an error.
void checkGl(const char* what);

}  // namespace shadelab::gl

namespace shadelab {
struct Image;
}

namespace shadelab::gl {

/// Reads the bound framebuffer's RGB bytes into an Image, flipping rows: GL's row 0 is the
/// bottom, the image's the top.
Image readImage(int width, int height);
/// The same into an existing image (resized if needed; its storage is reused).
void readImage(int width, int height, Image& into);

/// The state a frame starts from in a context that other drawing shares: blending and the
/// scissor test off.
void beginFrameState();

/// Clears colour (to the given bytes, exactly) and depth.
void clearTo(const unsigned char rgb[3]);

}  // namespace shadelab::gl
