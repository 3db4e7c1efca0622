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

void DrawList::tube(const std::vector<Eigen::Vector3d>& input, double radius, const std::vector<Color>& colors, bool caps) {
  constexpr int kSides = 8;
  // Keep only the points the picture needs (Douglas-Peucker, a tenth of the radius): a
  // target path sampled every time step is mostly straight, and a software rasterizer
  // pays for every vertex. A colour change always keeps its point.
  std::vector<char> keep(input.size(), 0);
  if (!input.empty()) keep.front() = keep.back() = 1;
  for (size_t i = 1; i + 1 < input.size() && colors.size() > 1; ++i)
    if (colors[std::min(i, colors.size() - 1)] != colors[std::min(i - 1, colors.size() - 1)]) keep[i] = 1;
  {
    const double tol = 0.1 * radius;
    std::vector<std::pair<size_t, size_t>> stack;
    size_t prev = 0;
    for (size_t i = 1; i < input.size(); ++i)
      if (keep[i]) stack.emplace_back(prev, i), prev = i;
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      const Eigen::Vector3d d = input[b] - input[a];
      const double len2 = d.squaredNorm();
      double worst = tol;
      size_t at = 0;
      for (size_t i = a + 1; i < b; ++i) {
        const Eigen::Vector3d r = input[i] - input[a];
        const double s = len2 > 0 ? std::clamp(r.dot(d) / len2, 0.0, 1.0) : 0.0;
        const double dist = (r - s * d).norm();
        if (dist > worst) worst = dist, at = i;
      }
      if (at) {
        keep[at] = 1;
        stack.emplace_back(a, at);
        stack.emplace_back(at, b);
      }
    }
  }
  // ... and drop repeated points (a zero-length segment has no direction)
  std::vector<Eigen::Vector3d> poly;
  std::vector<size_t> segment_of;  // the input segment each kept segment starts
  for (size_t i = 0; i < input.size(); ++i)
    if (keep[i] && (poly.empty() || (input[i] - poly.back()).norm() > 1e-9 * std::max(1.0, radius))) {
      poly.push_back(input[i]);
      segment_of.push_back(i);
    }
  if (poly.size() < 2) {
    if (caps && !poly.empty()) sphere(poly.front(), radius, colors.empty() ? Color{1, 1, 1, 1} : colors.front());
    return;
  }
  const size_t n = poly.size();
  const auto color_of = [&](size_t segment) {
    return colors.empty() ? Color{1, 1, 1, 1} : colors[std::min(segment_of[segment], colors.size() - 1)];
  };
  // one ring of vertices per point, in the plane halving the turn there (a mitre), so
  // consecutive segments share a ring and the tube has no gaps at its joints; the ring's
  // frame is carried along by parallel transport so the tube does not twist
  std::vector<Eigen::Vector3d> dir(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) dir[i] = (poly[i + 1] - poly[i]).normalized();
  Eigen::Vector3d u = dir[0].cross(std::abs(dir[0].y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX()).normalized();
  std::vector<std::array<Eigen::Vector3d, kSides>> ring(n), normal(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d t_in = dir[i == 0 ? 0 : i - 1], t_out = dir[std::min(i, n - 2)];
    Eigen::Vector3d t = t_in + t_out;
    if (t.norm() < 1e-6) t = t_out;  // a full reversal: no mitre plane, use the outgoing one
    t.normalize();
    u = (u - u.dot(t) * t);
    if (u.norm() < 1e-9) u = t.cross(std::abs(t.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX());
    u.normalize();
    const Eigen::Vector3d v = t.cross(u);
    // the mitre plane cuts the tube obliquely: stretch the ring along the turn (at most 2x)
    const double c = std::max(0.5, t.dot(t_out));
    const Eigen::Vector3d bend = (t_out - t_in).norm() > 1e-9 ? Eigen::Vector3d((t_out - t_in).normalized()) : Eigen::Vector3d::Zero();
    for (int k = 0; k < kSides; ++k) {
      const double a = 2 * M_PI * k / kSides;
      const Eigen::Vector3d d = std::cos(a) * u + std::sin(a) * v;
      Eigen::Vector3d offset = radius * d;
      offset += (1 / c - 1) * offset.dot(bend) * bend;
      ring[i][k] = poly[i] + offset;
      normal[i][k] = d;
    }
  }
  triangles.reserve(triangles.size() + (n - 1) * kSides * 6);
  for (size_t i = 0; i + 1 < n; ++i) {
    const Color c = color_of(i);
    for (int k = 0; k < kSides; ++k) {
      const int k1 = (k + 1) % kSides;
      triangles.push_back(make_vertex(ring[i][k], normal[i][k], c));
      triangles.push_back(make_vertex(ring[i + 1][k], normal[i + 1][k], c));
      triangles.push_back(make_vertex(ring[i + 1][k1], normal[i + 1][k1], c));
      triangles.push_back(make_vertex(ring[i][k], normal[i][k], c));
      triangles.push_back(make_vertex(ring[i + 1][k1], normal[i + 1][k1], c));
      triangles.push_back(make_vertex(ring[i][k1], normal[i][k1], c));
    }
  }
  if (caps) {
    sphere(poly.front(), radius, color_of(0));
    sphere(poly.back(), radius, color_of(n - 2));
  }
}

void DrawList::sphere(const Eigen::Vector3d& centre, double radius, const Color& color) {
  constexpr int kRings = 5, kSegments = 8;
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

void Renderer::draw(const DrawList& list, const Eigen::Matrix4d& view_projection, const Eigen::Matrix4d& model) {
  if (!program_) return;
  // one upload a frame: the four kinds of geometry go into one buffer, drawn by range
  // (re-specifying a buffer between draws costs a software rasterizer a flush each)
  const std::vector<Vertex>* parts[] = {&list.triangles, &list.lines, &list.markers, &list.points};
  size_t first[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 4; ++i) first[i + 1] = first[i] + parts[i]->size();
  staging_.resize(first[4]);
  for (int i = 0; i < 4; ++i) std::copy(parts[i]->begin(), parts[i]->end(), staging_.begin() + static_cast<std::ptrdiff_t>(first[i]));
  const Eigen::Matrix4f mvp = (view_projection * model).cast<float>(), m = model.cast<float>();
  glUseProgram(program_);
  glUniformMatrix4fv(u_mvp_, 1, GL_FALSE, mvp.data());
  glUniformMatrix4fv(u_model_, 1, GL_FALSE, m.data());
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(staging_.size() * sizeof(Vertex)), staging_.data(), GL_STREAM_DRAW);
  const auto draw_range = [&](int part, unsigned mode) {
    if (first[part + 1] > first[part])
      glDrawArrays(mode, static_cast<GLint>(first[part]), static_cast<GLsizei>(first[part + 1] - first[part]));
  };
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glUniform1f(u_point_, list.point_size);
  glUniform1i(u_lit_, 1);
  draw_range(0, GL_TRIANGLES);
  glUniform1i(u_lit_, 0);
  draw_range(1, GL_LINES);
  glUniform1i(u_lit_, 2);
  glUniform1f(u_point_, list.marker_size);
  draw_range(2, GL_POINTS);
  glUniform1f(u_point_, list.point_size);
  // points draw over the body so handles stay visible
  glDisable(GL_DEPTH_TEST);
  glUniform1i(u_lit_, 2);
  draw_range(3, GL_POINTS);
  glBindVertexArray(0);
  glUseProgram(0);
}

double contrast_ratio(const Color& a, const Color& b) {
  const auto luminance = [](const Color& c) {
    const auto lin = [](float v) { return v <= 0.04045f ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
    return 0.2126 * lin(c[0]) + 0.7152 * lin(c[1]) + 0.0722 * lin(c[2]);
  };
  const double la = luminance(a), lb = luminance(b);
  return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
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
