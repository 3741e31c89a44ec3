#pragma once
// GLSL programs from the sources in shaders/, which the build embeds into the binary
// (core/embed_files.cmake).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace vb::render {

namespace detail {
struct EmbeddedShader {
  const char* name;    // file name in shaders/, e.g. "disk.vert"
  const char* source;  // GLSL text
};
extern const EmbeddedShader kEmbeddedShaders[];
extern const std::size_t kEmbeddedShaderCount;
}  // namespace detail

// The embedded source of shaders/NAME; throws vb::Error naming the embedded files when NAME is unknown.
std::string_view shader_source(std::string_view name);
std::vector<std::string> shader_names();

// A linked program; compile and link errors throw with the driver's log and the file name.
class Program {
 public:
  Program(std::string_view vertex, std::string_view fragment);
  ~Program();
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  void use() const;
  int uniform(const char* name) const;  // location; −1 when the driver optimised it away
  unsigned id() const { return id_; }

 private:
  unsigned id_ = 0;
};

}  // namespace vb::render
