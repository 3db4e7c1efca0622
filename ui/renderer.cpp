#include "ui/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Geometry>

namespace sinew::ui {
namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform float u_point;
out vec3 v_normal;
out vec4 v_color;
void main() {
  gl_Position = u_mvp * vec4(a_position, 1.0);
  v_normal = mat3(u_model) * a_normal;
  v_color = a_color;
  gl_PointSize = u_point;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec4 v_color;
uniform int u_lit;
out vec4 frag;
void main() {
  if (u_lit == 2) {  // round points
    vec2 d = gl_PointCoord - vec2(0.5);
    if (dot(d, d) > 0.25) discard;
  }
  if (u_lit == 1) {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    float key = max(dot(n, normalize(vec3(0.4, 1.0, 0.6))), 0.0);
    float fill = max(dot(n, normalize(vec3(-0.6, 0.3, -0.5))), 0.0);
    frag = vec4(v_color.rgb * (0.32 + 0.58 * key + 0.18 * fill), v_color.a);
  } else {
    frag = v_color;
  }
}
)";

unsigned compile(unsigned kind, const char* src) {
  const unsigned s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  int ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    std::fprintf(stderr, "sinew: viewport shader failed to compile: %s\n", log);
    return 0;
  }
  return s;
}

Vertex make_vertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Color& c) {
  return Vertex{{float(p.x()), float(p.y()), float(p.z())}, {float(n.x()), float(n.y()), float(n.z())}, {c[0], c[1], c[2], c[3]}};
}

}  // namespace

void DrawList::triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Color& color) {
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  triangles.push_back(make_vertex(a, n, color));
  triangles.push_back(make_vertex(b, n, color));
  triangles.push_back(make_vertex(c, n, color));
}

void DrawList::line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Color& color) {
  lines.push_back(make_vertex(a, Eigen::Vector3d::UnitY(), color));
  lines.push_back(make_vertex(b, Eigen::Vector3d::UnitY(), color));
}

void DrawList::point(const Eigen::Vector3d& p, const Color& color) {
  points.push_back(make_vertex(p, Eigen::Vector3d::UnitY(), color));
}

void DrawList::marker(const Eigen::Vector3d& p, const Color& color) {
  markers.push_back(make_vertex(p, Eigen::Vector3d::UnitY(), color));
}

void DrawList::tube(const std::vector<Eigen::Vector3d>& poly, double radius, const std::vector<Color>& colors) {
  constexpr int kSides = 8;
  for (size_t i = 0; i + 1 < poly.size(); ++i) {
    const Eigen::Vector3d a = poly[i], b = poly[i + 1], d = b - a;
    if (d.norm() < 1e-12) continue;
    const Eigen::Vector3d t = d.normalized();
    const Eigen::Vector3d helper = std::abs(t.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d u = t.cross(helper).normalized(), v = t.cross(u);
    const Color& c = colors.empty() ? Color{1, 1, 1, 1} : colors[std::min(i, colors.size() - 1)];
    for (int k = 0; k < kSides; ++k) {
      const double a0 = 2 * M_PI * k / kSides, a1 = 2 * M_PI * (k + 1) / kSides;
      const Eigen::Vector3d n0 = std::cos(a0) * u + std::sin(a0) * v, n1 = std::cos(a1) * u + std::sin(a1) * v;
      const Eigen::Vector3d p00 = a + radius * n0, p01 = a + radius * n1, p10 = b + radius * n0, p11 = b + radius * n1;
      triangles.push_back(make_vertex(p00, n0, c));
      triangles.push_back(make_vertex(p10, n0, c));
      triangles.push_back(make_vertex(p11, n1, c));
      triangles.push_back(make_vertex(p00, n0, c));
      triangles.push_back(make_vertex(p11, n1, c));
      triangles.push_back(make_vertex(p01, n1, c));
    }
    sphere(b, radius, c);  // joints
  }
  if (!poly.empty()) sphere(poly.front(), radius, colors.empty() ? Color{1, 1, 1, 1} : colors.front());
}

void DrawList::sphere(const Eigen::Vector3d& centre, double radius, const Color& color) {
  constexpr int kRings = 6, kSegments = 10;
  auto at = [&](int r, int s) {
    const double th = M_PI * r / kRings, ph = 2 * M_PI * s / kSegments;
    return Eigen::Vector3d(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
  };
  for (int r = 0; r < kRings; ++r)
    for (int s = 0; s < kSegments; ++s) {
      const Eigen::Vector3d n00 = at(r, s), n01 = at(r, s + 1), n10 = at(r + 1, s), n11 = at(r + 1, s + 1);
      triangles.push_back(make_vertex(centre + radius * n00, n00, color));
      triangles.push_back(make_vertex(centre + radius * n10, n10, color));
      triangles.push_back(make_vertex(centre + radius * n11, n11, color));
      triangles.push_back(make_vertex(centre + radius * n00, n00, color));
      triangles.push_back(make_vertex(centre + radius * n11, n11, color));
      triangles.push_back(make_vertex(centre + radius * n01, n01, color));
    }
}

Renderer::~Renderer() {
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (program_) glDeleteProgram(program_);
}

bool Renderer::init() {
  const unsigned vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  if (!vs || !fs) return false;
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  int ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::fprintf(stderr, "sinew: viewport shaders failed to link\n");
    return false;
  }
  u_mvp_ = glGetUniformLocation(program_, "u_mvp");
  u_model_ = glGetUniformLocation(program_, "u_model");
  u_lit_ = glGetUniformLocation(program_, "u_lit");
  u_point_ = glGetUniformLocation(program_, "u_point");
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, color)));
  glBindVertexArray(0);
  return true;
}

void Renderer::upload_and_draw(const std::vector<Vertex>& v, unsigned mode) {
  if (v.empty()) return;
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(), GL_STREAM_DRAW);
  glDrawArrays(mode, 0, static_cast<GLsizei>(v.size()));
}

void Renderer::draw(const DrawList& list, const Eigen::Matrix4d& view_projection, const Eigen::Matrix4d& model) {
  if (!program_) return;
  const Eigen::Matrix4f mvp = (view_projection * model).cast<float>(), m = model.cast<float>();
  glUseProgram(program_);
  glUniformMatrix4fv(u_mvp_, 1, GL_FALSE, mvp.data());
  glUniformMatrix4fv(u_model_, 1, GL_FALSE, m.data());
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glUniform1f(u_point_, list.point_size);
  glUniform1i(u_lit_, 1);
  upload_and_draw(list.triangles, GL_TRIANGLES);
  glUniform1i(u_lit_, 0);
  upload_and_draw(list.lines, GL_LINES);
  glUniform1i(u_lit_, 2);
  glUniform1f(u_point_, list.marker_size);
  upload_and_draw(list.markers, GL_POINTS);
  glUniform1f(u_point_, list.point_size);
  // points draw over the body so handles stay visible
  glDisable(GL_DEPTH_TEST);
  glUniform1i(u_lit_, 2);
  upload_and_draw(list.points, GL_POINTS);
  glBindVertexArray(0);
  glUseProgram(0);
}

Color diverging(double t) {
  t = std::clamp(t, -1.0, 1.0);
  if (t < 0) return {float(1 + t * 0.8), float(1 + t * 0.6), 1.0f, 1.0f};
  return {1.0f, float(1 - t * 0.7), float(1 - t * 0.8), 1.0f};
}

Color sequential(double t) {
  t = std::clamp(t, 0.0, 1.0);
  // dark purple -> teal -> yellow
  const float r = float(0.27 + t * (0.99 - 0.27) * t), g = float(0.0 + 0.9 * t), b = float(0.33 + 0.35 * std::sin(M_PI * t) - 0.2 * t);
  return {r, g, b, 1.0f};
}

}  // namespace sinew::ui
