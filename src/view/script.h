// `visbuf view --script FILE`: timed input events that drive the viewer as a
// user would (tests, recorded camera paths). One event per line, '#' starts a
// comment:
//
//   WHEN EVENT [ARGS]
//     WHEN   a frame number (0 is the first frame), or seconds with an 's'
//            suffix (1.5s); a scripted run advances a fixed 1/60 s per frame,
//            so 1.5s is frame 90 and every run is the same.
//     key [MOD+]NAME      press and release a key (MOD: shift, ctrl, alt)
//     press NAME          hold a key down (e.g. W flies forward until released)
//     release NAME
//     mouse X Y           move the cursor to window coordinates (pixels); once a
//                         script moves or presses the mouse, the overlay follows
//                         the script's mouse instead of the real one
//     button left|right|middle press|release
//     scroll DY           wheel steps (positive: away from the user)
//     resize W H          set the window's size
//     iconify | restore   minimise the window, bring it back
//     quit                close the window (the viewer exits with status 0)
//
// Key names: A-Z, 0-9, F1-F12, SPACE, TAB, ENTER, ESCAPE, BACKSPACE, UP,
// DOWN, LEFT, RIGHT, LEFT_SHIFT, LEFT_CONTROL, LEFT_ALT (any case).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vb::view {

struct ScriptEvent {
    enum class Type { Key, Press, Release, Mouse, Button, Scroll, Resize, Iconify, Restore, Quit };
    uint64_t frame = 0;
    Type type = Type::Quit;
    int key = 0;        // GLFW key code (Key, Press, Release)
    int mods = 0;       // GLFW modifier bits (Key)
    int button = 0;     // GLFW mouse button (Button)
    bool down = false;  // Button: press or release
    double x = 0, y = 0;  // Mouse position, Scroll (y), Resize (width, height)
    int line = 0;
};

constexpr double kScriptFrameSeconds = 1.0 / 60.0;

// Events sorted by frame (stable: same-frame events keep the file's order).
// Throws vb::Error (exit 2) as "FILE:LINE: problem" for the first bad line.
std::vector<ScriptEvent> parseScript(const std::string& text, const std::string& fileName);
std::vector<ScriptEvent> readScript(const std::string& path);

// GLFW key code of a name above, or -1.
int keyByName(const std::string& name);
std::string keyName(int key);

}  // namespace vb::view
