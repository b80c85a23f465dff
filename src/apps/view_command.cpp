// `linea view`: a GLFW window on the renderer (same passes, same shaders), a free-fly camera,
// keys for the quality settings and the debug views, an overlay of times and settings, and a
// scripted mode (--path, --frames, --screenshot, --json) for tests and timing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/options.h"
#include "apps/scene_setup.h"
#include "core/chebyshev.h"
#include "core/shared_math.h"
#include "gpu/display.h"
#include "gpu/renderer.h"
#include "gpu/window_context.h"
#include "io/image_io.h"
#include "scene/walkthrough.h"

namespace linea::app {

namespace {

using Clock = std::chrono::steady_clock;
double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

LightAnimation parseAnimation(const std::string& s) {
  if (s == "slide") return LightAnimation::slide;
  if (s == "swing") return LightAnimation::swing;
  return LightAnimation::off;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

nlohmann::json toJson(const glm::vec3& v) {
  return {v.x, v.y, v.z};
}

// The window's back buffer as RGBA8, first row at the top (before the overlay is drawn).
Image8 readWindow(int width, int height) {
  Image8 img;
  img.width = width;
  img.height = height;
  img.channels = 4;
  std::vector<std::uint8_t> rows(std::size_t(width) * height * 4);
  gpu::gl::BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  gpu::gl::NamedFramebufferReadBuffer(0, GL_BACK);
  gpu::gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gpu::gl::ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  gpu::checkGlError("reading the window");
  img.pixels.resize(rows.size());
  const std::size_t stride = std::size_t(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(rows.begin() + std::ptrdiff_t(y * stride), stride,
                img.pixels.begin() + std::ptrdiff_t((height - 1 - y) * stride));
  return img;
}

void saveScreenshot(const std::string& file, const Image8& img) {
  OutputBatch batch;
  batch.addPng(file, img);
  batch.commit();
  std::fprintf(stderr, "linea: wrote %s (%dx%d)\n", file.c_str(), img.width, img.height);
}

// The first linea-view-NNN.png not yet in the current folder.
std::string nextScreenshotName() {
  for (int i = 1;; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "linea-view-%03d.png", i);
    if (!std::filesystem::exists(name)) return name;
  }
}

// The name of frame `i` of a --screenshot pattern (one %d or %0Nd, checked by the parser).
std::string numberedName(const std::string& pattern, int i) {
  char buf[4096];
  std::snprintf(buf, sizeof buf, pattern.c_str(), i);
  return buf;
}

struct FrameRecord {
  int index = 0;
  nlohmann::json settings;  // as the frame was drawn
  double time = 0.0;        // seconds: of the path (scripted) or since the start
  double frameMs = 0.0;
  gpu::FrameTimes gpu;     // gbuffer, lighting, tonemap: this frame's, once known (applyGpuTimes)
  double rebuildMs = 0.0;  // light buffers rebuilt for this frame (0: not rebuilt)
  glm::vec3 eye{0.0f}, forward{0.0f};
};

class Viewer {
 public:
  Viewer(const ViewOptions& o, Scene& scene, std::optional<CameraPath> path)
      : o_(o),
        scene_(scene),
        path_(std::move(path)),
        window_(gpu::WindowSettings{o.scene.width, o.scene.height, "linea view - " + o.scene.scene,
                                    o.vsync}),
        renderScale_(o.renderScale),
        settings_(initialSettings()),
        renderer_(scene_, settings_),
        display_(),
        overlay_(),
        restLights_(scene.linearLights),
        animation_(parseAnimation(o.animate)),
        points_(o.points) {
    cameraIndex_ = o.scene.camera;
    fly_ = FlyCamera::from(scene_.cameras.at(std::size_t(cameraIndex_)));
    const float size = glm::length(scene_.bounds().extent());
    speed_ = std::isfinite(size) && size > 0.0f ? 0.15f * size : 1.0f;
    glfwSetWindowUserPointer(window_.handle(), this);
    glfwSetKeyCallback(window_.handle(), [](GLFWwindow* w, int key, int, int action, int mods) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onKey(key, action, mods);
    });
    glfwSetScrollCallback(window_.handle(), [](GLFWwindow* w, double, double dy) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onScroll(dy);
    });
    // A drag turns the view from the events themselves, not from the state polled once a
    // frame: on a slow frame (llvmpipe) a whole drag can begin and end between two polls.
    glfwSetMouseButtonCallback(window_.handle(), [](GLFWwindow* w, int button, int action, int) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onMouseButton(button, action);
    });
    glfwSetCursorPosCallback(window_.handle(), [](GLFWwindow* w, double x, double y) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onCursor(x, y);
    });
    renderer_.setCamera(currentCamera(0));
    if (animation_ != LightAnimation::off) moveLights(0.0);
    measure(o.scene.exposure);
  }

  // Runs until the window closes (interactive) or the frames are drawn (scripted).
  void run() {
    const int frames = frameCount();
    const auto start = Clock::now();
    auto last = start;
    for (int i = 0; frames == 0 || i < frames; ++i) {
      glfwPollEvents();
      if (window_.shouldClose()) break;
      if (i >= 1 && std::size_t(i - 1) < o_.keys.size()) {
        const ViewKey* k = findViewKey(o_.keys[std::size_t(i - 1)]);  // checked by the parser
        if (k) onKey(k->key, GLFW_PRESS, k->mods);
      }
      const auto t0 = Clock::now();
      const double dt = std::min(0.25, msBetween(last, t0) * 1e-3);
      last = t0;
      const double time = o_.scripted() ? frameTime(i, frames) : msBetween(start, t0) * 1e-3;
      if (!o_.scripted()) fly(dt);
      FrameRecord rec;
      rec.index = i;
      rec.time = time;
      if (animation_ != LightAnimation::off) rec.rebuildMs = moveLights(time);
      const Camera cam = currentCamera(time);
      rec.eye = glm::vec3(cam.worldFromView[3]);
      rec.forward = -glm::vec3(cam.worldFromView[2]);
      if (!drawFrame(cam, rec, i, i + 1 == frames)) {
        glfwWaitEvents();  // minimised: nothing to draw
        continue;
      }
      rec.frameMs = msBetween(t0, Clock::now());
      frameMs_ = frameMs_ > 0.0 ? 0.9 * frameMs_ + 0.1 * rec.frameMs : rec.frameMs;
      // The title says the rate too (once a second), for when the overlay is off.
      if (msBetween(lastTitle_, Clock::now()) > 1000.0) {
        lastTitle_ = Clock::now();
        window_.setTitle("linea view - " +
                         std::filesystem::path(o_.scene.scene).filename().string() + " - " +
                         fixed(1000.0 / std::max(frameMs_, 1e-3), 1) + " fps");
      }
      records_.push_back(rec);
      applyGpuTimes(rec.gpu);
    }
    for (const gpu::FrameTimes& t : renderer_.finishDraws()) applyGpuTimes(t);
  }

  // draw() returns the GPU times of the frame two draws before (it does not wait for the GPU):
  // they go to that frame's record.
  void applyGpuTimes(const gpu::FrameTimes& t) {
    for (auto r = records_.rbegin(); r != records_.rend() && t.gpuSerial >= 0; ++r) {
      if (r->gpu.serial != t.gpuSerial) continue;
      r->gpu.gbuffer = t.gbuffer;
      r->gpu.lighting = t.lighting;
      r->gpu.tonemap = t.tonemap;
      r->gpu.gpuSerial = t.gpuSerial;
      break;
    }
  }

  nlohmann::json json() const {
    nlohmann::json frames = nlohmann::json::array();
    std::vector<double> ms;
    for (const FrameRecord& r : records_) {
      frames.push_back({{"frame", r.index},
                        {"settings", r.settings},
                        {"time_s", r.time},
                        {"frame_ms", r.frameMs},
                        {"gbuffer_ms", r.gpu.gbuffer},
                        {"lighting_ms", r.gpu.lighting},
                        {"tonemap_ms", r.gpu.tonemap},
                        {"light_buffer_build_ms", r.rebuildMs},
                        {"eye", toJson(r.eye)},
                        {"forward", toJson(r.forward)}});
      ms.push_back(r.frameMs);
    }
    std::sort(ms.begin(), ms.end());
    double mean = 0.0;
    for (double m : ms) mean += m / double(ms.size());
    const gpu::LightBufferInfo& lb = renderer_.lightBufferInfo();
    nlohmann::json j;
    j["scene"] = {{"file", scene_.sourceFile},
                  {"triangles", scene_.triangleCount()},
                  {"spheres", scene_.spheres.size()},
                  {"linear_lights", scene_.linearLights.size()},
                  {"point_lights", scene_.pointLights.size()}};
    j["settings"] = settingsJson();
    j["light_buffers"] = {{"occluders", lb.occluders},
                          {"cells", lb.cells},
                          {"cell_entries", lb.entries},
                          {"bytes", lb.bytes},
                          {"build_ms", lb.buildMs}};
    j["frames"] = frames;
    j["summary"] = {{"frames", records_.size()},
                    {"mean_frame_ms", mean},
                    {"median_frame_ms", ms.empty() ? 0.0 : ms[ms.size() / 2]},
                    {"shader_warm_up_ms", records_.empty() ? 0.0 : records_.front().gpu.warmUp}};
    j["renderer"] = window_.renderer();
    j["gl_version"] = window_.glVersion();
    j["platform"] = window_.platform();
    return j;
  }

 private:
  gpu::RenderSettings initialSettings() const {
    gpu::RenderSettings rs = renderSettingsOf(o_.scene);
    rs.reference = false;
    const glm::ivec2 size = renderSize(window_.framebufferSize());
    if (size.x > 0 && size.y > 0) {
      rs.width = size.x;
      rs.height = size.y;
    }
    return rs;
  }

  // The renderer's image size for a window framebuffer of `fb` at the render scale.
  glm::ivec2 renderSize(glm::ivec2 fb) const {
    if (fb.x <= 0 || fb.y <= 0) return fb;
    return glm::max(glm::ivec2(1), glm::ivec2(glm::round(glm::vec2(fb) * renderScale_)));
  }

  nlohmann::json settingsJson() const {
    const gpu::RenderSettings& s = renderer_.settings();
    return {{"width", s.width},
            {"height", s.height},
            {"method", methodName()},
            {"points", points_},
            {"cheb_degree", s.cheb.degree},
            {"shadows", s.shadows},
            {"sectors", s.sectors},
            {"tile_size", renderer_.lightBufferInfo().tileSize},
            {"emission", s.emission ? emissionName(*s.emission) : "scene"},
            {"exposure", exposure_},
            {"view", gpu::debugViewName(view_)},
            {"animate", lightAnimationName(animation_)},
            {"camera", cameraIndex_},
            {"render_scale", renderScale_},
            {"vsync", o_.vsync}};
  }

  int frameCount() const {
    if (o_.frames > 0) return o_.frames;
    if (path_) return std::max(2, int(std::lround((path_->end() - path_->start()) * 60.0)) + 1);
    return 0;
  }
  double frameTime(int i, int n) const { return path_ ? path_->frameTime(i, n) : double(i) / 60.0; }

  Camera currentCamera(double time) const {
    if (path_) {
      Camera c = path_->at(time, scene_.cameras.at(std::size_t(cameraIndex_)).yfov);
      c.znear = userCameraNear(scene_.bounds());
      return c;
    }
    return fly_.camera();
  }

  std::string methodName() const {
    const int n = renderer_.settings().pointsPerLight;
    return n > 0 ? "points:" + std::to_string(n) : std::string("analytic");
  }

  // Renders once with read-back at the current camera: the exposure linea render would choose
  // (unless one is given), and the top of the occluder heat map's scale (the 99th percentile of
  // the occluders tested per covered pixel).
  void measure(std::optional<float> exposure) {
    gpu::RenderSettings s = renderer_.settings();
    s.exposure = exposure;
    renderer_.setSettings(s);
    const gpu::Frame f = renderer_.render();
    exposure_ = f.exposure;
    std::vector<float> tested;
    for (std::size_t i = 0; i < f.occludersTested.size(); ++i)
      if (f.position[i].w != 0.0f) tested.push_back(f.occludersTested[i]);
    if (tested.empty()) return;
    const auto k = std::ptrdiff_t(0.99 * double(tested.size() - 1));
    std::nth_element(tested.begin(), tested.begin() + k, tested.end());
    heatMax_ = std::max(1.0f, tested[std::size_t(k)]);
  }

  double moveLights(double seconds) {
    lastLightTime_ = seconds;
    const std::vector<LinearLight> now = animateLights(restLights_, animation_, seconds);
    renderer_.setLinearLights(now);
    return renderer_.lightBufferInfo().buildMs;
  }

  void changeSettings(const gpu::RenderSettings& next) {
    renderer_.setSettings(next);
    if (other_) syncOther();
  }

  // The difference view's second renderer: the other method of the pair analytic / points:N.
  void syncOther() {
    gpu::RenderSettings s = renderer_.settings();
    s.pointsPerLight = s.pointsPerLight > 0 ? 0 : points_;
    if (!other_) {
      other_ = std::make_unique<gpu::Renderer>(scene_, s);  // its lights: set when drawn
    } else {
      other_->setSettings(s);
    }
  }

  // False when the window has no area (minimised).
  bool drawFrame(const Camera& cam, FrameRecord& rec, int index, bool last) {
    const glm::ivec2 fb = window_.framebufferSize();
    if (fb.x <= 0 || fb.y <= 0) return false;
    gpu::RenderSettings s = renderer_.settings();
    s.visibleFraction = view_ == gpu::DebugView::visibleFraction;  // a variant: nothing rebuilt
    // The lighting pass writes its diffuse, specular and statistics targets only for the views
    // that show them.
    s.aovOutputs = view_ == gpu::DebugView::visibleFraction || view_ == gpu::DebugView::diffuse ||
                   view_ == gpu::DebugView::specular || view_ == gpu::DebugView::occluderHeat;
    const glm::ivec2 size = renderSize(fb);
    if (s.width != size.x || s.height != size.y ||
        s.visibleFraction != renderer_.settings().visibleFraction ||
        s.aovOutputs != renderer_.settings().aovOutputs) {
      s.width = size.x;
      s.height = size.y;
      changeSettings(s);
    }
    renderer_.setCamera(cam);
    rec.gpu = renderer_.draw(exposure_);
    gpu::DisplayParams p;
    p.view = view_;
    p.exposure = exposure_;
    p.bounds = scene_.bounds();
    p.heatMax = heatMax_;
    p.source = size;
    GLuint other = 0;
    if (view_ == gpu::DebugView::difference) {
      syncOther();
      // Its lights follow the animation only while it is shown (no second rebuild otherwise).
      if (animation_ != LightAnimation::off)
        other_->setLinearLights(animateLights(restLights_, animation_, lastLightTime_));
      other_->setCamera(cam);
      other_->draw(exposure_);
      other = other_->textures().beauty;
    }
    display_.draw(renderer_.textures(), other, p, fb.x, fb.y);
    rec.settings = settingsJson();
    // Screenshots before the overlay unless --screenshot-overlay.
    std::vector<std::string> shots;
    if (!o_.screenshot.empty() && o_.screenshot.find('%') != std::string::npos)
      shots.push_back(numberedName(o_.screenshot, index));
    else if (!o_.screenshot.empty() && last)
      shots.push_back(o_.screenshot);
    if (screenshotRequested_) shots.push_back(nextScreenshotName());
    screenshotRequested_ = false;
    if (!o_.screenshotOverlay)
      for (const std::string& f : shots) saveScreenshot(f, readWindow(fb.x, fb.y));
    if (showOverlay_) overlay_.draw(overlayLines(rec), fb.x >= 1200 ? 2.0f : 1.5f, fb.x, fb.y);
    if (o_.screenshotOverlay)
      for (const std::string& f : shots) saveScreenshot(f, readWindow(fb.x, fb.y));
    window_.swapBuffers();
    gpu::checkGlError("drawing the window");
    return true;
  }

  std::vector<std::string> overlayLines(const FrameRecord& rec) const {
    const gpu::RenderSettings& s = renderer_.settings();
    const gpu::LightBufferInfo& lb = renderer_.lightBufferInfo();
    std::vector<std::string> l;
    l.push_back("linea view  " + std::filesystem::path(o_.scene.scene).filename().string() + "  " +
                std::to_string(s.width) + "x" + std::to_string(s.height) +
                (renderScale_ < 1.0f ? " (render scale " + fixed(renderScale_, 2) + ")" : "") +
                "  " + window_.renderer());
    l.push_back("frame " + fixed(frameMs_, 1) + " ms (" +
                fixed(frameMs_ > 0.0 ? 1000.0 / frameMs_ : 0.0, 1) + " fps)   GPU: G-buffer " +
                fixed(rec.gpu.gbuffer, 2) + "  lighting " + fixed(rec.gpu.lighting, 2) +
                "  tonemap " + fixed(rec.gpu.tonemap, 2) + " ms" +
                (rec.gpu.tileLists > 0.0
                     ? "   CPU: tile lists " + fixed(rec.gpu.tileLists, 2) + " ms"
                     : std::string()));
    l.push_back("light buffers: " + std::to_string(lb.occluders) + " occluders, " +
                std::to_string(lb.entries) + " entries, " + fixed(double(lb.bytes) / 1e6, 1) +
                " MB, built in " + fixed(lb.buildMs, 2) + " ms" +
                (animation_ != LightAnimation::off
                     ? std::string("  (every frame: ") + lightAnimationName(animation_) + ")"
                     : std::string()));
    l.push_back("method " + methodName() + "   shadows " + (s.shadows ? "on" : "off") +
                "   Chebyshev degree " + std::to_string(s.cheb.degree) + "   sectors " +
                std::to_string(s.sectors) + "   tiles " +
                (lb.tileSize > 0 ? std::to_string(lb.tileSize) + " px" : std::string("off")) +
                "   emission " + (s.emission ? emissionName(*s.emission) : "scene") +
                "   exposure " + fixed(exposure_, 3));
    std::string view = std::string("view: ") + gpu::debugViewName(view_);
    if (view_ == gpu::DebugView::occluderHeat)
      view += " (0 black .. " + fixed(heatMax_, 0) + " white)";
    if (view_ == gpu::DebugView::difference)
      view += " vs points:" + std::to_string(points_) + " (x8 exposed radiance)";
    l.push_back(
        view + "   camera " +
        (path_ ? std::string("path")
               : std::to_string(cameraIndex_ + 1) + "/" + std::to_string(scene_.cameras.size())) +
        "   speed " + fixed(speed_, 2) + "/s");
    if (showHelp_) {
      for (const char* k : {"W A S D fly  Q E down/up  drag: look  wheel: speed  Shift: fast",
                            "C next camera  R reset camera  O shadows  T emission  M method  + - N",
                            "[ ] Chebyshev degree  , . sectors  V / Shift+V debug view",
                            "L animate lights  X measure exposure  Z render scale  P screenshot",
                            "H hide keys  F1 overlay  Esc quit"})
        l.push_back(k);
    } else {
      l.push_back("H: keys");
    }
    return l;
  }

  void fly(double dt) {
    GLFWwindow* w = window_.handle();
    auto down = [&](int key) { return glfwGetKey(w, key) == GLFW_PRESS; };
    glm::vec3 d(0.0f);
    if (down(GLFW_KEY_W)) d.z += 1.0f;
    if (down(GLFW_KEY_S)) d.z -= 1.0f;
    if (down(GLFW_KEY_D)) d.x += 1.0f;
    if (down(GLFW_KEY_A)) d.x -= 1.0f;
    if (down(GLFW_KEY_E)) d.y += 1.0f;
    if (down(GLFW_KEY_Q)) d.y -= 1.0f;
    const bool fast = down(GLFW_KEY_LEFT_SHIFT) || down(GLFW_KEY_RIGHT_SHIFT);
    fly_.move(d, float(dt) * speed_ * (fast ? 4.0f : 1.0f));
  }

  // Any button held drags; the drag starts where the button went down.
  void onMouseButton(int button, int action) {
    if (button < 0 || button >= 32) return;
    const unsigned bit = 1u << unsigned(button);
    if (action == GLFW_PRESS) {
      if (buttonsHeld_ == 0) glfwGetCursorPos(window_.handle(), &cursor_.x, &cursor_.y);
      buttonsHeld_ |= bit;
    } else if (action == GLFW_RELEASE) {
      buttonsHeld_ &= ~bit;
    }
  }

  void onCursor(double x, double y) {
    if (buttonsHeld_ != 0) {
      constexpr float kRadiansPerPixel = 0.003f;
      fly_.turn(float(x - cursor_.x) * kRadiansPerPixel, -float(y - cursor_.y) * kRadiansPerPixel);
    }
    cursor_ = glm::dvec2(x, y);
  }

  void onScroll(double dy) {
    speed_ = std::clamp(speed_ * std::pow(1.25f, float(dy)), 1e-6f, 1e9f);
  }

  void onKey(int key, int action, int mods) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    gpu::RenderSettings s = renderer_.settings();
    const int views = int(gpu::DebugView::count);
    switch (key) {
      case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window_.handle(), GLFW_TRUE);
        return;
      case GLFW_KEY_C:
        cameraIndex_ = (cameraIndex_ + 1) % int(scene_.cameras.size());
        [[fallthrough]];
      case GLFW_KEY_R:
        fly_ = FlyCamera::from(scene_.cameras.at(std::size_t(cameraIndex_)));
        return;
      case GLFW_KEY_O:
        s.shadows = !s.shadows;
        break;
      case GLFW_KEY_T:  // emission: as in the scene, every tube isotropic, every tube cylinder
        s.emission = !s.emission                          ? std::optional(Emission::isotropic)
                     : *s.emission == Emission::isotropic ? std::optional(Emission::cylinder)
                                                          : std::nullopt;
        break;
      case GLFW_KEY_M:
        s.pointsPerLight = s.pointsPerLight > 0 ? 0 : points_;
        break;
      case GLFW_KEY_EQUAL:
      case GLFW_KEY_KP_ADD:
        points_ = std::min(4096, points_ + std::max(1, points_ / 8));
        if (s.pointsPerLight > 0) s.pointsPerLight = points_;
        break;
      case GLFW_KEY_MINUS:
      case GLFW_KEY_KP_SUBTRACT:
        points_ = std::max(1, points_ - std::max(1, points_ / 9));
        if (s.pointsPerLight > 0) s.pointsPerLight = points_;
        break;
      case GLFW_KEY_LEFT_BRACKET:
      case GLFW_KEY_RIGHT_BRACKET:
        s.cheb.degree = std::clamp(s.cheb.degree + (key == GLFW_KEY_RIGHT_BRACKET ? 1 : -1), 1,
                                   shared::LINEA_CHEB_MAX_DEGREE);
        s.cheb.eps = o_.scene.chebEps > 0.0 ? o_.scene.chebEps : chebEpsForDegree(s.cheb.degree);
        break;
      case GLFW_KEY_COMMA:
        s.sectors = std::max(1, s.sectors / 2);
        break;
      case GLFW_KEY_PERIOD:
        s.sectors = std::min(4096, s.sectors * 2);
        break;
      case GLFW_KEY_V:
        view_ = gpu::DebugView((int(view_) + ((mods & GLFW_MOD_SHIFT) ? views - 1 : 1)) % views);
        return;
      case GLFW_KEY_L:
        animation_ = LightAnimation((int(animation_) + 1) % 3);
        if (animation_ == LightAnimation::off) {
          renderer_.setLinearLights(restLights_);
          if (other_) other_->setLinearLights(restLights_);
        }
        return;
      case GLFW_KEY_X:
        measure(std::nullopt);
        return;
      case GLFW_KEY_Z:  // the next frame resizes the renderer
        renderScale_ = renderScale_ > 0.75f ? 0.5f : renderScale_ > 0.375f ? 0.25f : 1.0f;
        return;
      case GLFW_KEY_P:
        screenshotRequested_ = true;
        return;
      case GLFW_KEY_H:
        showHelp_ = !showHelp_;
        return;
      case GLFW_KEY_F1:
        showOverlay_ = !showOverlay_;
        return;
      default:
        return;
    }
    changeSettings(s);
  }

  const ViewOptions& o_;
  Scene& scene_;
  std::optional<CameraPath> path_;
  gpu::WindowContext window_;
  float renderScale_;  // before settings_: initialSettings reads it
  gpu::RenderSettings settings_;
  gpu::Renderer renderer_;
  gpu::DisplayPass display_;
  gpu::TextOverlay overlay_;
  std::unique_ptr<gpu::Renderer> other_;
  std::vector<LinearLight> restLights_;
  LightAnimation animation_;
  double lastLightTime_ = 0.0;
  int points_;
  int cameraIndex_ = 0;
  FlyCamera fly_;
  float speed_ = 1.0f;
  float exposure_ = 1.0f;
  float heatMax_ = 64.0f;
  gpu::DebugView view_ = gpu::DebugView::picture;
  bool showOverlay_ = true, showHelp_ = false, screenshotRequested_ = false;
  unsigned buttonsHeld_ = 0;
  glm::dvec2 cursor_{0.0};
  double frameMs_ = 0.0;
  Clock::time_point lastTitle_ = Clock::now();
  std::vector<FrameRecord> records_;
};

}  // namespace

int viewCommand(const std::vector<std::string>& args) {
  ViewOptions o;
  try {
    o = parseViewOptions(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 2;
  }
  if (o.scene.help) {
    std::fputs(viewUsage().c_str(), stdout);
    return 0;
  }
  // Everything the user gave is checked before a window opens: a bad scene never shows one.
  Scene scene;
  std::optional<CameraPath> path;
  try {
    scene = prepareScene(o.scene);
    if (!o.path.empty()) path = CameraPath::load(o.path);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 2;
  }
  printNotes(scene, o.scene.scene);
  return runOnGpu([&] {
    Viewer viewer(o, scene, std::move(path));
    viewer.run();
    if (o.scene.json) std::printf("%s\n", viewer.json().dump(2).c_str());
    return 0;
  });
}

}  // namespace linea::app
