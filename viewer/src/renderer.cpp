#include "viewer/renderer.hpp"

#include <epoxy/gl.h>
#include <stb_image_write.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hsim::viewer {

namespace {

// Meteorological visibility: the distance at which a black object keeps 5 %
// of its contrast against the horizon sky, exp(-3) (Koschmieder's law).
constexpr const char* kFogGlsl = R"(
uniform vec3 u_haze;
uniform float u_visibility;
vec3 fogged(vec3 c, float d) { return mix(u_haze, c, exp(-3.0 * d / u_visibility)); }
)";

constexpr const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec3 a_col;
uniform mat4 u_model;     // mesh FRD -> world NED relative to the eye
uniform mat4 u_viewproj;  // world NED relative to the eye -> clip
out vec3 v_rel;
out vec3 v_nrm;
out vec3 v_col;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  v_rel = w.xyz;
  v_nrm = mat3(u_model) * a_nrm;
  v_col = a_col;
  gl_Position = u_viewproj * w;
}
)";

constexpr const char* kMeshFs = R"(
in vec3 v_rel;
in vec3 v_nrm;
in vec3 v_col;
uniform vec3 u_sun;       // unit vector toward the sun, NED
uniform vec3 u_tint;
uniform float u_emissive; // 1: the colour as it is (a light), 0: lit
out vec4 o_col;
void main() {
  vec3 n = normalize(v_nrm);
  float diffuse = abs(dot(n, u_sun));  // two-sided: the meshes are not closed everywhere
  float sky = 0.5 + 0.5 * max(-n.z, 0.0);
  vec3 lit = v_col * u_tint * (0.30 * sky + 0.75 * diffuse);
  vec3 c = mix(lit, v_col * u_tint, u_emissive);
  o_col = vec4(fogged(c, length(v_rel)), 1.0);
}
)";

constexpr const char* kSeaVs = R"(#version 330 core
layout(location = 0) in vec2 a_grid;  // north, east from the eye's horizontal position, m
uniform mat4 u_viewproj;
uniform float u_eye_down;             // the eye's NED z (negative above the sea)
uniform int u_count;
uniform float u_kn[256];
uniform float u_ke[256];
uniform float u_amp[256];
uniform float u_phase[256];
out vec3 v_rel;
out vec3 v_nrm;
void main() {
  float r = length(a_grid);
  // Waves fade out between 3 and 6 km (nothing there is a wave a pixel high).
  float fade = clamp((6000.0 - r) / 3000.0, 0.0, 1.0);
  float eta = 0.0, dn = 0.0, de = 0.0;
  for (int i = 0; i < u_count; ++i) {
    float th = u_phase[i] - u_kn[i] * a_grid.x - u_ke[i] * a_grid.y;
    eta += u_amp[i] * cos(th);
    float s = u_amp[i] * sin(th);
    dn += s * u_kn[i];
    de += s * u_ke[i];
  }
  eta *= fade;
  v_rel = vec3(a_grid.x, a_grid.y, -eta - u_eye_down);
  v_nrm = normalize(vec3(-dn * fade, -de * fade, -1.0));
  gl_Position = u_viewproj * vec4(v_rel, 1.0);
}
)";

constexpr const char* kSeaFs = R"(
in vec3 v_rel;
in vec3 v_nrm;
uniform vec3 u_sun;
uniform vec3 u_sea;
uniform vec3 u_sky;
out vec4 o_col;
void main() {
  vec3 n = normalize(v_nrm);
  vec3 view = normalize(v_rel);
  float cosv = clamp(-dot(view, n), 0.0, 1.0);
  // Schlick's Fresnel, capped: the wave slopes a pixel averages turn part of
  // the reflected rays up to the bluer sky, so the far sea stays darker than
  // the sky just above it (the horizon line a pilot sees).
  float fresnel = min(0.02 + 0.98 * pow(1.0 - cosv, 5.0), 0.6);
  vec3 c = mix(u_sea * (0.6 + 0.4 * max(dot(-n, -u_sun), 0.0)), u_sky, fresnel);
  o_col = vec4(fogged(c, length(v_rel)), 1.0);
}
)";

constexpr const char* kSkyVs = R"(#version 330 core
out vec2 v_ndc;
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  v_ndc = p;
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

constexpr const char* kSkyFs = R"(
in vec2 v_ndc;
uniform mat4 u_inv_viewproj;
uniform float u_eye_height;  // above the mean sea surface, m
uniform vec3 u_zenith;
uniform vec3 u_sea;
out vec4 o_col;
void main() {
  vec4 p = u_inv_viewproj * vec4(v_ndc, 1.0, 1.0);
  vec3 d = normalize(p.xyz / p.w);
  float up = -d.z;
  vec3 c;
  if (up >= 0.0) {
    c = mix(u_haze, u_zenith, pow(up, 0.45));
  } else {
    // Below the horizon: the far sea where the ray meets it, behind its fog.
    float dist = max(u_eye_height, 0.5) / max(-up, 1e-6);
    c = fogged(u_sea * 0.8, dist);
  }
  o_col = vec4(c, 1.0);
}
)";

unsigned compile(GLenum kind, const std::string& src) {
  const GLuint s = glCreateShader(kind);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("hsim view: shader compile failed: ") + log);
  }
  return s;
}

unsigned program(const char* vs, const char* fs_body) {
  const std::string fs = std::string("#version 330 core\n") + kFogGlsl + fs_body;
  const GLuint p = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("hsim view: shader link failed: ") + log);
  }
  return p;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0;
  GLsizei count = 0;
  void upload(const Mesh& m) {
    if (vao == 0) {
      glGenVertexArrays(1, &vao);
      glGenBuffers(1, &vbo);
    }
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.v.size() * sizeof(Vertex)), m.v.data(), GL_STATIC_DRAW);
    for (GLuint a = 0; a < 3; ++a) {
      glEnableVertexAttribArray(a);
      glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(sizeof(float) * 3 * a));
    }
    count = static_cast<GLsizei>(m.v.size());
  }
  void release() {
    if (vao != 0) {
      glDeleteBuffers(1, &vbo);
      glDeleteVertexArrays(1, &vao);
    }
    vao = vbo = 0;
  }
};

Eigen::Affine3d pose(const Vec3& at, const Quat& q) {
  Eigen::Affine3d m = Eigen::Affine3d::Identity();
  m.translate(at);
  m.rotate(q);
  return m;
}

constexpr float kHaze[3] = {0.72f, 0.78f, 0.84f};
constexpr float kZenith[3] = {0.22f, 0.42f, 0.72f};
constexpr float kSea[3] = {0.04f, 0.13f, 0.20f};

}  // namespace

struct Renderer::Gpu {
  GLuint mesh = 0, sea = 0, sky = 0;
  GLuint sky_vao = 0;
  GLuint sea_vao = 0, sea_vbo = 0, sea_ibo = 0;
  GLsizei sea_indices = 0;
  GpuMesh hull, deck, light, body, blade, tail_blade;
  // Uniform locations.
  GLint m_model = -1, m_viewproj = -1, m_sun = -1, m_tint = -1, m_emissive = -1, m_haze = -1, m_vis = -1;
  GLint s_viewproj = -1, s_eye = -1, s_count = -1, s_kn = -1, s_ke = -1, s_amp = -1, s_phase = -1, s_sun = -1,
        s_sea = -1, s_sky = -1, s_haze = -1, s_vis = -1;
  GLint k_inv = -1, k_height = -1, k_zenith = -1, k_sea = -1, k_haze = -1, k_vis = -1;
};

Renderer::Renderer() : gpu_(std::make_unique<Gpu>()) {
  Gpu& g = *gpu_;
  g.mesh = program(kMeshVs, kMeshFs);
  g.sea = program(kSeaVs, kSeaFs);
  g.sky = program(kSkyVs, kSkyFs);
  const auto loc = [](GLuint p, const char* n) { return glGetUniformLocation(p, n); };
  g.m_model = loc(g.mesh, "u_model");
  g.m_viewproj = loc(g.mesh, "u_viewproj");
  g.m_sun = loc(g.mesh, "u_sun");
  g.m_tint = loc(g.mesh, "u_tint");
  g.m_emissive = loc(g.mesh, "u_emissive");
  g.m_haze = loc(g.mesh, "u_haze");
  g.m_vis = loc(g.mesh, "u_visibility");
  g.s_viewproj = loc(g.sea, "u_viewproj");
  g.s_eye = loc(g.sea, "u_eye_down");
  g.s_count = loc(g.sea, "u_count");
  g.s_kn = loc(g.sea, "u_kn");
  g.s_ke = loc(g.sea, "u_ke");
  g.s_amp = loc(g.sea, "u_amp");
  g.s_phase = loc(g.sea, "u_phase");
  g.s_sun = loc(g.sea, "u_sun");
  g.s_sea = loc(g.sea, "u_sea");
  g.s_sky = loc(g.sea, "u_sky");
  g.s_haze = loc(g.sea, "u_haze");
  g.s_vis = loc(g.sea, "u_visibility");
  g.k_inv = loc(g.sky, "u_inv_viewproj");
  g.k_height = loc(g.sky, "u_eye_height");
  g.k_zenith = loc(g.sky, "u_zenith");
  g.k_sea = loc(g.sky, "u_sea");
  g.k_haze = loc(g.sky, "u_haze");
  g.k_vis = loc(g.sky, "u_visibility");
  glGenVertexArrays(1, &g.sky_vao);
  // The sea: a polar grid about the eye, rings 0.5 m apart under it growing
  // 8 % per ring out to 16 km, 128 segments: fine where the waves are seen.
  std::vector<float> grid;
  std::vector<unsigned> idx;
  constexpr int kSegments = 128;
  std::vector<double> rings{0.0};
  for (double r = 0.5, step = 0.5; r < 16000.0; r += step, step *= 1.08) rings.push_back(r);
  for (double r : rings) {
    for (int s = 0; s < kSegments; ++s) {
      const double a = 2.0 * std::numbers::pi * s / kSegments;
      grid.push_back(static_cast<float>(r * std::cos(a)));
      grid.push_back(static_cast<float>(r * std::sin(a)));
    }
  }
  for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
    for (int s = 0; s < kSegments; ++s) {
      const unsigned a = static_cast<unsigned>(i * kSegments + s),
                     b = static_cast<unsigned>(i * kSegments + (s + 1) % kSegments);
      const unsigned c = a + kSegments, d = b + kSegments;
      idx.insert(idx.end(), {a, c, b, b, c, d});
    }
  }
  glGenVertexArrays(1, &g.sea_vao);
  glGenBuffers(1, &g.sea_vbo);
  glGenBuffers(1, &g.sea_ibo);
  glBindVertexArray(g.sea_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.sea_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(grid.size() * sizeof(float)), grid.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.sea_ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(unsigned)), idx.data(),
               GL_STATIC_DRAW);
  g.sea_indices = static_cast<GLsizei>(idx.size());
  glBindVertexArray(0);
}

Renderer::~Renderer() {
  Gpu& g = *gpu_;
  for (GpuMesh* m : {&g.hull, &g.deck, &g.light, &g.body, &g.blade, &g.tail_blade}) m->release();
  glDeleteBuffers(1, &g.sea_vbo);
  glDeleteBuffers(1, &g.sea_ibo);
  glDeleteVertexArrays(1, &g.sea_vao);
  glDeleteVertexArrays(1, &g.sky_vao);
  glDeleteProgram(g.mesh);
  glDeleteProgram(g.sea);
  glDeleteProgram(g.sky);
}

void Renderer::set_scene(const hal::VisualScene& scene, std::size_t sea_components) {
  Gpu& g = *gpu_;
  const ShipMeshes ship = build_ship(scene.ship);
  const HeliMeshes heli = build_heli(scene.heli);
  g.hull.upload(ship.hull);
  g.deck.upload(ship.deck);
  g.light.upload(ship.cue_light);
  g.body.upload(heli.body);
  g.blade.upload(heli.blade);
  g.tail_blade.upload(heli.tail_blade);
  glBindVertexArray(0);
  sea_.set(scene.sea, sea_components);
  blades_ = static_cast<int>(scene.heli.blade_count);
  tail_blades_ = static_cast<int>(scene.heli.tail_blade_count);
  clockwise_ = scene.heli.rotor_clockwise;
  heli_ = scene.heli;
  has_scene_ = true;
}

void Renderer::draw(const hal::VisualFrame& f, const Camera& cam, const Mat4f& proj, const DrawOptions& o) noexcept {
  Gpu& g = *gpu_;
  const Mat4f viewproj = proj * view_rotation(cam);
  const Eigen::Vector3f sun = Eigen::Vector3f(-0.45f, 0.35f, -0.82f).normalized();  // high, to the south-east
  const auto vis = static_cast<float>(o.visibility_m);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDepthMask(GL_FALSE);
  // Sky and the far sea.
  glUseProgram(g.sky);
  const Mat4f inv = viewproj.inverse();
  glUniformMatrix4fv(g.k_inv, 1, GL_FALSE, inv.data());
  glUniform1f(g.k_height, static_cast<float>(-cam.eye_ned.z()));
  glUniform3fv(g.k_zenith, 1, kZenith);
  glUniform3fv(g.k_sea, 1, kSea);
  glUniform3fv(g.k_haze, 1, kHaze);
  glUniform1f(g.k_vis, vis);
  glBindVertexArray(g.sky_vao);
  glDisable(GL_DEPTH_TEST);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  // The sea about the eye.
  glUseProgram(g.sea);
  sea_.uniforms(f.sim_time_s, cam.eye_ned.x(), cam.eye_ned.y(), sea_uniforms_);
  glUniformMatrix4fv(g.s_viewproj, 1, GL_FALSE, viewproj.data());
  glUniform1f(g.s_eye, static_cast<float>(cam.eye_ned.z()));
  glUniform1i(g.s_count, sea_uniforms_.count);
  if (sea_uniforms_.count > 0) {
    glUniform1fv(g.s_kn, sea_uniforms_.count, sea_uniforms_.k_north);
    glUniform1fv(g.s_ke, sea_uniforms_.count, sea_uniforms_.k_east);
    glUniform1fv(g.s_amp, sea_uniforms_.count, sea_uniforms_.amplitude);
    glUniform1fv(g.s_phase, sea_uniforms_.count, sea_uniforms_.phase);
  }
  glUniform3fv(g.s_sun, 1, sun.data());
  glUniform3fv(g.s_sea, 1, kSea);
  const float reflected[3] = {0.5f * (kHaze[0] + kZenith[0]), 0.5f * (kHaze[1] + kZenith[1]),
                              0.5f * (kHaze[2] + kZenith[2])};
  glUniform3fv(g.s_sky, 1, reflected);
  glUniform3fv(g.s_haze, 1, kHaze);
  glUniform1f(g.s_vis, vis);
  glBindVertexArray(g.sea_vao);
  glDrawElements(GL_TRIANGLES, g.sea_indices, GL_UNSIGNED_INT, nullptr);
  if (!has_scene_) {
    glBindVertexArray(0);
    return;
  }
  // Meshes.
  glUseProgram(g.mesh);
  glUniformMatrix4fv(g.m_viewproj, 1, GL_FALSE, viewproj.data());
  glUniform3fv(g.m_sun, 1, sun.data());
  glUniform3fv(g.m_haze, 1, kHaze);
  glUniform1f(g.m_vis, vis);
  const auto draw_mesh = [&](const GpuMesh& m, const Eigen::Affine3d& model, const float* tint, float emissive) {
    if (m.count == 0) return;
    const Mat4f mm = model.matrix().cast<float>();
    glUniformMatrix4fv(g.m_model, 1, GL_FALSE, mm.data());
    glUniform3fv(g.m_tint, 1, tint);
    glUniform1f(g.m_emissive, emissive);
    glBindVertexArray(m.vao);
    glDrawArrays(GL_TRIANGLES, 0, m.count);
  };
  constexpr float kNoTint[3] = {1.0f, 1.0f, 1.0f};
  const Eigen::Affine3d ship = pose(vec_of(f.ship.position_ned_m) - cam.eye_ned, quat_of(f.ship.q_world_ship));
  draw_mesh(g.hull, ship, kNoTint, 0.0f);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(-1.0f, -2.0f);
  draw_mesh(g.deck, ship, kNoTint, 0.0f);
  glDisable(GL_POLYGON_OFFSET_FILL);
  const auto cue = cue_colour(f.hud.landing_cue);
  draw_mesh(g.light, ship, cue.data(), 1.0f);
  const Eigen::Affine3d body = pose(vec_of(f.heli.position_ned_m) - cam.eye_ned, quat_of(f.heli.q_world_body));
  if (o.draw_body) draw_mesh(g.body, body, kNoTint, 0.0f);
  // Blade k at azimuth psi_0 + 2 pi k / N from the tail, in the direction of rotation, flapped up.
  const double sense = clockwise_ ? -1.0 : 1.0;
  const int n = std::min(blades_, static_cast<int>(hal::kMaxVisualBlades));
  for (int k = 0; k < n; ++k) {
    const double psi = f.heli.rotor_azimuth_rad + 2.0 * std::numbers::pi * k / n;
    const double along = std::atan2(sense * std::sin(psi), -std::cos(psi));
    Eigen::Affine3d m = body;
    m.translate(vec_of(heli_.hub_body_m));
    m.rotate(Eigen::AngleAxisd(-heli_.shaft_tilt_fwd_rad, Vec3::UnitY()));
    m.rotate(Eigen::AngleAxisd(along, Vec3::UnitZ()));
    m.rotate(Eigen::AngleAxisd(f.heli.blade_flap_rad[static_cast<std::size_t>(k)], Vec3::UnitY()));
    draw_mesh(g.blade, m, kNoTint, 0.0f);
  }
  for (int k = 0; k < tail_blades_; ++k) {
    Eigen::Affine3d m = body;
    m.translate(vec_of(heli_.tail_hub_body_m) + Vec3(0.0, -0.45, 0.0));
    m.rotate(
        Eigen::AngleAxisd(f.heli.tail_rotor_azimuth_rad + 2.0 * std::numbers::pi * k / tail_blades_, Vec3::UnitY()));
    draw_mesh(g.tail_blade, m, kNoTint, 0.0f);
  }
  glBindVertexArray(0);
}

Framebuffer::Framebuffer(int w, int h) : w_(w), h_(h) {
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glGenRenderbuffers(1, &color_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("hsim view: offscreen framebuffer incomplete");
  }
}

Framebuffer::~Framebuffer() {
  glDeleteRenderbuffers(1, &color_);
  glDeleteRenderbuffers(1, &depth_);
  glDeleteFramebuffers(1, &fbo_);
}

void Framebuffer::bind() const noexcept {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, w_, h_);
}

void Framebuffer::bind_default() noexcept { glBindFramebuffer(GL_FRAMEBUFFER, 0); }

std::vector<std::uint8_t> Framebuffer::read_rgba() const {
  bind();
  return read_pixels(w_, h_);
}

std::vector<std::uint8_t> read_pixels(int w, int h) {
  std::vector<std::uint8_t> up(static_cast<std::size_t>(w) * h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, up.data());
  std::vector<std::uint8_t> down(up.size());
  const std::size_t row = static_cast<std::size_t>(w) * 4;
  for (int y = 0; y < h; ++y) std::copy_n(up.data() + (h - 1 - y) * row, row, down.data() + y * row);
  return down;
}

bool write_png(const char* path, int w, int h, const std::vector<std::uint8_t>& rgba) {
  return stbi_write_png(path, w, h, 4, rgba.data(), w * 4) != 0;
}

}  // namespace hsim::viewer
