// The OpenGL API the gl backend and the viewer call: desktop OpenGL 3.3 through libepoxy, or,
// in the browser build (emscripten), OpenGL ES 3.0 as WebGL 2 (docs/web.md lists what differs).
#pragma once

#ifdef __EMSCRIPTEN__
#include <GLES3/gl3.h>
#define SHADELAB_GLES 1
#else
#include <epoxy/gl.h>
#endif
