// Dear ImGui's OpenGL3 backend, compiled from Debian's libimgui-dev copy (its path comes from CMake as
// IMGUI_OPENGL3_BACKEND_SOURCE). Under OSMesa the backend's own GL loader (gl3w) finds no entry points, so it
// is built with IMGUI_IMPL_OPENGL_LOADER_CUSTOM against the prototypes that OSMesa exports.
#include "render/gl.hpp"
#define IMGUI_IMPL_OPENGL_LOADER_CUSTOM
#include IMGUI_OPENGL3_BACKEND_SOURCE

#include "render/imgui_backend.hpp"

namespace vb::render {

bool imgui_backend_init() {
  return ImGui_ImplOpenGL3_Init("#version 330 core");
}
void imgui_backend_shutdown() {
  ImGui_ImplOpenGL3_Shutdown();
}
void imgui_backend_new_frame() {
  ImGui_ImplOpenGL3_NewFrame();
}
void imgui_backend_render(ImDrawData* data) {
  ImGui_ImplOpenGL3_RenderDrawData(data);
}

}  // namespace vb::render
