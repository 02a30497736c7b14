#include "vantage/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "osmesa_api.h"
#include "scene_mesh.h"
#include "tag_pattern.h"
#include "vantage/core/error.h"

namespace vantage::sim {
namespace {

using internal::OsMesaApi;
using internal::SceneMesh;
using internal::TagGeometry;
using internal::Vertex;

// Near clipping plane (m). Depth resolution scales with 1 / near: at 5 cm a 24-bit buffer still
// separates surfaces 0.1 mm apart at 10 m, far finer than the 1 mm tag stand-off.
constexpr double kNear = 0.05;

// The tags' shader. Sampling a tag as nearest-neighbour snaps every cell edge to a pixel
// boundary (libapriltag's corners then came out up to 0.9 px off), and mipmapped linear
// filtering blurs edges by a level-of-detail-dependent amount (the rendered border then sat up
// to 0.11 px off at pitched views). Instead each fragment samples the one-texel-per-cell pattern as
// nearest, except within half a pixel of a cell edge, where it blends the two cells linearly: every
// edge becomes a one-pixel ramp centred exactly on the true edge, what a camera's pixel-area
// integration gives, at any distance and angle. `cell` is the position in cells, `cells` the
// pattern's width in cells. GLSL 1.20, for the compatibility context's fixed-function inputs.
constexpr const char* kTagVertexShader = R"(#version 120
uniform float cells;
varying vec2 cell;
void main() {
  gl_Position = ftransform();
  gl_FrontColor = gl_Color;
  cell = gl_MultiTexCoord0.st * cells;
}
)";
constexpr const char* kTagFragmentShader = R"(#version 120
uniform sampler2D pattern;
uniform float cells;
varying vec2 cell;
void main() {
  vec2 seam = floor(cell + 0.5);
  // Cells per pixel across each family of edges (along the edge normal in the image).
  vec2 extent = vec2(length(vec2(dFdx(cell.x), dFdy(cell.x))),
                     length(vec2(dFdx(cell.y), dFdy(cell.y))));
  vec2 p = seam + clamp((cell - seam) / max(extent, vec2(1e-6)), -0.5, 0.5);
  gl_FragColor = texture2D(pattern, p / cells) * gl_Color;
}
)";

// The shader of floors, walls and obstacles: a checkerboard of 0.5 m squares (in surface
// coordinates of kSurfaceTile m), so image motion shows. Computed, not textured: llvmpipe samples
// textures slowly (a mipmapped full-screen plane cost 2.5 ms, this 0.8 ms), and the checker is
// box-filtered over the pixel's footprint exactly, so distant floor fades to grey instead of
// shimmering. Squares no smaller: each is a candidate quad for a tag detector, and 0.25 m
// squares, or an added 0.125 m checker, made libapriltag 1.6x or 2.5x slower on the same view.
constexpr const char* kSurfaceVertexShader = R"(#version 120
varying vec2 p;
void main() {
  gl_Position = ftransform();
  gl_FrontColor = gl_Color;
  p = gl_MultiTexCoord0.st;
}
)";
constexpr const char* kSurfaceFragmentShader = R"(#version 120
varying vec2 p;
// The mean over the pixel's footprint of a checkerboard of unit squares (1 on odd squares).
float Checker(vec2 q) {
  vec2 w = fwidth(q) + 1e-4;
  vec2 i = 2.0 * (abs(fract((q - 0.5 * w) * 0.5) - 0.5) -
                  abs(fract((q + 0.5 * w) * 0.5) - 0.5)) / w;
  return 0.5 - 0.5 * i.x * i.y;
}
void main() {
  gl_FragColor = vec4(gl_Color.rgb * (0.62 + 0.38 * Checker(p * 4.0)), 1.0);
}
)";

// The clear colour above the walls (linear RGB).
constexpr float kSky[3] = {0.62f, 0.70f, 0.80f};

// The clip-space projection of OpenCV camera coordinates (x right, y down, z forward) with
// GL's pixel centres at half-integers: window x = fx X/Z + cx + 0.5, so pixel u's centre is at
// u in the pinhole model, and window y likewise with v, so image row 0 is GL row 0 (the first
// row in OSMesa's buffer) and the image comes out upright with no flip. Depth maps [near, far]
// to [-1, 1]. Column-major for glLoadMatrixd.
Eigen::Matrix4d Projection(const CameraIntrinsics& k, double near, double far) {
  const double w = k.width, h = k.height;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * k.fx / w;
  p(0, 2) = 2.0 * (k.cx + 0.5) / w - 1.0;
  p(1, 1) = 2.0 * k.fy / h;
  p(1, 2) = 2.0 * (k.cy + 0.5) / h - 1.0;
  p(2, 2) = (far + near) / (far - near);
  p(2, 3) = -2.0 * far * near / (far - near);
  p(3, 2) = 1.0;
  return p;
}

// A far plane just beyond everything in the scene, for the best depth resolution.
double FarPlane(const RenderScene& scene, const Eigen::Vector3d& p_WC) {
  double top = scene.wall_height;
  for (const Obstacle& obstacle : scene.region.obstacles) top = std::max(top, obstacle.height);
  double far = 1.0;
  auto reach = [&](const Vector2& p, double z) {
    far = std::max(far, (Eigen::Vector3d(p.x(), p.y(), z) - p_WC).norm());
  };
  for (const Vector2& p : scene.region.boundary.vertices) {
    reach(p, 0.0);
    reach(p, top);
  }
  for (const RenderTarget& target : scene.targets) {
    const double extent = std::hypot(target.body.length, target.body.width) + target.body.height;
    far = std::max(far, (target.X_WG.translation() - p_WC).norm() + extent);
  }
  return 1.01 * far + 1.0;
}

GLuint CompileShader(const OsMesaApi& gl, GLenum kind, const char* source) {
  const GLuint shader = gl.CreateShader(kind);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[1024] = "";
    gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
    gl.DeleteShader(shader);
    VANTAGE_THROW_UNLESS(ok == GL_TRUE,
                         "OSMesa: " << gl.library << " cannot compile a GLSL 1.20 shader: " << log);
  }
  return shader;
}

GLuint LinkProgram(const OsMesaApi& gl, const char* vertex_source, const char* fragment_source) {
  const GLuint vertex = CompileShader(gl, GL_VERTEX_SHADER, vertex_source);
  const GLuint fragment = CompileShader(gl, GL_FRAGMENT_SHADER, fragment_source);
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vertex);
  gl.AttachShader(program, fragment);
  gl.LinkProgram(program);
  gl.DeleteShader(vertex);  // freed with the program
  gl.DeleteShader(fragment);
  GLint ok = GL_FALSE;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[1024] = "";
    gl.GetProgramInfoLog(program, sizeof(log), nullptr, log);
    gl.DeleteProgram(program);
    VANTAGE_THROW_UNLESS(ok == GL_TRUE,
                         "OSMesa: " << gl.library << " cannot link a GLSL program: " << log);
  }
  return program;
}

void Draw(const OsMesaApi& gl, const std::vector<Vertex>& vertices) {
  if (vertices.empty()) return;
  gl.InterleavedArrays(GL_T2F_C4UB_V3F, 0, vertices.data());
  gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size()));
}

// Held while a context is made and while a renderer draws its first frames of each kind (with
// tags, without): llvmpipe compiles its shader variants with LLVM then, and ThreadSanitizer saw
// two threads race inside LLVM doing so. Later frames reuse the compiled variants and run in
// parallel.
std::mutex& SetupLock() {
  static std::mutex lock;
  return lock;
}

}  // namespace

struct Renderer::Impl {
  struct TagTexture {
    GLuint texture = 0;
    TagGeometry geometry;
  };

  const OsMesaApi* gl = nullptr;
  CameraIntrinsics intrinsics;
  OSMesaContext context = nullptr;
  // OSMesa's colour buffer, BGRA. Ours for the renderer's life: OSMesa keeps writing to the
  // buffer it was last bound to, so it must outlive every binding.
  std::vector<std::uint32_t> buffer;
  GLuint surface_program = 0;
  GLuint tag_program = 0;
  GLint tag_cells_uniform = -1;
  std::map<std::pair<std::string, int>, TagTexture> tag_textures;
  bool drawn_with_tags = false;     // a frame with tags has been drawn (its variants compiled)
  bool drawn_without_tags = false;  // likewise without

  // Binds the context to the buffer for one call and unbinds it afterwards, so a renderer never
  // stays current: destroying it, or it moving to another thread, leaves no dangling binding.
  class Binding {
   public:
    explicit Binding(Impl& impl) : gl_(*impl.gl) {
      const bool bound = gl_.MakeCurrent(impl.context, impl.buffer.data(), GL_UNSIGNED_BYTE,
                                         impl.intrinsics.width, impl.intrinsics.height);
      VANTAGE_THROW_UNLESS(bound, "OSMesa: cannot bind a " << impl.intrinsics.width << " x "
                                                           << impl.intrinsics.height
                                                           << " colour buffer (OSMesaMakeCurrent)");
    }
    ~Binding() { gl_.MakeCurrent(nullptr, nullptr, 0, 0, 0); }
    Binding(const Binding&) = delete;
    Binding& operator=(const Binding&) = delete;

   private:
    const OsMesaApi& gl_;
  };

  ~Impl() {
    if (context == nullptr) return;
    // Not through Binding: a destructor must not throw, and if binding fails the textures go
    // with the context anyway.
    if (gl->MakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, intrinsics.width,
                        intrinsics.height)) {
      if (surface_program != 0) gl->DeleteProgram(surface_program);
      if (tag_program != 0) gl->DeleteProgram(tag_program);
      for (const auto& entry : tag_textures) gl->DeleteTextures(1, &entry.second.texture);
      gl->MakeCurrent(nullptr, nullptr, 0, 0, 0);
    }
    gl->DestroyContext(context);
  }

  const TagTexture& FetchTag(const std::string& family, int id) {
    const auto key = std::make_pair(family, id);
    auto found = tag_textures.find(key);
    if (found != tag_textures.end()) return found->second;
    const internal::TagPattern pattern = internal::MakeTagPattern(family, id);
    TagTexture entry;
    entry.geometry = {pattern.total_width, pattern.width_at_border};
    gl->GenTextures(1, &entry.texture);
    gl->BindTexture(GL_TEXTURE_2D, entry.texture);
    // One texel per cell; the shader turns linear sampling into nearest with a one-pixel
    // anti-aliased edge, so no finer texture and no mipmaps are needed.
    gl->TexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE8, pattern.cells.cols, pattern.cells.rows, 0,
                   GL_LUMINANCE, GL_UNSIGNED_BYTE, pattern.cells.data);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return tag_textures.emplace(key, entry).first->second;
  }

  // The scene's meshes: nearest first (bodies, tags, then obstacles, walls, floor), so early
  // depth tests discard most of the large surfaces behind the targets before they are shaded.
  void DrawMesh(const SceneMesh& mesh) {
    Draw(*gl, mesh.bodies);
    if (!mesh.tags.empty()) {
      gl->UseProgram(tag_program);
      for (const internal::TagQuad& quad : mesh.tags) {
        const TagTexture& tag = FetchTag(quad.family, quad.id);
        gl->BindTexture(GL_TEXTURE_2D, tag.texture);
        gl->Uniform1f(tag_cells_uniform, static_cast<float>(tag.geometry.total_width));
        gl->InterleavedArrays(GL_T2F_C4UB_V3F, 0, quad.vertices.data());
        gl->DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(quad.vertices.size()));
      }
      gl->UseProgram(0);
    }
    gl->UseProgram(surface_program);
    Draw(*gl, mesh.surfaces);
    gl->UseProgram(0);
  }
};

Renderer::Renderer(const CameraIntrinsics& intrinsics) : impl_(std::make_unique<Impl>()) {
  ValidateIntrinsics(intrinsics, "renderer camera");
  const std::lock_guard<std::mutex> setup(SetupLock());
  impl_->gl = &internal::LoadOsMesa();
  const OsMesaApi& gl = *impl_->gl;
  impl_->intrinsics = intrinsics;
  impl_->buffer.assign(static_cast<size_t>(intrinsics.width) * intrinsics.height, 0u);
  impl_->context = gl.CreateContextExt(OSMESA_BGRA, 24, 0, 0, nullptr);
  VANTAGE_THROW_UNLESS(impl_->context != nullptr,
                       "OSMesa: cannot create an off-screen GL context with " << gl.library);

  Impl::Binding binding(*impl_);
  // State that never changes. Colours are lit on the CPU (scene_mesh.cc), so GL lighting stays
  // off: bodies draw with the fixed-function pipeline's vertex colours, surfaces and tags with
  // their shaders.
  gl.Viewport(0, 0, intrinsics.width, intrinsics.height);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.Disable(GL_DITHER);
  gl.Disable(GL_LIGHTING);
  // Every face is wound counter-clockwise seen from outside (scene_mesh.h); the projection
  // mirrors window y relative to GL's convention, so those faces arrive clockwise.
  gl.Enable(GL_CULL_FACE);
  gl.CullFace(GL_BACK);
  gl.FrontFace(GL_CW);
  gl.ShadeModel(GL_SMOOTH);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.ClearColor(kSky[0], kSky[1], kSky[2], 1.0f);

  impl_->surface_program = LinkProgram(gl, kSurfaceVertexShader, kSurfaceFragmentShader);
  impl_->tag_program = LinkProgram(gl, kTagVertexShader, kTagFragmentShader);
  gl.UseProgram(impl_->tag_program);
  gl.Uniform1i(gl.GetUniformLocation(impl_->tag_program, "pattern"), 0);  // texture unit 0
  impl_->tag_cells_uniform = gl.GetUniformLocation(impl_->tag_program, "cells");
  gl.UseProgram(0);
  VANTAGE_THROW_UNLESS(gl.GetError() == GL_NO_ERROR && impl_->tag_cells_uniform >= 0,
                       "OSMesa: GL error while setting up the renderer with " << gl.library);
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const CameraIntrinsics& Renderer::intrinsics() const {
  VANTAGE_DEMAND(impl_ != nullptr);
  return impl_->intrinsics;
}

cv::Mat Renderer::Render(const RenderScene& scene, const Eigen::Isometry3d& X_WC, bool rgb) {
  VANTAGE_DEMAND(impl_ != nullptr);
  const CameraIntrinsics& k = impl_->intrinsics;
  return RenderRegions(scene, X_WC, {cv::Rect(0, 0, k.width, k.height)}, rgb);
}

cv::Mat Renderer::RenderRegions(const RenderScene& scene, const Eigen::Isometry3d& X_WC,
                                const std::vector<cv::Rect>& regions, bool rgb) {
  VANTAGE_DEMAND(impl_ != nullptr);
  VANTAGE_THROW_UNLESS(X_WC.matrix().allFinite(), "Render: camera pose X_WC is not finite");
  Impl& impl = *impl_;
  const OsMesaApi& gl = *impl.gl;
  const CameraIntrinsics& k = impl.intrinsics;
  const cv::Rect image_rect(0, 0, k.width, k.height);
  std::vector<cv::Rect> clipped;
  for (const cv::Rect& r : regions) {
    const cv::Rect c = r & image_rect;
    if (!c.empty()) clipped.push_back(c);
  }
  const bool whole = clipped.size() == 1 && clipped.front() == image_rect;

  const bool with_tags = [&] {
    for (const RenderTarget& t : scene.targets)
      if (!t.body.tags.empty()) return true;
    return false;
  }();
  bool& drawn = with_tags ? impl.drawn_with_tags : impl.drawn_without_tags;
  std::unique_lock<std::mutex> setup(SetupLock(), std::defer_lock);
  if (!drawn) setup.lock();
  drawn = true;
  Impl::Binding binding(impl);
  const SceneMesh mesh = internal::BuildSceneMesh(
      scene,
      [&impl](const std::string& family, int id) { return impl.FetchTag(family, id).geometry; });

  const Eigen::Matrix4d projection = Projection(k, kNear, FarPlane(scene, X_WC.translation()));
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadMatrixd(projection.data());
  const Eigen::Matrix4d X_CW = X_WC.inverse().matrix();
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadMatrixd(X_CW.data());
  if (!whole) gl.Enable(GL_SCISSOR_TEST);
  for (const cv::Rect& r : clipped) {
    // Image row v is GL window row v (Projection), so the rectangle needs no flip.
    if (!whole) gl.Scissor(r.x, r.y, r.width, r.height);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    impl.DrawMesh(mesh);
  }
  if (!whole) gl.Disable(GL_SCISSOR_TEST);
  // OSMesa copies the rendering into the buffer only when the frame is finished.
  gl.Finish();
  VANTAGE_DEMAND(gl.GetError() == GL_NO_ERROR);

  const cv::Mat bgra(k.height, k.width, CV_8UC4, impl.buffer.data());
  const int code = rgb ? cv::COLOR_BGRA2BGR : cv::COLOR_BGRA2GRAY;
  cv::Mat image;
  if (whole) {
    cv::cvtColor(bgra, image, code);
    return image;
  }
  image = cv::Mat::zeros(k.height, k.width, rgb ? CV_8UC3 : CV_8UC1);
  for (const cv::Rect& r : clipped) {
    cv::Mat out = image(r);
    cv::cvtColor(bgra(r), out, code);  // in place: `out` has the type and size cvtColor makes
  }
  return image;
}

}  // namespace vantage::sim
