// The viewer's GLFW window and its input. Events from GLFW's callbacks and
// from a --script go through the same handlers, so a script drives the viewer
// exactly as a user does.
#pragma once

#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "view/camera_controller.h"

struct GLFWwindow;

namespace vb::view {

struct KeyPress {
    int key = 0, mods = 0;
};

// The cursor and buttons as a script left them: the overlay uses them in
// place of the real mouse once a script has moved or pressed it.
struct ScriptedMouse {
    bool active = false;
    double x = 0, y = 0;
    bool down[3] = {false, false, false};  // GLFW_MOUSE_BUTTON_LEFT, RIGHT, MIDDLE
};

class Window {
public:
    // Throws vb::Error (exit 2) when there is no display or no Vulkan support in GLFW.
    Window(uint32_t width, uint32_t height, const std::string& title);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    GLFWwindow* handle() const { return window_; }
    static std::vector<std::string> requiredInstanceExtensions();
    VkSurfaceKHR createSurface(VkInstance instance) const;  // throws vb::Error

    void framebufferSize(uint32_t& width, uint32_t& height) const;
    bool iconified() const;
    bool shouldClose() const;
    void requestClose();
    void setSize(uint32_t width, uint32_t height);
    // Minimise and restore (script events); see view/x11_iconify.h for a bare X server.
    void iconify();
    void restore();

    // Input handlers (GLFW callbacks and the script). `scripted` events
    // ignore the overlay's mouse capture: a script does not aim at widgets.
    void onKey(int key, int action, int mods);
    void onButton(int button, bool down, bool scripted);
    void onCursor(double x, double y, bool scripted);
    void onScroll(double dy, bool scripted);
    // Set each frame: the overlay is under the cursor (real mouse input goes to it).
    void setUiWantsMouse(bool wants) { uiWantsMouse_ = wants; }

    const ScriptedMouse& scriptedMouse() const { return scriptedMouse_; }
    std::vector<KeyPress> takeKeyPresses();
    CameraInput takeCameraInput();

private:
    GLFWwindow* window_ = nullptr;
    std::vector<bool> down_;
    std::vector<KeyPress> presses_;
    bool look_ = false, uiWantsMouse_ = false;
    bool haveCursor_ = false;
    ScriptedMouse scriptedMouse_;
    double cursorX_ = 0, cursorY_ = 0, lookDx_ = 0, lookDy_ = 0, scroll_ = 0;
};

}  // namespace vb::view
