#pragma once
// The one place GL is included. OSMesa exports every core-profile entry point, so the prototypes from the
// system headers are used directly (no loader; ImGui's OpenGL3 backend is built with
// IMGUI_IMPL_OPENGL_LOADER_CUSTOM).
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
