// Rendering cost: one 640 x 480 view of a hallway (region (-8, -2)-(10, 4), two
// targets, four obstacles), the eight views of one step (eight cameras along y = 3), and the
// floor of what any frame can cost, a bare OSMesa clear + glReadPixels of the same size, in the
// same run. Prints the ratio of one view to that floor (goal: within 2x). Also times libapriltag
// (tag36h11, one thread, decimate 1) on the rendered frame, for reference.

#include <GL/osmesa.h>
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <cmath>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench_scene.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"

namespace vantage::sim {
namespace {

RenderScene Hallway() {
  RenderScene scene;
  scene.region = bench::HallwayRegion();
  scene.wall_height = 2.5;
  scene.targets.push_back({1, TargetPose(Pose2{1.0, 0.3, M_PI / 2 - 0.2}), bench::Person().body});
  scene.targets.push_back({2, TargetPose(Pose2{2.9, -0.2, M_PI / 2 + 0.4}), bench::Cart().body});
  return scene;
}

// The camera of the single-view benchmark: both targets and three obstacles in view.
Eigen::Isometry3d ViewCamera() { return CameraPose(Pose2{1.8, 3.0, -M_PI / 2}, 0.0, 0.5); }

// Eight cameras along y = 3, each looking at the middle of the two targets.
std::vector<Eigen::Isometry3d> StepCameras() {
  std::vector<Eigen::Isometry3d> cameras;
  const Vector2 aim(1.95, 0.05);
  for (int i = 0; i < 8; ++i) {
    const Vector2 p(-7.0 + 2.2 * i, 3.0);
    const Vector2 d = aim - p;
    cameras.push_back(CameraPose(Pose2{p.x(), p.y(), std::atan2(d.y(), d.x())}, 0.0, 0.5));
  }
  return cameras;
}

Renderer& SharedRenderer() {
  static Renderer* renderer = new Renderer(CameraIntrinsics{});
  return *renderer;
}

void BM_RenderOneView(benchmark::State& state) {
  const bool rgb = state.range(0) != 0;
  state.SetLabel(rgb ? "bgr" : "grey");
  const RenderScene scene = Hallway();
  const Eigen::Isometry3d X_WC = ViewCamera();
  Renderer& renderer = SharedRenderer();
  for (auto _ : state) benchmark::DoNotOptimize(renderer.Render(scene, X_WC, rgb));
}
BENCHMARK(BM_RenderOneView)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The same view rendered only around its two targets' tags, as a tracking camera's search asks
// (Renderer::RenderRegions): `range(0)` px regions square, one per target.
void BM_RenderTwoRegions(benchmark::State& state) {
  const RenderScene scene = Hallway();
  const Eigen::Isometry3d X_WC = ViewCamera();
  Renderer& renderer = SharedRenderer();
  const int side = static_cast<int>(state.range(0));
  const std::vector<cv::Rect> regions = {cv::Rect(200, 150, side, side),
                                         cv::Rect(380, 170, side, side)};
  for (auto _ : state) benchmark::DoNotOptimize(renderer.RenderRegions(scene, X_WC, regions));
}
BENCHMARK(BM_RenderTwoRegions)->Arg(8)->Arg(80)->Arg(160)->Unit(benchmark::kMillisecond);

void BM_RenderEightViews(benchmark::State& state) {
  const RenderScene scene = Hallway();
  const std::vector<Eigen::Isometry3d> cameras = StepCameras();
  Renderer& renderer = SharedRenderer();
  for (auto _ : state) {
    for (const Eigen::Isometry3d& X_WC : cameras) {
      benchmark::DoNotOptimize(renderer.Render(scene, X_WC));
    }
  }
  state.counters["views/s"] =
      benchmark::Counter(8.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderEightViews)->Unit(benchmark::kMillisecond);

// OSMesa's own entry points: the gl* symbols the linker finds first may be glvnd's
// libOpenGL (pulled in by other libraries), which knows nothing of an OSMesa context and does
// nothing.
struct OsMesaGl {
  template <typename F>
  static F Get(const char* name) {
    return reinterpret_cast<F>(OSMesaGetProcAddress(name));
  }
  void (*PixelStorei)(GLenum, GLint) = Get<void (*)(GLenum, GLint)>("glPixelStorei");
  void (*ClearColor)(GLfloat, GLfloat, GLfloat,
                     GLfloat) = Get<void (*)(GLfloat, GLfloat, GLfloat, GLfloat)>("glClearColor");
  void (*Clear)(GLbitfield) = Get<void (*)(GLbitfield)>("glClear");
  void (*ReadPixels)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*) =
      Get<void (*)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*)>("glReadPixels");
  void (*Enable)(GLenum) = Get<void (*)(GLenum)>("glEnable");
  void (*Begin)(GLenum) = Get<void (*)(GLenum)>("glBegin");
  void (*End)() = Get<void (*)()>("glEnd");
  void (*Color3f)(GLfloat, GLfloat,
                  GLfloat) = Get<void (*)(GLfloat, GLfloat, GLfloat)>("glColor3f");
  void (*Vertex3f)(GLfloat, GLfloat,
                   GLfloat) = Get<void (*)(GLfloat, GLfloat, GLfloat)>("glVertex3f");
};

// The floor: an OSMesa context of the renderer's format and size that only clears and reads
// back. Linked directly; the renderer loads the same library, so both share one llvmpipe.
void BM_OsMesaClearRead(benchmark::State& state) {
  SharedRenderer();  // loads OSMesa first, with the renderer's LP_NUM_THREADS
  const int width = 640, height = 480;
  OSMesaContext context = OSMesaCreateContextExt(OSMESA_BGRA, 24, 0, 0, nullptr);
  std::vector<unsigned char> buffer(4 * width * height), out(4 * width * height);
  if (context == nullptr ||
      !OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    state.SkipWithError("no OSMesa context");
    return;
  }
  const OsMesaGl gl;
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  float shade = 0.0f;
  for (auto _ : state) {
    shade = shade > 0.5f ? 0.1f : shade + 0.1f;  // a different frame each time
    gl.ClearColor(shade, 0.5f, 0.7f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.ReadPixels(0, 0, width, height, GL_BGRA, GL_UNSIGNED_BYTE, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(context);
}
BENCHMARK(BM_OsMesaClearRead)->Unit(benchmark::kMillisecond);

// A second reference: the cheapest frame that covers every pixel, clear + one full-screen
// flat-coloured, depth-tested quad + read back. What llvmpipe's fill rate alone costs.
void BM_OsMesaFlatFill(benchmark::State& state) {
  SharedRenderer();
  const int width = 640, height = 480;
  OSMesaContext context = OSMesaCreateContextExt(OSMESA_BGRA, 24, 0, 0, nullptr);
  std::vector<unsigned char> buffer(4 * width * height), out(4 * width * height);
  if (context == nullptr ||
      !OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    state.SkipWithError("no OSMesa context");
    return;
  }
  const OsMesaGl gl;
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.Enable(GL_DEPTH_TEST);
  float shade = 0.0f;
  for (auto _ : state) {
    shade = shade > 0.5f ? 0.1f : shade + 0.1f;
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.Begin(GL_QUADS);
    gl.Color3f(shade, 0.5f, 0.7f);
    gl.Vertex3f(-1.0f, -1.0f, 0.0f);
    gl.Vertex3f(1.0f, -1.0f, 0.0f);
    gl.Vertex3f(1.0f, 1.0f, 0.0f);
    gl.Vertex3f(-1.0f, 1.0f, 0.0f);
    gl.End();
    gl.ReadPixels(0, 0, width, height, GL_BGRA, GL_UNSIGNED_BYTE, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(context);
}
BENCHMARK(BM_OsMesaFlatFill)->Unit(benchmark::kMillisecond);

void BM_DetectTags(benchmark::State& state) {
  const cv::Mat grey = SharedRenderer().Render(Hallway(), ViewCamera());
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->quad_decimate = 1.0f;
  detector->nthreads = 1;
  image_u8_t image{grey.cols, grey.rows, static_cast<int32_t>(grey.step[0]), grey.data};
  int found = 0;
  for (auto _ : state) {
    zarray_t* detections = apriltag_detector_detect(detector, &image);
    found = zarray_size(detections);
    apriltag_detections_destroy(detections);
  }
  state.counters["tags"] = found;
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
}
BENCHMARK(BM_DetectTags)->Unit(benchmark::kMillisecond);

// Console output plus, at the end, the single view's time over the floor's (medians when
// repeated, else the single run).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  // Colour only on a terminal (constructing the reporter ourselves bypasses --benchmark_color).
  RatioReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_Defaults : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const bool aggregate = run.run_type == Run::RT_Aggregate;
      if (aggregate && run.aggregate_name != "median") continue;
      // Repetitions arrive before their aggregates, so a median overwrites them.
      times_[run.run_name.str()] = run.GetAdjustedRealTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto floor = times_.find("BM_OsMesaClearRead");
    if (floor == times_.end()) return;
    for (const char* name : {"BM_RenderOneView/0", "BM_RenderOneView/1"}) {
      const auto view = times_.find(name);
      if (view == times_.end()) continue;
      std::printf("%s / BM_OsMesaClearRead = %.2f (goal <= 2)\n", name,
                  view->second / floor->second);
    }
    const auto fill = times_.find("BM_OsMesaFlatFill");
    if (fill != times_.end()) {
      std::printf("BM_OsMesaFlatFill / BM_OsMesaClearRead = %.2f (llvmpipe's fill alone)\n",
                  fill->second / floor->second);
    }
    const auto eight = times_.find("BM_RenderEightViews");
    if (eight != times_.end()) {
      std::printf("BM_RenderEightViews / (8 x BM_OsMesaClearRead) = %.2f\n",
                  eight->second / (8.0 * floor->second));
    }
  }

 private:
  std::map<std::string, double> times_;  // ms
};

}  // namespace
}  // namespace vantage::sim

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  vantage::sim::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
