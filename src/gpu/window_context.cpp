#include "gpu/window_context.h"

#include <cstdlib>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace linea::gpu {

namespace {

// GLFW reports errors through a callback; the last one explains a failed call.
std::string lastGlfwError;
void onGlfwError(int, const char* description) {
  lastGlfwError = description ? description : "unknown GLFW error";
}

// glfwInit once per process, glfwTerminate at exit (GLFW allows one initialisation).
void initGlfw() {
  static bool ready = false;
  if (ready) return;
  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit()) {
    const char* display = std::getenv("DISPLAY");
    throw GpuError("cannot open a window: " + lastGlfwError +
                   (display && *display ? ""
                                        : " (DISPLAY is not set: is there a display? "
                                          "xvfb-run gives a virtual one)"));
  }
  std::atexit(glfwTerminate);
  ready = true;
}

}  // namespace

WindowContext::WindowContext(const WindowSettings& s) {
  initGlfw();
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  glfwWindowHint(GLFW_DEPTH_BITS, 0);  // the renderer has its own depth buffer
  glfwWindowHint(GLFW_STENCIL_BITS, 0);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, glDebugWanted() ? GLFW_TRUE : GLFW_FALSE);
  // Reset notification first (checkGlError then reports a GPU reset as a lost device); a
  // driver without ARB/KHR_robustness gets the plain context.
  for (const int robustness : {GLFW_LOSE_CONTEXT_ON_RESET, GLFW_NO_ROBUSTNESS}) {
    glfwWindowHint(GLFW_CONTEXT_ROBUSTNESS, robustness);
    lastGlfwError.clear();
    window_ = glfwCreateWindow(s.width, s.height, s.title.c_str(), nullptr, nullptr);
    if (window_) break;
  }
  if (!window_)
    throw GpuError("cannot create a window with an OpenGL 4.5 core context: " +
                   (lastGlfwError.empty() ? std::string("no reason given") : lastGlfwError));
  makeCurrent();
  glfwSwapInterval(s.vsync ? 1 : 0);
  loadGlFunctions(
      [](const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); });
}

WindowContext::~WindowContext() {
  if (window_) glfwDestroyWindow(window_);
}

void WindowContext::makeCurrent() {
  glfwMakeContextCurrent(window_);
}

std::string WindowContext::platform() const {
  // glfwGetVersionString also lists compile options: keep the version and the platform.
  std::string v = glfwGetVersionString();
  std::string head = v.substr(0, v.find(' '));
  const auto rest = v.find(' ');
  const std::string platform =
      rest == std::string::npos ? "" : v.substr(rest + 1, v.find(' ', rest + 1) - rest - 1);
  return "GLFW " + head + (platform.empty() ? "" : " (" + platform + ")");
}

glm::ivec2 WindowContext::framebufferSize() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return {w, h};
}

bool WindowContext::shouldClose() const {
  return glfwWindowShouldClose(window_);
}

void WindowContext::swapBuffers() {
  glfwSwapBuffers(window_);
}

void WindowContext::setTitle(const std::string& title) {
  glfwSetWindowTitle(window_, title.c_str());
}

}  // namespace linea::gpu
