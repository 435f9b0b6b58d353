// The offscreen renderer: ground, carrier and pad drawn with OpenGL 3.3 core into an FBO whose
// projection is the camera's OpenCV pinhole, read back, then distorted (cv::remap), blurred and noised.
#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <GL/gl.h>
#include <GL/glext.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/random.h"
#include "engine/appearance.h"
#include "engine/camera.h"

#include "render/gl_lock.h"
#include "render/textures.h"

namespace alight::render {
namespace {

constexpr double kNear = 0.05;              // [m] near plane
constexpr double kFar = 2000.0;             // [m] far plane
constexpr double kSeaBelowDeck = 0.3;       // [m] the sea under a boat's deck in a trough (below)
constexpr double kGroundHalfSize = 1500.0;  // [m] the ground quad's half side, centred under the camera
constexpr int kNoiseTileMargin = 64;        // [px] the noise tile's extra rows/columns (per-frame offsets)
// The light model's constants (kAmbientLight, kHazeDistance, kFogColour, kGlareRadiusShare) are the
// engine's (engine/appearance.h): the oracle computes the pad's white from them.
using engine::kAmbientLight;
using engine::kFogColour;
using engine::kGlareRadiusShare;
using engine::kHazeDistance;

// --- Shaders ---------------------------------------------------------------------------------------

// Positions are camera-relative world coordinates (W axes, origin at the camera) to keep floats small.
const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_model;      // model -> camera-relative W
uniform mat3 u_rotation;   // model axes -> W (normals; the scale is diagonal, so it keeps face normals)
uniform mat4 u_view_proj;  // camera-relative W -> clip
uniform vec3 u_sun;        // toward the sun, unit
uniform float u_ambient;
out vec3 v_pos;
flat out float v_shade;    // every surface is flat: its shading is the face's, computed per vertex
out vec2 v_uv;
void main() {
  vec4 p = u_model * vec4(a_pos, 1.0);
  v_pos = p.xyz;
  float diffuse = max(dot(normalize(u_rotation * a_normal), u_sun), 0.0);
  v_shade = u_ambient + (1.0 - u_ambient) * diffuse;
  v_uv = a_uv;
  gl_Position = u_view_proj * p;
}
)";

// One program per surface kind (MODE_SOLID, MODE_GROUND, MODE_PAD), HAZE and GLARE only when used:
// llvmpipe runs every branch of a shader, so what a surface does not need must not be in it. The
// camera looks straight down, so the ground (and nearly so the deck) is seen face on: a texture's
// footprint is isotropic and the same over the surface, and its mip level is computed on the CPU.
const char* kFragmentShader = R"(
in vec3 v_pos;
flat in float v_shade;
in vec2 v_uv;
uniform vec3 u_colour;
uniform sampler2D u_texture;
uniform vec2 u_tex_origin;   // [m] camera position modulo the ground texture's period
uniform float u_tile;        // [m] ground texture period
uniform float u_lod;         // the pad's mip level (from its distance: it is seen nearly face on)
uniform float u_margin;      // [uv] how far the pad quad reaches beyond the pad
uniform float u_light;
uniform float u_haze;        // 1 / [m]
uniform vec3 u_fog;
uniform float u_glare;
uniform vec2 u_glare_px;     // window coordinates of the glare centre
uniform float u_glare_radius;
out vec4 frag;
void main() {
#if defined(MODE_SOLID)
  vec3 albedo = u_colour;
#elif defined(MODE_GROUND)
  // One bilinear fetch from the one level bound per frame: llvmpipe's per-pixel LOD and trilinear
  // cost ~2x.
  vec3 albedo = textureLod(u_texture, (v_pos.xy + u_tex_origin) / u_tile, 0.0).rgb;
#else
  // The quad reaches u_margin (uv) beyond the pad; its edge is antialiased with the coverage of the
  // pixel (a one-pixel ramp centred on the edge), so resampling keeps edges where they belong.
  vec2 uv = v_uv * (1.0 + 2.0 * u_margin) - u_margin;
  vec2 outside = max(-uv, uv - 1.0) / max(fwidth(uv), vec2(1e-6));
  vec2 cover = clamp(0.5 - outside, 0.0, 1.0);
  float alpha = cover.x * cover.y;
  vec3 albedo = textureLod(u_texture, clamp(uv, 0.0, 1.0), u_lod).rgb;
#endif
  vec3 c = albedo * u_light * v_shade;
#ifdef HAZE
  float fog = 1.0 - exp(-u_haze * length(v_pos));
  c = mix(c, u_fog * u_light, fog);
#endif
#ifdef GLARE
  vec2 g = (gl_FragCoord.xy - u_glare_px) / u_glare_radius;
  c += vec3(u_glare * exp(-dot(g, g)));
#endif
#ifdef MODE_PAD
  frag = vec4(c, alpha);
#else
  frag = vec4(c, 1.0);
#endif
}
)";

GLuint CompileShader(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {0};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("Renderer: shader compilation failed: ") + log);
  }
  CheckGl("Renderer: glCompileShader");
  return shader;
}

GLuint LinkProgram(const std::string& defines) {
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, kVertexShader);
  const std::string fragment = "#version 330 core\n" + defines + kFragmentShader;
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, fragment.c_str());
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {0};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("Renderer: shader link failed: ") + log);
  }
  CheckGl("Renderer: glLinkProgram");
  return program;
}

// A linked program and the uniforms that change per frame or per draw.
struct Program {
  GLuint id = 0;
  GLint u_model = -1, u_rotation = -1, u_view_proj = -1, u_colour = -1, u_tex_origin = -1, u_glare_px = -1, u_lod = -1,
        u_margin = -1;
};

// --- Geometry --------------------------------------------------------------------------------------

struct Vertex {
  float pos[3];
  float normal[3];
  float uv[2];
};

// Ground quad, unit box (centred, side 1) and pad quad (centred, side 1, u along +x, v along -y), as
// triangle lists in one buffer.
struct Meshes {
  std::vector<Vertex> vertices;
  GLint ground_first = 0, ground_count = 0;
  GLint box_first = 0, box_count = 0;
  GLint pad_first = 0, pad_count = 0;
};

Meshes BuildMeshes() {
  Meshes m;
  auto quad = [&](const std::array<float, 3>& c, const std::array<float, 3>& du, const std::array<float, 3>& dv,
                  const std::array<float, 3>& n) {
    // Corners c, c + du, c + du + dv, c + dv with uv (0, 1), (1, 1), (1, 0), (0, 0): v = 0 at +dv.
    auto corner = [&](float a, float b, float u, float v) {
      Vertex vx;
      for (int i = 0; i < 3; ++i) {
        vx.pos[i] = c[i] + a * du[i] + b * dv[i];
        vx.normal[i] = n[i];
      }
      vx.uv[0] = u;
      vx.uv[1] = v;
      return vx;
    };
    const Vertex p00 = corner(0, 0, 0, 1), p10 = corner(1, 0, 1, 1), p11 = corner(1, 1, 1, 0), p01 = corner(0, 1, 0, 0);
    for (const Vertex& v : {p00, p10, p11, p00, p11, p01}) m.vertices.push_back(v);
  };
  m.ground_first = static_cast<GLint>(m.vertices.size());
  quad({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 1});
  m.ground_count = static_cast<GLint>(m.vertices.size()) - m.ground_first;
  m.box_first = static_cast<GLint>(m.vertices.size());
  const float h = 0.5f;
  quad({-h, -h, h}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});    // top
  quad({-h, h, -h}, {1, 0, 0}, {0, -1, 0}, {0, 0, -1});  // bottom
  quad({h, -h, -h}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0});    // +x
  quad({-h, h, -h}, {0, -1, 0}, {0, 0, 1}, {-1, 0, 0});  // -x
  quad({-h, h, -h}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0});    // +y
  quad({h, -h, -h}, {-1, 0, 0}, {0, 0, 1}, {0, -1, 0});  // -y
  m.box_count = static_cast<GLint>(m.vertices.size()) - m.box_first;
  m.pad_first = static_cast<GLint>(m.vertices.size());
  quad({-h, -h, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  m.pad_count = static_cast<GLint>(m.vertices.size()) - m.pad_first;
  return m;
}

GLuint UploadTexture(const cv::Mat& rgba, GLint wrap, GLint min_filter) {
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, rgba.cols, rgba.rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, min_filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  CheckGl("Renderer: texture upload");
  return tex;
}

// --- Small helpers ---------------------------------------------------------------------------------

using Mat4f = Eigen::Matrix<float, 4, 4, Eigen::ColMajor>;

std::uint64_t Fnv1a(std::uint64_t h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001B3ull;
  return h;
}

}  // namespace

// cv::remap's source for an output pixel that images nothing: outside every render, so it reads the
// constant border (black).
constexpr short kNotImaged = -64;

struct Renderer::Impl {
  EglContext* context = nullptr;
  engine::CameraSpec camera;
  Appearance appearance;

  // The undistorted render: the camera's intrinsics, shifted by the margin that the distortion needs.
  int render_w = 0, render_h = 0, margin_left = 0, margin_top = 0;
  bool distorted = false;
  cv::Mat map1, map2;  // cv::remap's fixed-point maps: output pixel -> render pixel

  // GL objects.
  GLuint fbo = 0, colour_rb = 0, depth_rb = 0, vao = 0, vbo = 0, ground_tex = 0, pad_tex = 0;
  Program solid, ground, pad;
  Meshes meshes;
  std::string pad_key;
  double pad_texel = 0.0;  // [m] the pad texture's texel

  // Frame buffers, reused (see Output()).
  cv::Mat read_rgba;  // glReadPixels' target
  cv::Mat read_buf;   // the undistorted render (BGR)
  cv::Mat stage;      // before the blur
  cv::Mat blur_part;  // the blur of a part of stage
  cv::Mat output;
  // Gaussian noise, (h + margin) x (w + margin), drawn once: its positive and negative parts as
  // 8-bit images (two saturating 8-bit passes are ~8x faster than one 16-bit signed add).
  cv::Mat noise_plus, noise_minus;

  void Validate() const {
    auto require = [](bool ok, const std::string& what) {
      if (!ok) throw std::invalid_argument("Renderer: camera." + what);
    };
    require(camera.width > 0 && camera.width <= 8192,
            "width (" + std::to_string(camera.width) + ") must be in (0, 8192]");
    require(camera.height > 0 && camera.height <= 8192,
            "height (" + std::to_string(camera.height) + ") must be in (0, 8192]");
    require(std::isfinite(camera.fx) && camera.fx > 0, "fx (" + std::to_string(camera.fx) + ") must be > 0");
    require(std::isfinite(camera.fy) && camera.fy > 0, "fy (" + std::to_string(camera.fy) + ") must be > 0");
    require(std::isfinite(camera.cx) && std::isfinite(camera.cy), "cx, cy must be finite");
    for (double d : camera.distortion) require(std::isfinite(d), "distortion must be finite");
  }

  // For each output pixel, the undistorted pixel it images (cv::undistortPoints), the render margins
  // that hold them all, and the remap tables. A pixel beyond the distortion's fold
  // (engine::CameraModel::FoldRadius) images nothing: black, as the oracle sees nothing there.
  void BuildDistortionMaps() {
    const int w = camera.width, h = camera.height;
    const engine::CameraModel model(camera);
    distorted = model.distorted();
    render_w = w;
    render_h = h;
    margin_left = margin_top = 0;
    if (!distorted) return;
    const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    const cv::Mat D(1, 5, CV_64F, const_cast<double*>(camera.distortion.data()));
    cv::Mat pts(w * h, 1, CV_32FC2);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) pts.at<cv::Vec2f>(v * w + u) = cv::Vec2f(float(u), float(v));
    cv::Mat und;
    // 20 iterations: 2e-5 px worst residual for k1 = -0.1, k2 = 0.02 at 640x480 (5, the default: 6e-4 px).
    cv::undistortPoints(pts, und, K, D, cv::noArray(), K,
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-10));
    // Imaged: the output pixel lies inside the largest distorted radius and its source inside the fold.
    const double rd_fold = model.DistortedFoldRadius(), r_fold = model.FoldRadius();
    std::vector<char> imaged(static_cast<size_t>(w) * h, 1);
    if (std::isfinite(r_fold)) {
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const cv::Vec2f p = und.at<cv::Vec2f>(v * w + u);
          const double xd = (u - camera.cx) / camera.fx, yd = (v - camera.cy) / camera.fy;
          const double xn = (p[0] - camera.cx) / camera.fx, yn = (p[1] - camera.cy) / camera.fy;
          imaged[v * w + u] = std::hypot(xd, yd) < rd_fold && std::hypot(xn, yn) < r_fold;
        }
    }
    double min_x = 0, max_x = w - 1, min_y = 0, max_y = h - 1;
    for (int i = 0; i < w * h; ++i) {
      if (!imaged[i]) continue;
      const cv::Vec2f p = und.at<cv::Vec2f>(i);
      min_x = std::min(min_x, double(p[0]));
      max_x = std::max(max_x, double(p[0]));
      min_y = std::min(min_y, double(p[1]));
      max_y = std::max(max_y, double(p[1]));
    }
    // One pixel beyond the farthest sample for bilinear interpolation; at most the image size each side.
    auto margin = [](double beyond, int limit) { return std::clamp(int(std::ceil(beyond)) + 1, 0, limit); };
    margin_left = margin(-min_x, w);
    margin_top = margin(-min_y, h);
    render_w = w + margin_left + margin(max_x - (w - 1), w);
    render_h = h + margin_top + margin(max_y - (h - 1), h);
    cv::Mat map_xy(h, w, CV_32FC2);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const cv::Vec2f p = und.at<cv::Vec2f>(v * w + u);
        map_xy.at<cv::Vec2f>(v, u) = imaged[v * w + u] ? cv::Vec2f(p[0] + float(margin_left), p[1] + float(margin_top))
                                                       : cv::Vec2f(kNotImaged, kNotImaged);
      }
    cv::convertMaps(map_xy, cv::noArray(), map1, map2, CV_16SC2);
  }

  // Compiles one surface kind's program and sets its constant uniforms.
  Program MakeProgram(const char* mode) {
    std::string defines = std::string("#define ") + mode + "\n";
    if (appearance.haze > 0) defines += "#define HAZE\n";
    if (appearance.glare > 0) defines += "#define GLARE\n";
    Program p;
    p.id = LinkProgram(defines);
    auto loc = [&](const char* name) { return glGetUniformLocation(p.id, name); };
    p.u_model = loc("u_model");
    p.u_rotation = loc("u_rotation");
    p.u_view_proj = loc("u_view_proj");
    p.u_colour = loc("u_colour");
    p.u_tex_origin = loc("u_tex_origin");
    p.u_glare_px = loc("u_glare_px");
    p.u_lod = loc("u_lod");
    p.u_margin = loc("u_margin");
    glUseProgram(p.id);
    glUniform1i(loc("u_texture"), 0);
    glUniform1f(loc("u_tile"), float(kGroundTile));
    Eigen::Vector3d sun = appearance.sun_direction_W;
    sun = sun.norm() > 0 ? sun.normalized() : Eigen::Vector3d::UnitZ();
    glUniform3f(loc("u_sun"), float(sun.x()), float(sun.y()), float(sun.z()));
    glUniform1f(loc("u_light"), float(appearance.light_intensity));
    glUniform1f(loc("u_ambient"), float(kAmbientLight));
    glUniform1f(loc("u_haze"), float(std::max(0.0, appearance.haze) / kHazeDistance));
    glUniform3f(loc("u_fog"), kFogColour[0], kFogColour[1], kFogColour[2]);
    glUniform1f(loc("u_glare"), float(std::max(0.0, appearance.glare)));
    glUniform1f(loc("u_glare_radius"), float(kGlareRadiusShare * std::max(camera.width, camera.height)));
    CheckGl(("Renderer: program " + std::string(mode)).c_str());
    return p;
  }

  GLuint MakeRenderbuffer(GLenum format) {
    GLuint rb = 0;
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorage(GL_RENDERBUFFER, format, render_w, render_h);
    CheckGl("Renderer: glRenderbufferStorage");
    return rb;
  }

  static void RequireComplete(const char* what) {
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "0x%04X", status);
      throw std::runtime_error(std::string("Renderer: ") + what + " incomplete: status " + buf);
    }
  }

  void InitGl() {
    // Framebuffer: RGBA8 colour and 24-bit depth of the undistorted render's size. (No multisampling:
    // llvmpipe's 4x resolve alone costs ~5 ms at 640x480.)
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    colour_rb = MakeRenderbuffer(GL_RGBA8);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
    depth_rb = MakeRenderbuffer(GL_DEPTH_COMPONENT24);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    CheckGl("Renderer: framebuffer");
    RequireComplete("framebuffer");

    meshes = BuildMeshes();
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(meshes.vertices.size() * sizeof(Vertex)), meshes.vertices.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, pos)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, uv)));
    CheckGl("Renderer: vertex buffer");

    glActiveTexture(GL_TEXTURE0);
    // Ground: the nearest mip level, bilinear (that level alone is bound per frame); the pad: trilinear.
    ground_tex = UploadTexture(BuildGroundTexture(appearance.ground, appearance.seed), GL_REPEAT,
                               GL_LINEAR);  // one level bound per frame (DrawScene)
    solid = MakeProgram("MODE_SOLID");
    ground = MakeProgram("MODE_GROUND");
    pad = MakeProgram("MODE_PAD");

    // Fixed state.
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_CULL_FACE);  // the OpenCV-style projection mirrors the winding; nothing needs culling
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    const float light = float(appearance.light_intensity);
    glClearColor(std::min(1.0f, kFogColour[0] * light), std::min(1.0f, kFogColour[1] * light),
                 std::min(1.0f, kFogColour[2] * light), 1.0f);
    CheckGl("Renderer: state");
  }

  void ReleaseGl() {
    for (GLuint* tex : {&pad_tex, &ground_tex})
      if (*tex) glDeleteTextures(1, tex);
    if (vbo) glDeleteBuffers(1, &vbo);
    if (vao) glDeleteVertexArrays(1, &vao);
    for (Program* p : {&solid, &ground, &pad})
      if (p->id) glDeleteProgram(p->id);
    for (GLuint* rb : {&depth_rb, &colour_rb})
      if (*rb) glDeleteRenderbuffers(1, rb);
    if (fbo) glDeleteFramebuffers(1, &fbo);
    pad_tex = ground_tex = vbo = vao = depth_rb = colour_rb = fbo = 0;
    solid = ground = pad = Program{};
  }

  void EnsurePadTexture(const engine::PadSpec& pad) {
    const std::string key = PadKey(pad);
    if (pad_tex != 0 && key == pad_key) return;
    const cv::Mat rgba = BuildPadTexture(pad);  // throws before anything changes
    if (pad_tex) glDeleteTextures(1, &pad_tex);
    pad_tex = 0;
    pad_tex = UploadTexture(rgba, GL_CLAMP_TO_EDGE, GL_LINEAR_MIPMAP_LINEAR);
    pad_key = key;
    pad_texel = pad.size / rgba.cols;
  }

  // The output Mat to write: reused unless the caller still holds the last frame we returned.
  cv::Mat& Output() {
    if (output.empty() || output.u == nullptr || output.u->refcount > 1)
      output = cv::Mat(camera.height, camera.width, CV_8UC3);
    return output;
  }

  // The mip level for a surface `distance` [m] ahead along the optical axis with texels of `texel` [m]:
  // log2 of texels per pixel, the smaller focal length deciding.
  double MipLevel(double distance, double texel) const {
    const double per_pixel = std::max(distance, kNear) / std::min(camera.fx, camera.fy) / texel;
    return std::max(0.0, std::log2(per_pixel));
  }

  // OpenCV pinhole -> GL clip coordinates, for the render's intrinsics (fx, fy, cx + margin_left,
  // cy + margin_top), in the camera frame I (x right, y down, z forward). See docs/render.md.
  Mat4f Projection() const {
    const double w = render_w, h = render_h;
    const double cx = camera.cx + margin_left, cy = camera.cy + margin_top;
    Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
    P(0, 0) = 2.0 * camera.fx / w;
    P(0, 2) = 2.0 * (cx + 0.5) / w - 1.0;
    P(1, 1) = 2.0 * camera.fy / h;
    P(1, 2) = 2.0 * (cy + 0.5) / h - 1.0;
    P(2, 2) = (kFar + kNear) / (kFar - kNear);
    P(2, 3) = -2.0 * kFar * kNear / (kFar - kNear);
    P(3, 2) = 1.0;
    return P.cast<float>();
  }

  void SetModel(const Program& p, const Eigen::Affine3d& model, const Eigen::Matrix3d& rotation) {
    const Mat4f m = model.matrix().cast<float>();
    const Eigen::Matrix3f r = rotation.cast<float>();
    glUniformMatrix4fv(p.u_model, 1, GL_FALSE, m.data());
    glUniformMatrix3fv(p.u_rotation, 1, GL_FALSE, r.data());
  }

  // Per-frame uniforms of one program.
  void UseProgram(const Program& p, const Mat4f& view_proj, const Eigen::Vector2f& glare_px,
                  const Eigen::Vector2f& tex_origin) {
    glUseProgram(p.id);
    glUniformMatrix4fv(p.u_view_proj, 1, GL_FALSE, view_proj.data());
    glUniform2f(p.u_glare_px, glare_px.x(), glare_px.y());
    glUniform2f(p.u_tex_origin, tex_origin.x(), tex_origin.y());
  }

  // A box of size (model axes) centred at centre_C in the deck frame (origin deck_rel, axes R),
  // turned by yaw_C about the deck's z.
  void DrawBox(const Eigen::Vector3d& deck_rel, const Eigen::Matrix3d& R, const Eigen::Vector3d& centre_C,
               const Eigen::Vector3d& size, const Eigen::Vector3f& colour, double yaw_C = 0.0) {
    const Eigen::AngleAxisd turn(yaw_C, Eigen::Vector3d::UnitZ());
    Eigen::Affine3d m = Eigen::Affine3d::Identity();
    m.translate(deck_rel);
    m.rotate(R);
    m.translate(centre_C);
    m.rotate(turn);
    m.scale(size);
    SetModel(solid, m, R * turn.toRotationMatrix());
    glUniform3f(solid.u_colour, colour.x(), colour.y(), colour.z());
    glDrawArrays(GL_TRIANGLES, meshes.box_first, meshes.box_count);
  }

  // Draws the scene into the render's pixels `draw` (all of them, or a scissored part: each pixel the
  // same either way).
  void DrawScene(const RenderScene& s, const cv::Rect& draw) {
    EnsurePadTexture(s.pad);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, render_w, render_h);
    glBindVertexArray(vao);
    glActiveTexture(GL_TEXTURE0);
    const bool part = draw != cv::Rect(0, 0, render_w, render_h);
    if (part) {
      glEnable(GL_SCISSOR_TEST);
      glScissor(draw.x, draw.y, draw.width, draw.height);  // GL's row 0 is OpenCV's (Read)
    } else {
      glDisable(GL_SCISSOR_TEST);  // set each frame: a frame that threw may have left it on
    }
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    // View: camera-relative W -> camera frame I (R_WI^T), then the OpenCV-matched projection.
    const Eigen::Matrix3d R_WI = engine::CameraModel::CameraToWorld(s.yaw);
    Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
    view.topLeftCorner<3, 3>() = R_WI.transpose();
    const Mat4f view_proj = Projection() * view.cast<float>();

    // Glare: centred where the sun's specular reflection off level ground appears (it may be off-image).
    Eigen::Vector3d sun = appearance.sun_direction_W;
    sun = sun.norm() > 0 ? sun.normalized() : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d ray_I = R_WI.transpose() * Eigen::Vector3d(sun.x(), sun.y(), -sun.z());
    Eigen::Vector2f glare_px(-1e6f, -1e6f);
    if (ray_I.z() > 1e-3)
      glare_px = Eigen::Vector2f(float(camera.fx * ray_I.x() / ray_I.z() + camera.cx + margin_left + 0.5),
                                 float(camera.fy * ray_I.y() / ray_I.z() + camera.cy + margin_top + 0.5));
    // Ground texture coordinates come from W; the camera position modulo the period keeps them small.
    const Eigen::Vector2f tex_origin(float(std::fmod(s.camera_W.x(), kGroundTile)),
                                     float(std::fmod(s.camera_W.y(), kGroundTile)));

    UseProgram(solid, view_proj, glare_px, tex_origin);
    // The carrier, in the deck frame C (origin: deck top centre), the deck first: the depth test then
    // drops the hull and chassis below it before shading (as the ground after them).
    const Eigen::Vector3d deck_rel = s.deck_W - s.camera_W;
    const Eigen::Matrix3d R_WC = s.q_WC.normalized().toRotationMatrix();
    const double L = s.deck_size.x(), B = s.deck_size.y(), t = std::max(1e-3, s.deck_thickness);
    const double height = std::max(0.0, s.deck_W.z());  // deck top above the ground or sea
    using Kind = engine::CarrierSpec::Kind;
    switch (s.carrier) {
      case Kind::kPad: DrawBox(deck_rel, R_WC, {0, 0, -t / 2}, {L, B, t}, {0.22f, 0.24f, 0.27f}); break;
      case Kind::kTruck: {
        DrawBox(deck_rel, R_WC, {0, 0, -t / 2}, {L, B, t}, {0.40f, 0.38f, 0.35f});
        const double chassis = std::max(0.1, height - t - 0.45);
        DrawBox(deck_rel, R_WC, {0, 0, -t - chassis / 2}, {0.95 * L, 0.7 * B, chassis}, {0.10f, 0.10f, 0.11f});
        const double cab_len = std::clamp(0.3 * L, 1.2, 2.2);
        const double cab_bottom = -std::max(0.2, height - 0.45), cab_top = 1.2;
        DrawBox(deck_rel, R_WC, {L / 2 + 0.15 + cab_len / 2, 0, (cab_top + cab_bottom) / 2},
                {cab_len, 0.95 * B, cab_top - cab_bottom}, {0.16f, 0.27f, 0.62f});
        break;
      }
      case Kind::kBoat: {
        const double hull_depth = height - t + 1.0;  // reaches 1 m below the mean sea level
        const double hull_len = 1.15 * L, hull_beam = 1.12 * B;
        const Eigen::Vector3f hull_colour(0.48f, 0.49f, 0.52f);
        DrawBox(deck_rel, R_WC, {0, 0, -t / 2}, {L, B, t}, {0.55f, 0.50f, 0.42f});
        DrawBox(deck_rel, R_WC, {0, 0, -t - hull_depth / 2}, {hull_len, hull_beam, hull_depth}, hull_colour);
        // The bow: a square turned 45 degrees, its point ahead of the hull.
        const double side = hull_beam / std::sqrt(2.0);
        DrawBox(deck_rel, R_WC, {hull_len / 2, 0, -t - hull_depth / 2}, {side, side, hull_depth}, hull_colour,
                M_PI / 4);
        break;
      }
    }

    // Ground (z = 0), centred under the camera: after the carrier, so that the depth test drops the
    // ground hidden under it before shading (llvmpipe tests depth first; near touchdown the deck fills
    // the view). The sea is flat here but the boat rides its waves: in a deep trough the deck's lowest
    // corner falls below z = 0, where the flat sea would cut the deck and the pad off (the sea around
    // the boat is in the trough too), so the sea is drawn below that corner then.
    double ground_z = 0.0;
    if (s.carrier == Kind::kBoat) {
      double lowest = s.deck_W.z();
      for (double x : {-L / 2, L / 2})
        for (double y : {-B / 2, B / 2}) lowest = std::min(lowest, (s.deck_W + R_WC * Eigen::Vector3d(x, y, 0)).z());
      ground_z = std::min(0.0, lowest - kSeaBelowDeck);
    }
    UseProgram(ground, view_proj, glare_px, tex_origin);
    glBindTexture(GL_TEXTURE_2D, ground_tex);
    {
      Eigen::Affine3d m = Eigen::Affine3d::Identity();
      m.translate(Eigen::Vector3d(0, 0, ground_z - s.camera_W.z()));
      m.scale(Eigen::Vector3d(kGroundHalfSize, kGroundHalfSize, 1.0));
      SetModel(ground, m, Eigen::Matrix3d::Identity());
      // The level GL_LINEAR_MIPMAP_NEAREST picks, bound as the texture's only level: llvmpipe then
      // samples one level, not the chain (+16 % render fps), the same image bit for bit. Its rule:
      // the float lod rounded to the nearest level, halves to even (GL's rounds halves down).
      const float lod = float(MipLevel(s.camera_W.z() - ground_z, kGroundTile / kGroundTexSize));
      const int level = std::clamp(int(std::nearbyint(lod)), 0, kGroundTexLevels - 1);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, level);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, level);
      glDrawArrays(GL_TRIANGLES, meshes.ground_first, meshes.ground_count);
    }

    // The pad on the deck top, pulled toward the camera in depth so it never fights the deck, its
    // quad 1.5 px larger each side for the antialiased edge, blended over what is below.
    {
      const Eigen::Vector3d pad_rel = deck_rel + R_WC * Eigen::Vector3d(s.pad.offset.x(), s.pad.offset.y(), 0.0);
      const double distance = std::max((R_WI.transpose() * pad_rel).z(), kNear);
      const double margin_uv = std::min(0.25, 1.5 * distance / std::min(camera.fx, camera.fy) / s.pad.size);
      Eigen::Affine3d m = Eigen::Affine3d::Identity();
      m.translate(pad_rel);
      m.rotate(R_WC);
      m.scale(Eigen::Vector3d(s.pad.size * (1 + 2 * margin_uv), s.pad.size * (1 + 2 * margin_uv), 1.0));
      UseProgram(pad, view_proj, glare_px, tex_origin);
      glBindTexture(GL_TEXTURE_2D, pad_tex);
      SetModel(pad, m, R_WC);
      glUniform1f(pad.u_lod, float(MipLevel(distance, pad_texel)));
      glUniform1f(pad.u_margin, float(margin_uv));
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(-1.0f, -4.0f);
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glDrawArrays(GL_TRIANGLES, meshes.pad_first, meshes.pad_count);
      glDisable(GL_BLEND);
      glDisable(GL_POLYGON_OFFSET_FILL);
    }
    if (part) glDisable(GL_SCISSOR_TEST);
    CheckGl("Renderer::Render: draw");
  }

  // Reads the render's pixels r into the same place of dst (w x h, BGR). The projection draws
  // OpenCV's row 0 into GL's row 0, so the rows come out in OpenCV's order.
  // GL_RGBA then cvtColor: llvmpipe reads RGBA ~0.3 ms faster at 640x480 than it converts to GL_BGR.
  void Read(cv::Mat& dst, int w, int h, const cv::Rect& r) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    read_rgba.create(h, w, CV_8UC4);
    glPixelStorei(GL_PACK_ROW_LENGTH, w);
    glReadPixels(r.x, r.y, r.width, r.height, GL_RGBA, GL_UNSIGNED_BYTE, read_rgba.ptr(r.y, r.x));
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    CheckGl("Renderer: glReadPixels");
    dst.create(h, w, CV_8UC3);
    if (r.area() > 0) cv::cvtColor(read_rgba(r), dst(r), cv::COLOR_RGBA2BGR);
  }

  // The blur's kernel radius [px] (cv::GaussianBlur's for 8-bit images: 3 sigma, rounded).
  int BlurRadius() const {
    if (appearance.blur <= 0) return 0;
    return (static_cast<int>(std::lround(appearance.blur * 3 * 2 + 1)) | 1) / 2;
  }

  // The render's pixels that the output pixels r come from: r itself without distortion, else the
  // bounding box of what cv::remap reads for them (bilinear: each source pixel and the next).
  cv::Rect SourceOf(const cv::Rect& r) const {
    const cv::Rect all(0, 0, render_w, render_h);
    if (!distorted) return r & all;
    int x0 = render_w, y0 = render_h, x1 = -1, y1 = -1;
    for (int v = r.y; v < r.br().y; ++v) {
      const cv::Vec2s* m = map1.ptr<cv::Vec2s>(v);
      for (int u = r.x; u < r.br().x; ++u) {
        if (m[u][0] == kNotImaged) continue;  // black: reads no render pixel
        x0 = std::min<int>(x0, m[u][0]);
        x1 = std::max<int>(x1, m[u][0]);
        y0 = std::min<int>(y0, m[u][1]);
        y1 = std::max<int>(y1, m[u][1]);
      }
    }
    if (x1 < x0) return {};
    return cv::Rect(cv::Point(x0, y0), cv::Point(x1 + 2, y1 + 2)) & all;
  }

  // Reads the frame back, releases *gl (the GL lock: the rest is CPU work), then distorts, blurs and
  // noises it into out: the output pixels `need` (the others are left as they were); `source`, the
  // render's pixels drawn for them (SourceOf need and the blur's reach).
  void PostProcess(const RenderScene& s, cv::Mat& out, std::unique_lock<std::mutex>* gl, const cv::Rect& need,
                   const cv::Rect& blurred, const cv::Rect& source) {
    const bool blur = appearance.blur > 0;
    // Distortion: each output pixel samples the undistorted render where it comes from.
    if (distorted) {
      Read(read_buf, render_w, render_h, source);
      gl->unlock();
      cv::Mat& dst = blur ? stage : out;
      dst.create(camera.height, camera.width, CV_8UC3);
      cv::remap(read_buf, dst(blurred), map1(blurred), map2(blurred), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                cv::Scalar());
    } else {
      Read(blur ? stage : out, camera.width, camera.height, source);
      gl->unlock();
    }
    // The blur of a part: of the pixels around it too (`blurred`), as the whole image's blur takes
    // them, and kept where its kernel reaches no further (reflected at the image's borders alone).
    if (blur) {
      if (blurred == cv::Rect(0, 0, camera.width, camera.height)) {
        cv::GaussianBlur(stage, out, cv::Size(0, 0), appearance.blur, appearance.blur, cv::BORDER_REFLECT);
      } else {
        cv::GaussianBlur(stage(blurred), blur_part, cv::Size(0, 0), appearance.blur, appearance.blur,
                         cv::BORDER_REFLECT | cv::BORDER_ISOLATED);
        blur_part(need - blurred.tl()).copyTo(out(need));
      }
    }
    // Sensor noise: a window of a fixed noise tile at an offset that the scene determines.
    if (appearance.image_noise > 0) {
      if (noise_plus.empty()) {
        cv::Mat noise(camera.height + kNoiseTileMargin, camera.width + kNoiseTileMargin, CV_16SC3);
        cv::RNG rng(appearance.seed * 0x2545F4914F6CDD1Dull + 1);
        rng.fill(noise, cv::RNG::NORMAL, 0.0, appearance.image_noise);
        cv::Mat part;
        cv::max(noise, 0, part);
        part.convertTo(noise_plus, CV_8U);
        cv::min(noise, 0, part);
        part.convertTo(noise_minus, CV_8U, -1.0);
      }
      std::uint64_t h = Fnv1a(0xCBF29CE484222325ull, s.camera_W.data(), 3 * sizeof(double));
      h = Fnv1a(h, &s.yaw, sizeof(double));
      h = Fnv1a(h, s.deck_W.data(), 3 * sizeof(double));
      h = Fnv1a(h, s.q_WC.coeffs().data(), 4 * sizeof(double));
      const int dx = int(h % kNoiseTileMargin), dy = int((h >> 32) % kNoiseTileMargin);
      cv::Mat o = out(need);
      cv::add(o, noise_plus(need + cv::Point(dx, dy)), o);
      cv::subtract(o, noise_minus(need + cv::Point(dx, dy)), o);
    }
  }

  // Draws the output pixels `region` (clipped to the image) into `out`: only what they need is drawn.
  void RenderPart(const RenderScene& s, cv::Mat& out, const cv::Rect& region, std::unique_lock<std::mutex>* gl) {
    const cv::Rect image(0, 0, camera.width, camera.height);
    const cv::Rect need = region & image;
    if (need.area() == 0) return;  // nothing asked for: nothing drawn
    const int reach = BlurRadius();
    const cv::Rect blurred = (need + cv::Size(2 * reach, 2 * reach) - cv::Point(reach, reach)) & image;
    const cv::Rect source = need == image ? cv::Rect(0, 0, render_w, render_h) : SourceOf(blurred);
    DrawScene(s, source);
    PostProcess(s, out, gl, need, blurred, source);
  }
};

Renderer::Renderer(EglContext* context, const engine::CameraSpec& camera, const Appearance& appearance)
    : impl_(std::make_unique<Impl>()) {
  if (context == nullptr) throw std::invalid_argument("Renderer: context is null");
  impl_->context = context;
  impl_->camera = camera;
  impl_->appearance = appearance;
  impl_->Validate();
  impl_->BuildDistortionMaps();
  const std::lock_guard<std::mutex> gl(GlMutex());
  context->MakeCurrent();
  try {
    impl_->InitGl();
  } catch (...) {
    impl_->ReleaseGl();
    throw;
  }
}

Renderer::~Renderer() {
  const std::lock_guard<std::mutex> gl(GlMutex());
  try {
    impl_->context->MakeCurrent();
    impl_->ReleaseGl();
  } catch (const std::exception&) {
    // The context is gone or not ours: the GL objects go with it.
  }
}

cv::Mat Renderer::Render(const RenderScene& scene) {
  return Render(scene, cv::Rect(0, 0, impl_->camera.width, impl_->camera.height));
}

cv::Mat Renderer::Render(const RenderScene& scene, const cv::Rect& region) {
  std::unique_lock<std::mutex> gl(GlMutex());
  impl_->context->MakeCurrent();
  cv::Mat& out = impl_->Output();
  impl_->RenderPart(scene, out, region, &gl);
  return out;
}

cv::Mat Renderer::ClearAndRead() {
  const std::lock_guard<std::mutex> gl(GlMutex());
  impl_->context->MakeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  CheckGl("Renderer::ClearAndRead: glClear");
  cv::Mat& out = impl_->Output();
  impl_->Read(out, impl_->camera.width, impl_->camera.height,
              cv::Rect(0, 0, impl_->camera.width, impl_->camera.height));
  return out;
}

const engine::CameraSpec& Renderer::camera() const { return impl_->camera; }

}  // namespace alight::render
