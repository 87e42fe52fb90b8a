#include "gl/context.h"
#include <shadelab/i18n_format.h>
#include <shadelab/detail/keep_loaded.h>

#include <vector>

#include <fmt/format.h>

namespace shadelab::gl {

#ifdef __EMSCRIPTEN__
Context::Context(Profile) {
    throw GlUnavailable("no OpenGL context of its own in the browser: the gl backend draws in the page's WebGL 2 context");
}
Context::~Context() = default;
#else
namespace {

std::string eglErrorName(EGLint e) {
    switch (e) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        default: return fmt::format("0x{:04x}", e);
    }
}

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const std::string s(list), n(name);
    for (std::size_t p = s.find(n); p != std::string::npos; p = s.find(n, p + 1))
        if ((p == 0 || s[p - 1] == ' ') && (p + n.size() == s.size() || s[p + n.size()] == ' ')) return true;
    return false;
}

}  // namespace

Context::Context(Profile profile) {
    std::vector<std::string> tried;
    // 1. Mesa's surfaceless platform (no window system at all), 2. the default display.
    const char* clientExts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (hasExtension(clientExts, "EGL_MESA_platform_surfaceless")) {
        display_ = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
            tried.push_back(trf("EGL surfaceless platform: {}", eglErrorName(eglGetError())));
            display_ = EGL_NO_DISPLAY;
        }
    } else {
        tried.push_back(tr("EGL surfaceless platform: EGL_MESA_platform_surfaceless not offered"));
    }
    if (display_ == EGL_NO_DISPLAY) {
        display_ = eglGetDisplay(EGL_DEFAULT_DISPLAY);
        EGLint major = 0, minor = 0;
        if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
            tried.push_back(trf("EGL default display: {}", eglErrorName(eglGetError())));
            display_ = EGL_NO_DISPLAY;
        }
    }
    auto fail = [&](const std::string& why) {
        tried.push_back(why);
        std::string msg = tr("no OpenGL context could be created; tried: ");
        for (std::size_t i = 0; i < tried.size(); ++i) msg += (i ? "; " : "") + tried[i];
        if (display_ != EGL_NO_DISPLAY) eglTerminate(display_);
        display_ = EGL_NO_DISPLAY;
        throw GlUnavailable(msg);
    };
    if (display_ == EGL_NO_DISPLAY) fail(tr("(no EGL display)"));
    if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API): " + eglErrorName(eglGetError()));
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    const bool noConfig = hasExtension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_no_config_context");
    if (!eglChooseConfig(display_, configAttribs, &config, 1, &count) || count == 0) {
        if (!noConfig) fail(tr("eglChooseConfig: no OpenGL-renderable config"));
        config = EGL_NO_CONFIG_KHR;
    }
    std::vector<EGLint> attribs;
    if (profile == Profile::Core33) {
        attribs = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
                   EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    } else {
        attribs = {EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
    }
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, attribs.data());
    if (context_ == EGL_NO_CONTEXT)
        fail(fmt::format("eglCreateContext ({}): {}", profile == Profile::Core33 ? "OpenGL 3.3 core" : tr("compatibility"),
                         eglErrorName(eglGetError())));
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
        const std::string e = eglErrorName(eglGetError());
        eglDestroyContext(display_, context_);
        context_ = EGL_NO_CONTEXT;
        fail(trf("eglMakeCurrent without a surface: {}", e));
    }
    ::shadelab::detail::keepLoadedLibraries();  // sanitizer builds: the driver stays loaded (shadelab/detail/keep_loaded.h)
}

Context::~Context() {
    if (display_ != EGL_NO_DISPLAY) {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
        eglTerminate(display_);
    }
}
#endif  // __EMSCRIPTEN__

std::string Context::vendor() const { return reinterpret_cast<const char*>(glGetString(GL_VENDOR)); }
std::string Context::renderer() const { return reinterpret_cast<const char*>(glGetString(GL_RENDERER)); }
std::string Context::version() const { return reinterpret_cast<const char*>(glGetString(GL_VERSION)); }

Framebuffer::Framebuffer(int width, int height, GLenum colorFormat) : width_(width), height_(height) {
    glGenFramebuffers(1, &fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glGenRenderbuffers(1, &color_);
    glBindRenderbuffer(GL_RENDERBUFFER, color_);
    glRenderbufferStorage(GL_RENDERBUFFER, colorFormat, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
    glGenRenderbuffers(1, &depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw IoError(trf("GL: a {}×{} framebuffer is not complete", width, height));
    glViewport(0, 0, width, height);
}

void Framebuffer::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, width_, height_);
}

Framebuffer::~Framebuffer() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteRenderbuffers(1, &color_);
    glDeleteRenderbuffers(1, &depth_);
    glDeleteFramebuffers(1, &fbo_);
}

void checkGl(const char* what) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR) throw IoError(trf("GL error 0x{:04x} in {}", e, tr(what)));
}

}  // namespace shadelab::gl

#include <cstring>

#include <shadelab/image.h>

namespace shadelab::gl {

Image readImage(int width, int height) {
    Image img;
    readImage(width, height, img);
    return img;
}

void readImage(int width, int height, Image& img) {
    std::vector<unsigned char> rgba(static_cast<std::size_t>(width) * height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    checkGl(N_("glReadPixels"));
    img.width = width;
    img.height = height;
    img.rgb.resize(static_cast<std::size_t>(width) * height * 3);
    for (int y = 0; y < height; ++y) {
        const unsigned char* src = &rgba[static_cast<std::size_t>(height - 1 - y) * width * 4];
        std::uint8_t* dst = img.pixel(0, y);
        for (int x = 0; x < width; ++x) {
            dst[3 * x + 0] = src[4 * x + 0];
            dst[3 * x + 1] = src[4 * x + 1];
            dst[3 * x + 2] = src[4 * x + 2];
        }
    }
}

void beginFrameState() {
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
}

void clearTo(const unsigned char rgb[3]) {
    glClearColor(rgb[0] / 255.0f, rgb[1] / 255.0f, rgb[2] / 255.0f, 1.0f);
#ifdef SHADELAB_GLES
    glClearDepthf(1.0f);
#else
    glClearDepth(1.0);
#endif
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

}  // namespace shadelab::gl
