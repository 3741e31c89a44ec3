#pragma once
// ImGui's OpenGL3 renderer backend, built from the source Debian ships (imgui_backend.cpp), behind plain
// functions so that no other file needs the backend's header. Acts on the current ImGui context.
struct ImDrawData;

namespace vb::render {

bool imgui_backend_init();  // GLSL "#version 330 core"
void imgui_backend_shutdown();
void imgui_backend_new_frame();
void imgui_backend_render(ImDrawData* data);

}  // namespace vb::render
