#include "view/x11_iconify.h"

// Kept apart: Xlib's macros (None, Bool, Status) collide with other headers.
#include <GLFW/glfw3.h>
#include <X11/Xatom.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>

// GLFW's X11 accessors, declared as glfw3native.h does (it would also pull in
// Xrandr's headers, which nothing here needs).
extern "C" {
Display* glfwGetX11Display(void);
Window glfwGetX11Window(GLFWwindow* window);
}

namespace vb::view {

bool windowManagerRuns(GLFWwindow* window) {
    Display* dpy = glfwGetX11Display();
    if (!dpy || !glfwGetX11Window(window)) return true;
    Atom check = XInternAtom(dpy, "_NET_SUPPORTING_WM_CHECK", True);
    if (check == None) return false;
    Atom type;
    int format;
    unsigned long count = 0, after;
    unsigned char* data = nullptr;
    XGetWindowProperty(dpy, DefaultRootWindow(dpy), check, 0, 1, False, XA_WINDOW, &type, &format, &count, &after, &data);
    if (data) XFree(data);
    return count > 0;
}

void setIconicLikeAWindowManager(GLFWwindow* window, bool iconic) {
    Display* dpy = glfwGetX11Display();
    Window w = glfwGetX11Window(window);
    if (!dpy || !w) return;
    if (iconic) XUnmapWindow(dpy, w);
    else glfwRestoreWindow(window);  // maps it while WM_STATE still says Iconic
    Atom state = XInternAtom(dpy, "WM_STATE", False);
    long value[2] = {iconic ? IconicState : NormalState, None};
    XChangeProperty(dpy, w, state, state, 32, PropModeReplace, reinterpret_cast<unsigned char*>(value), 2);
    XFlush(dpy);
}

}  // namespace vb::view
