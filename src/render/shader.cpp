#include "render/shader.hpp"

#include "core/error.hpp"
#include "render/gl.hpp"

namespace vb::render {
namespace {

std::string info_log(GLuint obj, bool program) {
  GLint n = 0;
  program ? glGetProgramiv(obj, GL_INFO_LOG_LENGTH, &n) : glGetShaderiv(obj, GL_INFO_LOG_LENGTH, &n);
  std::string log(n > 0 ? n : 0, '\0');
  if (n > 0)
    program ? glGetProgramInfoLog(obj, n, nullptr, log.data())
            : glGetShaderInfoLog(obj, n, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

GLuint compile(GLenum type, std::string_view name) {
  const std::string_view src = shader_source(name);
  const GLuint s = glCreateShader(type);
  const char* text = src.data();
  const GLint len = static_cast<GLint>(src.size());
  glShaderSource(s, 1, &text, &len);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = info_log(s, false);
    glDeleteShader(s);
    throw Error("shaders/" + std::string(name) + " does not compile: " + log);
  }
  return s;
}

}  // namespace

std::string_view shader_source(std::string_view name) {
  for (std::size_t i = 0; i < detail::kEmbeddedShaderCount; ++i)
    if (name == detail::kEmbeddedShaders[i].name) return detail::kEmbeddedShaders[i].source;
  std::string known;
  for (const auto& n : shader_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error("no embedded shader named " + std::string(name) + " (embedded: " + known +
              "); add it to shaders/ and rebuild");
}

std::vector<std::string> shader_names() {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < detail::kEmbeddedShaderCount; ++i)
    out.emplace_back(detail::kEmbeddedShaders[i].name);
  return out;
}

Program::Program(std::string_view vertex, std::string_view fragment) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragment);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = info_log(id_, true);
    glDeleteProgram(id_);
    throw Error("shaders/" + std::string(vertex) + " + " + std::string(fragment) + " do not link: " + log);
  }
}

Program::~Program() {
  if (id_) glDeleteProgram(id_);
}

void Program::use() const {
  glUseProgram(id_);
}

int Program::uniform(const char* name) const {
  return glGetUniformLocation(id_, name);
}

}  // namespace vb::render
