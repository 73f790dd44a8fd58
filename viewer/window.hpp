#pragma once
// GLFW with an OpenGL 3.3 core context (loaded through libepoxy) and Dear ImGui on top, as one
// RAII object, so that every exit path tears them down in the right order.
#include <string>

struct GLFWwindow;

namespace luxgrid::viewer {

class Window {
 public:
  /// Throws RuntimeError "cannot open a window (no DISPLAY?): <GLFW's reason>" when GLFW cannot
  /// start, and a similar message when no OpenGL 3.3 core context is granted.
  Window(int width, int height, const std::string& title, bool resizable);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }
  bool should_close() const;
  void window_size(int& width, int& height) const;
  void framebuffer_size(int& width, int& height) const;
  /// Starts an ImGui frame (after polling events).
  void begin_imgui_frame();
  /// Draws the ImGui frame into the current framebuffer.
  void render_imgui();
  void swap();
  void set_vsync(bool on);

 private:
  GLFWwindow* window_ = nullptr;
};

/// Blocks until an event arrives or `timeout_s` passes (0: just poll).
void wait_events(double timeout_s);
/// Wakes wait_events from another thread.
void post_empty_event();

}  // namespace luxgrid::viewer
