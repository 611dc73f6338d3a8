#include "hs/viz/renderer.hpp"

#include "hs/viz/gl.hpp"
#include "hs/viz/palette.hpp"

#include <stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace hs::viz {

namespace {

using Mat4f = Eigen::Matrix4f;
using V3f = Eigen::Vector3f;
using V4f = Eigen::Vector4f;

V4f v4(const Colour& c) { return {c.r, c.g, c.b, c.a}; }

const char* kLitVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal;
out vec3 v_normal;
out vec3 v_world;
void main() {
  v_normal = u_normal * a_normal;
  v_world = (u_model * vec4(a_pos, 1.0)).xyz;
  gl_Position = u_mvp * vec4(a_pos, 1.0);
})";

const char* kLitFs = R"(#version 330 core
in vec3 v_normal;
in vec3 v_world;
uniform vec4 u_color;
uniform vec3 u_eye;
out vec4 frag;
void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;  // two-sided
  vec3 key = normalize(vec3(0.45, -0.35, 0.82));
  vec3 fill = normalize(vec3(-0.6, 0.55, 0.35));
  float diffuse = 0.62 * max(dot(n, key), 0.0) + 0.22 * max(dot(n, fill), 0.0);
  float spec = 0.22 * pow(max(dot(n, normalize(key + v)), 0.0), 28.0);
  float rim = 0.10 * pow(1.0 - max(dot(n, v), 0.0), 3.0);
  frag = vec4(u_color.rgb * (0.30 + diffuse) + vec3(spec + rim), u_color.a);
})";

const char* kPointVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform float u_size;
uniform int u_mode;
out vec3 v_color;
vec3 ramp(float t) {
  t = clamp(t, 0.0, 1.0);
  return clamp(vec3(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)), 0.0, 1.0);
}
void main() {
  vec4 world = u_model * vec4(a_pos, 1.0);
  gl_Position = u_mvp * vec4(a_pos, 1.0);
  gl_PointSize = u_size;
  if (u_mode == 0) v_color = ramp(world.z / 1.9);
  else if (u_mode == 1) v_color = ramp(1.0 - a_pos.z / 4.0);
  else v_color = vec3(0.92);
})";

const char* kPointFs = R"(#version 330 core
in vec3 v_color;
out vec4 frag;
void main() { frag = vec4(v_color, 1.0); })";

const char* kFlatVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_color;
uniform mat4 u_mvp;
uniform float u_size;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = u_mvp * vec4(a_pos, 1.0);
  gl_PointSize = u_size;
})";

const char* kFlatFs = R"(#version 330 core
in vec4 v_color;
out vec4 frag;
void main() { frag = v_color; })";

const char* kOverlayVs = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;
uniform vec2 u_screen;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = vec4(2.0 * a_pos.x / u_screen.x - 1.0, 1.0 - 2.0 * a_pos.y / u_screen.y, 0.0, 1.0);
})";

struct Vertex {
  float p[3];
  float n[3];
};
struct ColorVertex {
  float p[3];
  float c[4];
};
struct OverlayVertex {
  float p[2];
  float c[4];
};

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;
};

Mat4f to_mat4(const Iso3& t) { return t.matrix().cast<float>(); }

Mat4f scaled(const Iso3& t, const Vec3& s) {
  Mat4f m = to_mat4(t);
  m.block<3, 1>(0, 0) *= static_cast<float>(s.x());
  m.block<3, 1>(0, 1) *= static_cast<float>(s.y());
  m.block<3, 1>(0, 2) *= static_cast<float>(s.z());
  return m;
}

// A frame whose z axis runs from a to b (for cylinders, cones, arrows).
Iso3 along(const Vec3& a, const Vec3& b) {
  Iso3 t = Iso3::Identity();
  const Vec3 d = b - a;
  const double len = d.norm();
  const Vec3 z = len > 1e-12 ? Vec3(d / len) : Vec3::UnitZ();
  t.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), z).toRotationMatrix();
  t.translation() = a;
  return t;
}

void add_quad(std::vector<Vertex>& v, std::vector<std::uint32_t>& idx, const V3f& a, const V3f& b, const V3f& c,
              const V3f& d, const V3f& n) {
  const auto base = static_cast<std::uint32_t>(v.size());
  for (const V3f& p : {a, b, c, d}) v.push_back({{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}});
  for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) idx.push_back(base + k);
}

}  // namespace

struct Renderer::Impl {
  Gl gl;
  const RobotModel* model = nullptr;
  int gaze_link = -1;
  GLuint lit = 0, points = 0, flat = 0, overlay = 0;
  GpuMesh sphere, cylinder, cone, cube;
  std::map<const MeshData*, GpuMesh> meshes;
  GLuint cloud_vao = 0, cloud_vbo = 0;
  GLsizei cloud_count = 0;
  const PointCloud* cloud_uploaded = nullptr;
  CloudPtr cloud_keep;
  GLuint line_vao = 0, line_vbo = 0, overlay_vao = 0, overlay_vbo = 0;
  GLuint fbo = 0, fbo_color = 0, fbo_depth = 0, resolve = 0, resolve_color = 0;
  int fbo_w = 0, fbo_h = 0, fbo_samples = 0;

  // per frame
  Mat4f view_proj;
  Vec3 eye;
  int width = 1, height = 1;
  RenderStats* stats = nullptr;
  std::vector<ColorVertex> lines;
  std::vector<ColorVertex> dots;  // per-vertex coloured points (the reach map)
  std::vector<OverlayVertex> overlay_tris;

  GLuint compile(const char* vs, const char* fs, const char* name) {
    const auto stage = [&](GLenum type, const char* src) {
      const GLuint s = gl.CreateShader(type);
      gl.ShaderSource(s, 1, &src, nullptr);
      gl.CompileShader(s);
      GLint ok = 0;
      gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
      if (!ok) {
        char log[2048];
        gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("shader '") + name + "' does not compile: " + log);
      }
      return s;
    };
    const GLuint v = stage(GL_VERTEX_SHADER, vs), f = stage(GL_FRAGMENT_SHADER, fs);
    const GLuint p = gl.CreateProgram();
    gl.AttachShader(p, v);
    gl.AttachShader(p, f);
    gl.LinkProgram(p);
    gl.DeleteShader(v);
    gl.DeleteShader(f);
    GLint ok = 0;
    gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048];
      gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("shader '") + name + "' does not link: " + log);
    }
    return p;
  }

  GpuMesh upload(const std::vector<Vertex>& v, const std::vector<std::uint32_t>& idx) {
    GpuMesh m;
    gl.GenVertexArrays(1, &m.vao);
    gl.BindVertexArray(m.vao);
    gl.GenBuffers(1, &m.vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, m.vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(), GL_STATIC_DRAW);
    gl.GenBuffers(1, &m.ibo);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * 4), idx.data(), GL_STATIC_DRAW);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(3 * sizeof(float)));
    gl.EnableVertexAttribArray(1);
    gl.BindVertexArray(0);
    m.count = static_cast<GLsizei>(idx.size());
    return m;
  }

  void make_unit_shapes() {
    {  // sphere, radius 1
      std::vector<Vertex> v;
      std::vector<std::uint32_t> idx;
      const int rings = 16, segs = 28;
      for (int i = 0; i <= rings; ++i) {
        const double lat = kPi * (static_cast<double>(i) / rings - 0.5);
        for (int j = 0; j <= segs; ++j) {
          const double lon = 2 * kPi * j / segs;
          const float x = static_cast<float>(std::cos(lat) * std::cos(lon)), y = static_cast<float>(std::cos(lat) * std::sin(lon)),
                      z = static_cast<float>(std::sin(lat));
          v.push_back({{x, y, z}, {x, y, z}});
        }
      }
      for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segs; ++j) {
          const std::uint32_t a = static_cast<std::uint32_t>(i * (segs + 1) + j), b = a + 1,
                              c = a + static_cast<std::uint32_t>(segs + 1), d = c + 1;
          for (std::uint32_t k : {a, c, b, b, c, d}) idx.push_back(k);
        }
      sphere = upload(v, idx);
    }
    {  // cylinder, radius 1, z in [-0.5, 0.5], capped
      std::vector<Vertex> v;
      std::vector<std::uint32_t> idx;
      const int segs = 28;
      for (int j = 0; j < segs; ++j) {
        const double a0 = 2 * kPi * j / segs, a1 = 2 * kPi * (j + 1) / segs;
        const V3f p0(static_cast<float>(std::cos(a0)), static_cast<float>(std::sin(a0)), 0),
            p1(static_cast<float>(std::cos(a1)), static_cast<float>(std::sin(a1)), 0);
        const V3f h(0, 0, 0.5f);
        const auto base = static_cast<std::uint32_t>(v.size());
        const V3f corners[4] = {p0 - h, p1 - h, p1 + h, p0 + h};
        const V3f normals[4] = {p0, p1, p1, p0};
        for (int k = 0; k < 4; ++k)
          v.push_back({{corners[k].x(), corners[k].y(), corners[k].z()}, {normals[k].x(), normals[k].y(), normals[k].z()}});
        for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) idx.push_back(base + k);
        for (float s : {-1.0f, 1.0f}) {
          const auto b2 = static_cast<std::uint32_t>(v.size());
          const V3f c(0, 0, 0.5f * s);
          for (const V3f& p : {c, V3f(p0 + c), V3f(p1 + c)}) v.push_back({{p.x(), p.y(), p.z()}, {0, 0, s}});
          idx.insert(idx.end(), {b2, b2 + 1, b2 + 2});
        }
      }
      cylinder = upload(v, idx);
    }
    {  // cone, radius 1 at z = 0, tip at z = 1
      std::vector<Vertex> v;
      std::vector<std::uint32_t> idx;
      const int segs = 24;
      for (int j = 0; j < segs; ++j) {
        const double a0 = 2 * kPi * j / segs, a1 = 2 * kPi * (j + 1) / segs;
        const V3f p0(static_cast<float>(std::cos(a0)), static_cast<float>(std::sin(a0)), 0),
            p1(static_cast<float>(std::cos(a1)), static_cast<float>(std::sin(a1)), 0);
        const V3f tip(0, 0, 1);
        const V3f n0 = V3f(p0.x(), p0.y(), 1).normalized(), n1 = V3f(p1.x(), p1.y(), 1).normalized();
        const auto base = static_cast<std::uint32_t>(v.size());
        v.push_back({{p0.x(), p0.y(), 0}, {n0.x(), n0.y(), n0.z()}});
        v.push_back({{p1.x(), p1.y(), 0}, {n1.x(), n1.y(), n1.z()}});
        const V3f nt = (n0 + n1).normalized();
        v.push_back({{tip.x(), tip.y(), tip.z()}, {nt.x(), nt.y(), nt.z()}});
        idx.insert(idx.end(), {base, base + 1, base + 2});
        const auto b2 = static_cast<std::uint32_t>(v.size());
        for (const V3f& p : {V3f(0, 0, 0), p1, p0}) v.push_back({{p.x(), p.y(), p.z()}, {0, 0, -1}});
        idx.insert(idx.end(), {b2, b2 + 1, b2 + 2});
      }
      cone = upload(v, idx);
    }
    {  // cube, [-0.5, 0.5]^3
      std::vector<Vertex> v;
      std::vector<std::uint32_t> idx;
      for (int axis = 0; axis < 3; ++axis)
        for (float s : {-1.0f, 1.0f}) {
          V3f n = V3f::Zero();
          n[axis] = s;
          const V3f u = V3f::Unit((axis + 1) % 3) * 0.5f, w = V3f::Unit((axis + 2) % 3) * 0.5f, c = n * 0.5f;
          if (s > 0) add_quad(v, idx, c - u - w, c + u - w, c + u + w, c - u + w, n);
          else add_quad(v, idx, c - u - w, c - u + w, c + u + w, c + u - w, n);
        }
      cube = upload(v, idx);
    }
  }

  const GpuMesh& mesh_of(const MeshData& m) {
    auto it = meshes.find(&m);
    if (it != meshes.end()) return it->second;
    std::vector<Vertex> v(m.vertices.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      v[i] = {{m.vertices[i].x(), m.vertices[i].y(), m.vertices[i].z()}, {m.normals[i].x(), m.normals[i].y(), m.normals[i].z()}};
    }
    return meshes.emplace(&m, upload(v, m.indices)).first->second;
  }

  GLint u_mvp = -1, u_model = -1, u_normal = -1, u_color = -1;  // of the lit program

  void draw(const GpuMesh& mesh, const Mat4f& model, const V4f& color) {
    const Mat4f mvp = view_proj * model;
    const Eigen::Matrix3f normal = model.block<3, 3>(0, 0).inverse().transpose();
    gl.UniformMatrix4fv(u_mvp, 1, GL_FALSE, mvp.data());
    gl.UniformMatrix4fv(u_model, 1, GL_FALSE, model.data());
    gl.UniformMatrix3fv(u_normal, 1, GL_FALSE, normal.data());
    gl.Uniform4fv(u_color, 1, color.data());
    gl.BindVertexArray(mesh.vao);
    gl.DrawElements(GL_TRIANGLES, mesh.count, GL_UNSIGNED_INT, nullptr);
    ++stats->draw_calls;
    stats->triangles += mesh.count / 3;
  }

  void sphere_at(const Vec3& c, double r, const V4f& color) {
    draw(sphere, scaled(make_pose(c), Vec3::Constant(r)), color);
  }
  void rod(const Vec3& a, const Vec3& b, double r, const V4f& color) {
    const double len = (b - a).norm();
    if (len < 1e-9) return;
    Iso3 t = along(a, b);
    t.translation() = 0.5 * (a + b);
    draw(cylinder, scaled(t, Vec3(r, r, len)), color);
  }
  void capsule(const Vec3& a, const Vec3& b, double r, const V4f& color) {
    rod(a, b, r, color);
    sphere_at(a, r, color);
    sphere_at(b, r, color);
  }
  void arrow(const Vec3& from, const Vec3& vec, double r, const V4f& color) {
    const double len = vec.norm();
    if (len < 1e-4) return;
    const double head = std::min(0.35 * len, 5.0 * r);
    const Vec3 dir = vec / len;
    const Vec3 shaft_end = from + dir * (len - head);
    rod(from, shaft_end, r, color);
    draw(cone, scaled(along(shaft_end, from + vec), Vec3(2.4 * r, 2.4 * r, head)), color);
  }
  void polyline(const std::vector<Vec3>& pts, double r, const V4f& color) {
    for (std::size_t i = 1; i < pts.size(); ++i) rod(pts[i - 1], pts[i], r, color);
  }

  void line(const Vec3& a, const Vec3& b, const V4f& c) {
    lines.push_back({{static_cast<float>(a.x()), static_cast<float>(a.y()), static_cast<float>(a.z())}, {c[0], c[1], c[2], c[3]}});
    lines.push_back({{static_cast<float>(b.x()), static_cast<float>(b.y()), static_cast<float>(b.z())}, {c[0], c[1], c[2], c[3]}});
  }

  // Screen position of a world point; false when behind the camera.
  bool project(const Vec3& p, Eigen::Vector2f& px) const {
    const Eigen::Vector4f c = view_proj * Eigen::Vector4f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                          static_cast<float>(p.z()), 1.0f);
    if (c.w() <= 1e-4f) return false;
    px = Eigen::Vector2f((c.x() / c.w() * 0.5f + 0.5f) * static_cast<float>(width),
                         (0.5f - c.y() / c.w() * 0.5f) * static_cast<float>(height));
    return true;
  }

  void text(float x, float y, const std::string& s, const V4f& color, float scale, bool box) {
    static char buffer[60000];
    std::string copy = s;
    const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer, sizeof buffer);
    const float w = static_cast<float>(stb_easy_font_width(copy.data())) * scale;
    const float h = static_cast<float>(stb_easy_font_height(copy.data())) * scale;
    const auto push = [&](float px, float py, const V4f& c) { overlay_tris.push_back({{px, py}, {c[0], c[1], c[2], c[3]}}); };
    if (box) {
      const V4f bg(0.0f, 0.0f, 0.0f, 0.55f);
      const float x0 = x - 3, y0 = y - 2, x1 = x + w + 3, y1 = y + h + 1;
      const float xs[6] = {x0, x1, x1, x0, x1, x0}, ys[6] = {y0, y0, y1, y0, y1, y1};
      for (int k = 0; k < 6; ++k) push(xs[k], ys[k], bg);
    }
    const float* q = reinterpret_cast<const float*>(buffer);
    for (int i = 0; i < quads; ++i) {
      const float* v = q + i * 16;  // 4 vertices of x, y, z, rgba(4 bytes)
      const auto corner = [&](int k) { return std::pair{x + v[k * 4] * scale, y + v[k * 4 + 1] * scale}; };
      for (int k : {0, 1, 2, 0, 2, 3}) {
        const auto [px, py] = corner(k);
        push(px, py, color);
      }
    }
  }

  void label(const Vec3& at, const std::string& s, const V4f& color) {
    Eigen::Vector2f px;
    if (!project(at, px)) return;
    text(px.x() + 8, px.y() - 8, s, color, 1.6f, true);
  }

  void ensure_fbo(int w, int h, int samples) {
    if (fbo && w == fbo_w && h == fbo_h && samples == fbo_samples) return;
    if (fbo) {
      gl.DeleteFramebuffers(1, &fbo);
      gl.DeleteRenderbuffers(1, &fbo_color);
      gl.DeleteRenderbuffers(1, &fbo_depth);
      gl.DeleteFramebuffers(1, &resolve);
      gl.DeleteRenderbuffers(1, &resolve_color);
    }
    gl.GenFramebuffers(1, &fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.GenRenderbuffers(1, &fbo_color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, fbo_color);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fbo_color);
    gl.GenRenderbuffers(1, &fbo_depth);
    gl.BindRenderbuffer(GL_RENDERBUFFER, fbo_depth);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, fbo_depth);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("off-screen framebuffer incomplete");
    gl.GenFramebuffers(1, &resolve);
    gl.BindFramebuffer(GL_FRAMEBUFFER, resolve);
    gl.GenRenderbuffers(1, &resolve_color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, resolve_color);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("resolve framebuffer incomplete");
    fbo_w = w;
    fbo_h = h;
    fbo_samples = samples;
  }

  void upload_cloud(const CloudPtr& cloud) {
    if (cloud.get() == cloud_uploaded) return;
    cloud_keep = cloud;
    cloud_uploaded = cloud.get();
    std::vector<float> data;
    if (cloud) {
      data.reserve(cloud->points.size() * 3);
      for (const auto& p : cloud->points) {
        if (!std::isfinite(p.z())) continue;
        data.insert(data.end(), {p.x(), p.y(), p.z()});
      }
    }
    gl.BindBuffer(GL_ARRAY_BUFFER, cloud_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
    cloud_count = static_cast<GLsizei>(data.size() / 3);
  }
};

Renderer::Renderer(const RobotModel& model, const FrameNames& frames, GetProcAddress get_proc)
    : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  const auto missing = r.gl.load(get_proc);
  if (!missing.empty()) throw std::runtime_error("OpenGL 3.3 core entry point missing: " + missing.front());
  r.model = &model;
  if (auto g = model.link_index(frames.gaze)) r.gaze_link = *g;
  r.lit = r.compile(kLitVs, kLitFs, "lit");
  r.u_mvp = r.gl.GetUniformLocation(r.lit, "u_mvp");
  r.u_model = r.gl.GetUniformLocation(r.lit, "u_model");
  r.u_normal = r.gl.GetUniformLocation(r.lit, "u_normal");
  r.u_color = r.gl.GetUniformLocation(r.lit, "u_color");
  r.points = r.compile(kPointVs, kPointFs, "points");
  r.flat = r.compile(kFlatVs, kFlatFs, "flat");
  r.overlay = r.compile(kOverlayVs, kFlatFs, "overlay");
  r.make_unit_shapes();
  for (const auto& link : model.links())
    for (const auto& s : link.visuals)
      if (s.type == ShapeType::kMesh && s.mesh) r.mesh_of(*s.mesh);
  // dynamic buffers
  r.gl.GenVertexArrays(1, &r.cloud_vao);
  r.gl.BindVertexArray(r.cloud_vao);
  r.gl.GenBuffers(1, &r.cloud_vbo);
  r.gl.BindBuffer(GL_ARRAY_BUFFER, r.cloud_vbo);
  r.gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  r.gl.EnableVertexAttribArray(0);
  r.gl.GenVertexArrays(1, &r.line_vao);
  r.gl.BindVertexArray(r.line_vao);
  r.gl.GenBuffers(1, &r.line_vbo);
  r.gl.BindBuffer(GL_ARRAY_BUFFER, r.line_vbo);
  r.gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ColorVertex), nullptr);
  r.gl.EnableVertexAttribArray(0);
  r.gl.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(ColorVertex), reinterpret_cast<void*>(3 * sizeof(float)));
  r.gl.EnableVertexAttribArray(1);
  r.gl.GenVertexArrays(1, &r.overlay_vao);
  r.gl.BindVertexArray(r.overlay_vao);
  r.gl.GenBuffers(1, &r.overlay_vbo);
  r.gl.BindBuffer(GL_ARRAY_BUFFER, r.overlay_vbo);
  r.gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), nullptr);
  r.gl.EnableVertexAttribArray(0);
  r.gl.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), reinterpret_cast<void*>(2 * sizeof(float)));
  r.gl.EnableVertexAttribArray(1);
  r.gl.BindVertexArray(0);
}

Renderer::~Renderer() = default;  // GL objects go with their context

std::string Renderer::gl_description() const {
  const auto* renderer = impl_->gl.GetString(GL_RENDERER);
  const auto* version = impl_->gl.GetString(GL_VERSION);
  return std::string(renderer ? reinterpret_cast<const char*>(renderer) : "?") + ", OpenGL " +
         (version ? reinterpret_cast<const char*>(version) : "?");
}

std::optional<Iso3> Renderer::robot_eye(const Scene& scene) const {
  if (impl_->gaze_link < 0 || static_cast<std::size_t>(impl_->gaze_link) >= scene.link_poses.size()) return std::nullopt;
  return scene.base_pose * scene.link_poses[static_cast<std::size_t>(impl_->gaze_link)];
}

void Renderer::render(const Scene& scene, const CameraView& view, int width, int height, const RenderOptions& o) {
  Impl& r = *impl_;
  Gl& gl = r.gl;
  stats_ = RenderStats{};
  r.stats = &stats_;
  r.width = std::max(1, width);
  r.height = std::max(1, height);
  r.eye = view.eye;
  r.view_proj = view.projection(static_cast<double>(r.width) / r.height) * view.view_matrix();
  r.lines.clear();
  r.dots.clear();
  r.overlay_tris.clear();

  gl.Viewport(0, 0, r.width, r.height);
  gl.ClearColor(o.background[0], o.background[1], o.background[2], o.background[3]);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.Disable(GL_CULL_FACE);
  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);

  // ---- lines: floor grid and axes ----------------------------------------------------------
  if (o.show_grid) {
    for (int i = -12; i <= 24; ++i) {
      const double x = 0.25 * i;
      const bool major = i % 4 == 0;
      const V4f c = major ? V4f(0.42f, 0.44f, 0.48f, 1.0f) : V4f(0.26f, 0.27f, 0.30f, 1.0f);
      r.line(Vec3(x, -3.0, 0.0), Vec3(x, 3.0, 0.0), c);
    }
    for (int i = -12; i <= 12; ++i) {
      const double y = 0.25 * i;
      const bool major = i % 4 == 0;
      const V4f c = major ? V4f(0.42f, 0.44f, 0.48f, 1.0f) : V4f(0.26f, 0.27f, 0.30f, 1.0f);
      r.line(Vec3(-3.0, y, 0.0), Vec3(6.0, y, 0.0), c);
    }
  }

  // ---- solids ------------------------------------------------------------------------------
  gl.UseProgram(r.lit);
  gl.Uniform3fv(gl.GetUniformLocation(r.lit, "u_eye"), 1, Eigen::Vector3f(view.eye.cast<float>()).data());
  // axes
  r.arrow(Vec3(0, 0, 0.002), Vec3(0.3, 0, 0), 0.006, V4f(0.9f, 0.2f, 0.2f, 1.0f));
  r.arrow(Vec3(0, 0, 0.002), Vec3(0, 0.3, 0), 0.006, V4f(0.2f, 0.85f, 0.3f, 1.0f));
  r.arrow(Vec3(0, 0, 0.002), Vec3(0, 0, 0.3), 0.006, V4f(0.25f, 0.45f, 0.95f, 1.0f));

  if (o.show_robot && scene.link_poses.size() == r.model->links().size()) {
    for (std::size_t l = 0; l < r.model->links().size(); ++l) {
      const Iso3 link = scene.base_pose * scene.link_poses[l];
      for (const Shape& s : r.model->links()[l].visuals) {
        const Iso3 pose = link * s.origin;
        const V4f c = s.rgba;
        switch (s.type) {
          case ShapeType::kMesh:
            if (s.mesh) r.draw(r.mesh_of(*s.mesh), to_mat4(pose), c);
            break;
          case ShapeType::kBox: r.draw(r.cube, scaled(pose, s.size), c); break;
          case ShapeType::kCylinder: r.draw(r.cylinder, scaled(pose, Vec3(s.size.x(), s.size.x(), s.size.y())), c); break;
          case ShapeType::kSphere: r.draw(r.sphere, scaled(pose, Vec3::Constant(s.size.x())), c); break;
        }
      }
    }
  }

  if (o.show_person) {
    for (const SceneShape& s : scene.person.body) {
      switch (s.type) {
        case SceneShape::Type::kSphere: r.sphere_at(s.a, s.radius, s.rgba); break;
        case SceneShape::Type::kCapsule: r.capsule(s.a, s.b, s.radius, s.rgba); break;
        case SceneShape::Type::kCylinder: r.rod(s.a, s.b, s.radius, s.rgba); break;
        case SceneShape::Type::kBox: {
          Iso3 t = Iso3::Identity();
          t.linear() = s.axes;
          t.translation() = s.a;
          r.draw(r.cube, scaled(t, 2.0 * s.half), s.rgba);
          break;
        }
        case SceneShape::Type::kEllipsoid: {
          Iso3 t = Iso3::Identity();
          t.linear() = s.axes;
          t.translation() = s.a;
          r.draw(r.sphere, scaled(t, s.half), s.rgba);
          break;
        }
      }
    }
    if (scene.person.body.empty() && scene.person.present) {
      // the detected skeleton as a stick figure
      static constexpr std::pair<Keypoint, Keypoint> kBones[] = {
          {Keypoint::kNeck, Keypoint::kTorso},          {Keypoint::kNeck, Keypoint::kRightShoulder},
          {Keypoint::kNeck, Keypoint::kLeftShoulder},   {Keypoint::kRightShoulder, Keypoint::kRightElbow},
          {Keypoint::kRightElbow, Keypoint::kRightWrist}, {Keypoint::kRightWrist, Keypoint::kRightHand},
          {Keypoint::kLeftShoulder, Keypoint::kLeftElbow}, {Keypoint::kLeftElbow, Keypoint::kLeftWrist},
          {Keypoint::kLeftWrist, Keypoint::kLeftHand},  {Keypoint::kTorso, Keypoint::kRightHip},
          {Keypoint::kTorso, Keypoint::kLeftHip},       {Keypoint::kNeck, Keypoint::kNose}};
      const V4f c(0.85f, 0.72f, 0.55f, 1.0f);
      for (const auto& [a, b] : kBones) {
        const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
        if (scene.person.keypoint_valid[ia] && scene.person.keypoint_valid[ib])
          r.capsule(scene.person.keypoints[ia], scene.person.keypoints[ib], 0.025, c);
      }
      if (scene.person.keypoint_valid[static_cast<std::size_t>(Keypoint::kNose)])
        r.sphere_at(scene.person.keypoints[static_cast<std::size_t>(Keypoint::kNose)], 0.09, c);
    }
    if (scene.person.floor_position) {
      const Vec3 f(scene.person.floor_position->x(), scene.person.floor_position->y(), 0.0);
      r.draw(r.cylinder, scaled(make_pose(f + Vec3(0, 0, 0.004)), Vec3(0.18, 0.18, 0.006)), V4f(0.9f, 0.9f, 0.3f, 0.5f));
    }
  }

  // hand track, OTPs, traces, wrenches, gaze
  const SceneHandTrack& h = scene.hand;
  if (h.state != TrackState::kOff) {
    if (h.init_position) r.sphere_at(*h.init_position, 0.022, v4(colours::kHandInit));
    if (h.state == TrackState::kTracking || h.state == TrackState::kRecovering)
      r.sphere_at(h.position, 0.028, v4(colours::kHandCurrent));
    r.polyline(h.history, 0.004, v4(colours::kHandPath));
  }
  if (scene.otp.static_otp) r.sphere_at(*scene.otp.static_otp, 0.03, v4(colours::kOtpStatic));
  for (const Vec3& p : scene.otp.dynamic_history) r.sphere_at(p, 0.009, v4(colours::kOtpDynamic.with_alpha(0.7f)));
  if (scene.otp.dynamic_otp) r.sphere_at(*scene.otp.dynamic_otp, 0.03, v4(colours::kOtpDynamic));
  if (scene.otp.integrated_otp) r.sphere_at(*scene.otp.integrated_otp, 0.034, v4(colours::kOtpIntegrated));
  r.polyline(scene.bt_trace, 0.006, v4(colours::kBaseTrajectory));
  r.polyline(scene.at_trace, 0.006, v4(colours::kAdaptiveTrajectory));
  if (scene.reach_goal) r.draw(r.cube, scaled(make_pose(*scene.reach_goal), Vec3::Constant(0.03)), V4f(1, 1, 1, 1));
  if (o.show_wrenches) {
    for (const SceneWrench& w : scene.wrenches) {
      if (!w.valid) continue;
      r.arrow(w.origin, w.force * o.force_scale, 0.006, v4(colours::kForce));
      r.arrow(w.origin, w.torque * o.torque_scale, 0.005, v4(colours::kTorque));
    }
  }
  if (scene.robot_gaze_origin && scene.robot_gaze_target)
    r.rod(*scene.robot_gaze_origin, *scene.robot_gaze_target, 0.003, v4(colours::kRobotGaze));
  if (scene.person.face) r.rod(*scene.person.face, *scene.person.face + 1.0 * scene.person.gaze, 0.003, V4f(1, 1, 1, 0.7f));

  // the object (translucent, last of the solids)
  if (scene.object.known) {
    const Vec3 axis = scene.object.pose.linear().col(2) * 0.5 * scene.object.length;
    gl.DepthMask(GL_FALSE);
    r.rod(scene.object.pose.translation() - axis, scene.object.pose.translation() + axis, scene.object.radius,
          V4f(1.0f, 0.55f, 0.1f, 0.78f));
    gl.DepthMask(GL_TRUE);
  }

  // ---- the cloud -----------------------------------------------------------------------------
  if (o.show_cloud && scene.cloud) {
    r.upload_cloud(scene.cloud);
    gl.Enable(GL_PROGRAM_POINT_SIZE);
    gl.UseProgram(r.points);
    const Mat4f model = to_mat4(scene.base_pose * scene.cloud->camera_pose);
    const Mat4f mvp = r.view_proj * model;
    gl.UniformMatrix4fv(gl.GetUniformLocation(r.points, "u_mvp"), 1, GL_FALSE, mvp.data());
    gl.UniformMatrix4fv(gl.GetUniformLocation(r.points, "u_model"), 1, GL_FALSE, model.data());
    gl.Uniform1f(gl.GetUniformLocation(r.points, "u_size"), o.point_size);
    gl.Uniform1i(gl.GetUniformLocation(r.points, "u_mode"), static_cast<int>(o.cloud_colour));
    gl.BindVertexArray(r.cloud_vao);
    gl.DrawArrays(GL_POINTS, 0, r.cloud_count);
    ++stats_.draw_calls;
    stats_.points += r.cloud_count;
  }

  // ---- the reach map: targets coloured like thesis Fig 7.4 ------------------------------------
  if (scene.reach_map) {
    for (const SceneReachPoint& p : *scene.reach_map) {
      V4f c(0.55f, 0.55f, 0.55f, 0.5f);  // rejected: grey
      if (p.outcome == SceneReachPoint::Outcome::kReached) {
        const float k = static_cast<float>(std::clamp(p.time / 6.0, 0.0, 1.0));  // darker = faster
        c = V4f(0.1f + 0.5f * k, 0.45f + 0.5f * k, 0.1f + 0.5f * k, 0.95f);
      } else if (p.outcome == SceneReachPoint::Outcome::kCollisionStop) {
        c = V4f(0.95f, 0.2f, 0.2f, 0.95f);
      } else if (p.outcome == SceneReachPoint::Outcome::kTimeout) {
        c = V4f(0.25f, 0.4f, 1.0f, 0.95f);
      }
      const Vec3 w = scene.base_pose * p.target;
      r.dots.push_back({{static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z())}, {c[0], c[1], c[2], c[3]}});
    }
  }

  // ---- lines and dots ------------------------------------------------------------------------
  gl.Enable(GL_PROGRAM_POINT_SIZE);  // the dots' size comes from the shader (also without a cloud)
  gl.UseProgram(r.flat);
  gl.UniformMatrix4fv(gl.GetUniformLocation(r.flat, "u_mvp"), 1, GL_FALSE, r.view_proj.data());
  gl.BindVertexArray(r.line_vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, r.line_vbo);
  for (const auto* batch : {&r.lines, &r.dots}) {
    if (batch->empty()) continue;
    gl.Uniform1f(gl.GetUniformLocation(r.flat, "u_size"), 5.0f);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(batch->size() * sizeof(ColorVertex)), batch->data(),
                  GL_STREAM_DRAW);
    gl.DrawArrays(batch == &r.lines ? GL_LINES : GL_POINTS, 0, static_cast<GLsizei>(batch->size()));
    ++stats_.draw_calls;
  }

  // ---- labels and the corner text ------------------------------------------------------------
  if (o.show_labels) {
    const V4f white(1, 1, 1, 1);
    if (scene.otp.static_otp) r.label(*scene.otp.static_otp, "static OTP", V4f(1.0f, 0.5f, 1.0f, 1));
    if (scene.otp.dynamic_otp) r.label(*scene.otp.dynamic_otp, "dynamic OTP", V4f(1.0f, 0.7f, 0.7f, 1));
    if (scene.otp.integrated_otp) r.label(*scene.otp.integrated_otp, "integrated OTP", V4f(0.6f, 0.7f, 1.0f, 1));
    if (h.state == TrackState::kTracking) r.label(h.position, "hand", V4f(0.6f, 1.0f, 0.6f, 1));
    if (o.show_wrenches)
      for (const SceneWrench& w : scene.wrenches) {
        if (!w.valid || w.force.norm() < 0.5) continue;
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1f N", w.force.norm());
        r.label(w.origin + w.force * o.force_scale, buf, V4f(1.0f, 0.9f, 0.3f, 1));
      }
    if (scene.object.known && !scene.object.holder.empty())
      r.label(scene.object.pose.translation(), "object: " + scene.object.holder, V4f(1.0f, 0.75f, 0.45f, 1));
    for (const SceneLabel& l : scene.labels) r.label(l.position, l.text, l.rgba);
    char corner[160];
    std::snprintf(corner, sizeof corner, "t %.2f s   phase %s", scene.time, scene.phase.c_str());
    r.text(12, 12, corner, white, 2.0f, true);
    if (!scene.source.empty()) r.text(12, 40, scene.source, V4f(0.8f, 0.85f, 0.9f, 1), 1.6f, true);
  }
  if (!r.overlay_tris.empty()) {
    gl.Disable(GL_DEPTH_TEST);
    gl.UseProgram(r.overlay);
    gl.Uniform2f(gl.GetUniformLocation(r.overlay, "u_screen"), static_cast<float>(r.width), static_cast<float>(r.height));
    gl.BindVertexArray(r.overlay_vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, r.overlay_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(r.overlay_tris.size() * sizeof(OverlayVertex)),
                  r.overlay_tris.data(), GL_STREAM_DRAW);
    gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(r.overlay_tris.size()));
    ++stats_.draw_calls;
    gl.Enable(GL_DEPTH_TEST);
  }
  gl.BindVertexArray(0);
  gl.UseProgram(0);
}

Image Renderer::read_framebuffer(int width, int height) {
  Gl& gl = impl_->gl;
  Image img(width, height, 0);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  img.flip_vertical();
  return img;
}

Image Renderer::render_image(const Scene& scene, const CameraView& view, int width, int height,
                             const RenderOptions& options) {
  Impl& r = *impl_;
  Gl& gl = r.gl;
  r.ensure_fbo(width, height, std::max(1, options.samples));
  gl.BindFramebuffer(GL_FRAMEBUFFER, r.fbo);
  render(scene, view, width, height, options);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r.fbo);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, r.resolve);
  gl.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r.resolve);
  Image img = read_framebuffer(width, height);
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  return img;
}

}  // namespace hs::viz
