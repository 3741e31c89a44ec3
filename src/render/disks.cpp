#include "render/disks.hpp"

#include <cmath>
#include <cstring>

#include "render/gl.hpp"
#include "render/gl_view.hpp"
#include "render/shader.hpp"

namespace vb::render {
namespace {

struct Instance {
  float x, z, r;
  unsigned char rgba[4];
  // The mark's direction (cos θ, sin θ), (0, 0) for none. Taken here in double: θ grows without bound as a
  // disk turns, and a float sine of hundreds of radians is off by more than the line's width.
  float mark_x, mark_z;
};
static_assert(sizeof(Instance) == 24);

unsigned char to_byte(float c) {
  return static_cast<unsigned char>(std::lround(std::fmin(1.f, std::fmax(0.f, c)) * 255));
}

}  // namespace

DiskLayer::DiskLayer() : program_(std::make_unique<Program>("disk.vert", "disk.frag")) {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Instance), nullptr);
  glVertexAttribDivisor(0, 1);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Instance),
                        reinterpret_cast<const void*>(offsetof(Instance, rgba)));
  glVertexAttribDivisor(1, 1);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Instance),
                        reinterpret_cast<const void*>(offsetof(Instance, mark_x)));
  glVertexAttribDivisor(2, 1);
  glBindVertexArray(0);
}

DiskLayer::~DiskLayer() {
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
}

void DiskLayer::draw(const View& view, std::span<const Disk> disks, const DiskStyle& style, int fb_w,
                     int fb_h) {
  if (disks.empty()) return;
  staging_.resize(disks.size() * sizeof(Instance));
  auto* inst = reinterpret_cast<Instance*>(staging_.data());
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const Disk& d = disks[i];
    const float mx = d.mark ? static_cast<float>(std::cos(d.theta)) : 0.f;
    const float mz = d.mark ? static_cast<float>(std::sin(d.theta)) : 0.f;
    inst[i] = {d.x, d.z, d.r, {to_byte(d.fill.r), to_byte(d.fill.g), to_byte(d.fill.b), to_byte(d.fill.a)},
               mx,  mz};
  }
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  if (disks.size() > capacity_) {
    capacity_ = disks.size() * 2;
    glBufferData(GL_ARRAY_BUFFER, capacity_ * sizeof(Instance), nullptr, GL_STREAM_DRAW);
  }
  glBufferSubData(GL_ARRAY_BUFFER, 0, staging_.size(), staging_.data());

  program_->use();
  const auto m = detail::world_to_ndc(view, fb_w, fb_h);
  glUniform4f(program_->uniform("u_world_to_ndc"), m[0], m[1], m[2], m[3]);
  glUniform2f(program_->uniform("u_px_per_m"), view.px_per_m_x(), view.px_per_m_z());
  glUniform2f(program_->uniform("u_ndc_per_px"), 2.0f / fb_w, 2.0f / fb_h);
  glUniform1f(program_->uniform("u_pad_px"), 1.5f);
  glUniform4f(program_->uniform("u_edge_colour"), style.edge.r, style.edge.g, style.edge.b, style.edge.a);
  glUniform1f(program_->uniform("u_edge_px"), style.edge_px);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  detail::scissor_to(view, fb_h);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(disks.size()));
  glDisable(GL_SCISSOR_TEST);
  glBindVertexArray(0);
}

}  // namespace vb::render
