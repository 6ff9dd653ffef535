// Minimising without a window manager. glfwIconifyWindow asks the window
// manager; under a bare X server (Xvfb, the tests) nothing answers and the
// window stays as it is. There the script's iconify/restore do the window
// manager's part (ICCCM §4.1.4: unmap and WM_STATE Iconic; map and
// WM_STATE Normal), which GLFW then reports like a real minimise.
#pragma once

struct GLFWwindow;

namespace vb::view {

// True on X11 displays where a window manager runs (or off X11).
bool windowManagerRuns(GLFWwindow* window);
void setIconicLikeAWindowManager(GLFWwindow* window, bool iconic);

}  // namespace vb::view
