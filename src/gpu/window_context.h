// A GLFW window with an OpenGL 4.5 core context: linea view's platform. The renderer draws into
// its own framebuffer objects as on any platform; the display pass then draws to the window.
#pragma once

#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "gpu/context.h"

struct GLFWwindow;

namespace linea::gpu {

struct WindowSettings {
  int width = 960;
  int height = 540;
  std::string title = "linea";
  bool vsync = true;
};

class WindowContext final : public Context {
 public:
  // Throws GpuError saying why: no display (DISPLAY unset or unreachable), no GL 4.5 core.
  explicit WindowContext(const WindowSettings& settings);
  ~WindowContext() override;
  WindowContext(const WindowContext&) = delete;
  WindowContext& operator=(const WindowContext&) = delete;

  void makeCurrent() override;
  std::string platform() const override;

  GLFWwindow* handle() const { return window_; }
  glm::ivec2 framebufferSize() const;
  bool shouldClose() const;
  void swapBuffers();
  void setTitle(const std::string& title);

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace linea::gpu
