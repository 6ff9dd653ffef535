#include "view/window.h"

#include <algorithm>
#include <utility>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include "core/error.h"
#include "view/x11_iconify.h"

namespace vb::view {

namespace {

Window* self(GLFWwindow* w) { return static_cast<Window*>(glfwGetWindowUserPointer(w)); }

std::string lastGlfwError() {
    const char* what = nullptr;
    glfwGetError(&what);
    return what ? what : "unknown GLFW error";
}

}  // namespace

Window::Window(uint32_t width, uint32_t height, const std::string& title) : down_(GLFW_KEY_LAST + 1, false) {
    if (!glfwInit()) throw Error(fmt::format("cannot open a window: {} (is DISPLAY set? under no display, use xvfb-run)", lastGlfwError()));
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        throw Error("cannot open a window: GLFW found no Vulkan loader with surface support");
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    window_ = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
    if (!window_) {
        std::string what = lastGlfwError();
        glfwTerminate();
        throw Error(fmt::format("cannot open a window: {}", what));
    }
    glfwSetWindowUserPointer(window_, this);
    // Installed before ImGui's GLFW backend, which chains to these.
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) { self(w)->onKey(key, action, mods); });
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int) {
        self(w)->onButton(button, action == GLFW_PRESS, false);
    });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) { self(w)->onCursor(x, y, false); });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { self(w)->onScroll(dy, false); });
}

Window::~Window() {
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
}

std::vector<std::string> Window::requiredInstanceExtensions() {
    uint32_t n = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&n);
    if (!names) throw Error(fmt::format("cannot open a window: {}", lastGlfwError()));
    return std::vector<std::string>(names, names + n);
}

VkSurfaceKHR Window::createSurface(VkInstance instance) const {
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    VkResult r = glfwCreateWindowSurface(instance, window_, nullptr, &surface);
    if (r != VK_SUCCESS) throw Error(fmt::format("cannot create a Vulkan surface for the window: {}", lastGlfwError()));
    return surface;
}

void Window::framebufferSize(uint32_t& width, uint32_t& height) const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    width = uint32_t(std::max(w, 0));
    height = uint32_t(std::max(h, 0));
}

bool Window::iconified() const { return glfwGetWindowAttrib(window_, GLFW_ICONIFIED) != 0; }
bool Window::shouldClose() const { return glfwWindowShouldClose(window_) != 0; }
void Window::requestClose() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::setSize(uint32_t width, uint32_t height) { glfwSetWindowSize(window_, int(width), int(height)); }
void Window::iconify() {
    if (windowManagerRuns(window_)) glfwIconifyWindow(window_);
    else setIconicLikeAWindowManager(window_, true);
}

void Window::restore() {
    if (windowManagerRuns(window_)) glfwRestoreWindow(window_);
    else setIconicLikeAWindowManager(window_, false);
}

void Window::onKey(int key, int action, int mods) {
    if (key < 0 || key > GLFW_KEY_LAST) return;
    if (action == GLFW_PRESS) presses_.push_back({key, mods});
    if (action != GLFW_REPEAT) down_[key] = action == GLFW_PRESS;
}

void Window::onButton(int button, bool down, bool scripted) {
    if (scripted && button >= 0 && button < 3) {
        scriptedMouse_.active = true;
        scriptedMouse_.down[button] = down;
    }
    if (button != GLFW_MOUSE_BUTTON_RIGHT) return;
    // A press on the overlay belongs to the overlay; a release always ends looking.
    if (down && uiWantsMouse_ && !scripted) return;
    look_ = down;
}

void Window::onCursor(double x, double y, bool scripted) {
    if (scripted) {
        scriptedMouse_.active = true;
        scriptedMouse_.x = x, scriptedMouse_.y = y;
    }
    if (haveCursor_ && look_) {
        lookDx_ += x - cursorX_;
        lookDy_ += y - cursorY_;
    }
    cursorX_ = x, cursorY_ = y;
    haveCursor_ = true;
}

void Window::onScroll(double dy, bool scripted) {
    if (uiWantsMouse_ && !scripted) return;
    scroll_ += dy;
}

std::vector<KeyPress> Window::takeKeyPresses() { return std::exchange(presses_, {}); }

CameraInput Window::takeCameraInput() {
    CameraInput in;
    in.forward = down_[GLFW_KEY_W];
    in.back = down_[GLFW_KEY_S];
    in.left = down_[GLFW_KEY_A];
    in.right = down_[GLFW_KEY_D];
    in.down = down_[GLFW_KEY_Q];
    in.up = down_[GLFW_KEY_E];
    in.look = look_;
    in.lookDx = std::exchange(lookDx_, 0.0);
    in.lookDy = std::exchange(lookDy_, 0.0);
    in.scroll = std::exchange(scroll_, 0.0);
    return in;
}

}  // namespace vb::view
