// The viewer's --script parser (src/view/script.h) and its camera controller.
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "view/camera_controller.h"
#include "view/script.h"

namespace vb::view {
namespace {

using T = ScriptEvent::Type;

std::string errorOf(const std::string& text) {
    try {
        parseScript(text, "s.txt");
    } catch (const Error& e) {
        EXPECT_EQ(e.exitCode, 2);
        return e.what();
    }
    return "";
}

TEST(Script, ParsesEveryEvent) {
    auto ev = parseScript(
        "# comment\n"
        "\n"
        "0 key F2   # trailing comment\n"
        "1.5s press w\n"
        "3 release W\n"
        "4 mouse 10.5 -3\n"
        "5 button right press\n"
        "5 button left release\n"
        "6 scroll -2\n"
        "7 resize 640 360\n"
        "8 iconify\n"
        "9 restore\n"
        "10 key shift+F12\n"
        "11 QUIT\n",
        "s.txt");
    ASSERT_EQ(ev.size(), 12u);
    EXPECT_EQ(ev[0].type, T::Key);
    EXPECT_EQ(ev[0].key, GLFW_KEY_F2);
    EXPECT_EQ(ev[0].line, 3);
    // Sorted by frame: 1.5 s is frame 90, after the frame-numbered events.
    EXPECT_EQ(ev[1].type, T::Release);
    EXPECT_EQ(ev[1].key, GLFW_KEY_W);
    EXPECT_EQ(ev[2].type, T::Mouse);
    EXPECT_DOUBLE_EQ(ev[2].x, 10.5);
    EXPECT_DOUBLE_EQ(ev[2].y, -3);
    EXPECT_EQ(ev[3].type, T::Button);
    EXPECT_EQ(ev[3].button, GLFW_MOUSE_BUTTON_RIGHT);
    EXPECT_TRUE(ev[3].down);
    EXPECT_EQ(ev[4].button, GLFW_MOUSE_BUTTON_LEFT);  // same frame: file order kept
    EXPECT_FALSE(ev[4].down);
    EXPECT_EQ(ev[5].type, T::Scroll);
    EXPECT_DOUBLE_EQ(ev[5].y, -2);
    EXPECT_EQ(ev[6].type, T::Resize);
    EXPECT_DOUBLE_EQ(ev[6].x, 640);
    EXPECT_EQ(ev[7].type, T::Iconify);
    EXPECT_EQ(ev[8].type, T::Restore);
    EXPECT_EQ(ev[9].key, GLFW_KEY_F12);
    EXPECT_EQ(ev[9].mods, GLFW_MOD_SHIFT);
    EXPECT_EQ(ev[10].type, T::Quit);
    EXPECT_EQ(ev[11].type, T::Press);
    EXPECT_EQ(ev[11].frame, 90u);
    EXPECT_EQ(ev[11].line, 4);
}

TEST(Script, KeyNames) {
    for (const char* name : {"A", "z", "0", "9", "F1", "f12", "SPACE", "tab", "Escape", "LEFT_SHIFT"})
        EXPECT_GE(keyByName(name), 0) << name;
    for (const char* name : {"", "F0", "F13", "AA", "shift", "F1x"}) EXPECT_EQ(keyByName(name), -1) << name;
    for (int k : {GLFW_KEY_Q, GLFW_KEY_5, GLFW_KEY_F7, GLFW_KEY_ENTER}) EXPECT_EQ(keyByName(keyName(k)), k);
}

TEST(Script, MalformedLinesNameFileAndLine) {
    EXPECT_EQ(errorOf("1 key F2\n2 kez F3\n"),
              "s.txt:2: unknown event 'kez' (key, press, release, mouse, button, scroll, resize, iconify, restore, quit)");
    EXPECT_NE(errorOf("5 press NOPE\n").find("s.txt:1: unknown key 'NOPE' (keys: A-Z"), std::string::npos);
    EXPECT_EQ(errorOf("x key F2\n"), "s.txt:1: bad time 'x' (a frame number, or seconds like 1.5s)");
    EXPECT_EQ(errorOf("-1 quit\n"), "s.txt:1: bad time '-1' (a frame number, or seconds like 1.5s)");
    EXPECT_EQ(errorOf("-1s quit\n"), "s.txt:1: bad time '-1s' (seconds like 1.5s, or a frame number)");
    EXPECT_EQ(errorOf("3\n"), "s.txt:1: an event must follow the time");
    EXPECT_EQ(errorOf("3 mouse 1\n"), "s.txt:1: 'mouse' needs X and Y");
    EXPECT_EQ(errorOf("3 mouse 1 y\n"), "s.txt:1: 'y' is not a number (X and Y)");
    EXPECT_EQ(errorOf("3 scroll nan\n"), "s.txt:1: 'nan' is not a number (a wheel step count)");
    EXPECT_EQ(errorOf("3 resize 0 10\n"), "s.txt:1: 'resize' needs whole WIDTH and HEIGHT from 1 to 16384");
    EXPECT_EQ(errorOf("3 resize 10.5 10\n"), "s.txt:1: 'resize' needs whole WIDTH and HEIGHT from 1 to 16384");
    EXPECT_EQ(errorOf("3 button top press\n"), "s.txt:1: unknown mouse button 'top' (left, right, middle)");
    EXPECT_EQ(errorOf("3 button left hold\n"), "s.txt:1: 'hold': expected press or release");
    EXPECT_EQ(errorOf("3 key hyper+A\n"), "s.txt:1: unknown modifier 'hyper' (shift, ctrl, alt)");
    EXPECT_EQ(errorOf("3 quit now\n"), "s.txt:1: unexpected 'now' after 'quit'");
    EXPECT_EQ(errorOf("3 key\n"), "s.txt:1: 'key' needs a key name");
    EXPECT_NE(errorOf("99999999999999 quit\n").find("bad time"), std::string::npos);
}

TEST(Script, MissingFile) {
    try {
        readScript("/nonexistent/script.txt");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "/nonexistent/script.txt: cannot open script");
    }
}

TEST(CameraController, UntouchedCameraStaysExact) {
    Camera c;
    c.position = {0.1f, 1.3f, 17.7f};
    c.target = {0.3f, -0.2f, 0.0f};
    CameraController cc(c);
    for (int i = 0; i < 10; ++i) cc.update({}, 1.0 / 60);
    EXPECT_EQ(cc.camera().position, c.position);
    EXPECT_EQ(cc.camera().target, c.target);
}

TEST(CameraController, FlyMovesAlongTheViewAndLooks) {
    Camera c;
    c.position = {0, 0, 10};
    c.target = {0, 0, 0};
    CameraController cc(c);
    CameraInput forward;
    forward.forward = true;
    cc.update(forward, 1.0);
    EXPECT_NEAR(cc.camera().position.z, 10 - cc.speed(), 1e-4);
    EXPECT_NEAR(cc.camera().position.x, 0, 1e-5);
    // Looking right (cursor moves right) turns the view towards +x.
    CameraInput look;
    look.look = true;
    look.lookDx = 100;
    cc.update(look, 1.0 / 60);
    glm::vec3 dir = cc.camera().target - cc.camera().position;
    EXPECT_GT(dir.x, 0.1f);
    EXPECT_NEAR(glm::length(dir), 10.0f, 1e-3);  // the target stays at the same distance
    // Scrolling up makes flying faster.
    float before = cc.speed();
    CameraInput scroll;
    scroll.scroll = 2;
    cc.update(scroll, 1.0 / 60);
    EXPECT_GT(cc.speed(), before);
}

TEST(CameraController, OrbitKeepsTheTarget) {
    Camera c;
    c.position = {0, 2, 10};
    c.target = {1, 0, 0};
    CameraController cc(c);
    cc.setMode(CameraMode::Orbit);
    CameraInput drag;
    drag.look = true;
    drag.lookDx = 200;
    drag.lookDy = -50;
    cc.update(drag, 1.0 / 60);
    EXPECT_EQ(cc.camera().target, c.target);
    EXPECT_NEAR(glm::length(cc.camera().position - c.target), glm::length(c.position - c.target), 1e-3);
    EXPECT_GT(glm::length(cc.camera().position - c.position), 1.0f);
    CameraInput zoom;
    zoom.scroll = 3;  // closer
    cc.update(zoom, 1.0 / 60);
    EXPECT_LT(glm::length(cc.camera().position - c.target), glm::length(c.position - c.target));
}

}  // namespace
}  // namespace vb::view
