// `visbuf view` driven by --script under Xvfb (xvfb-run) with --validate: a
// tour through every pipeline, sample count, debug view, a resize, a
// minimise/restore (done as a window manager would, Xvfb has none) and a
// shader reload; its F12 screenshot must match `visbuf render` of the saved
// camera within the cross-pipeline tolerance. Skipped where xvfb-run is
// missing (Debian: xvfb, xauth; scripts/setup.sh installs them).
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "core/image_compare.h"
#include "core/image_io.h"

namespace vb::test {
namespace {

namespace fs = std::filesystem;

struct ProcessRun {
    int status = -1;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// A fresh folder per test for the viewer's screenshots and cameras.
fs::path scratch(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("visbuf_view_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

ProcessRun shell(const std::string& command, const fs::path& dir) {
    ProcessRun r;
    fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
    int st = std::system((command + " >" + out.string() + " 2>" + err.string()).c_str());
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

bool haveXvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

std::string writeScript(const fs::path& dir, const std::string& text) {
    fs::path p = dir / "script.txt";
    std::ofstream(p) << text;
    return p.string();
}

ProcessRun view(const std::string& args, const fs::path& dir, const std::string& env = "") {
    // -a searches upwards from -n for a free display: starting from a number of
    // our own keeps tests that ctest runs in parallel from racing for one.
    const std::string server = std::to_string(100 + ::getpid() % 800);
    return shell(env + " xvfb-run -a -n " + server + " -s '-screen 0 1024x768x24' " + std::string(VB_VISBUF_EXE) +
                     " view --validate --scene spheres --out-dir " + dir.string() + " " + args,
                 dir);
}

size_t lines(const std::string& s) { return size_t(std::count(s.begin(), s.end(), '\n')); }

#define REQUIRE_XVFB() \
    if (!haveXvfb()) GTEST_SKIP() << "xvfb-run not found: install xvfb and xauth (scripts/setup.sh) to test the viewer"

TEST(View, ScriptedTourMatchesRender) {
    REQUIRE_XVFB();
    fs::path dir = scratch("tour");
    ProcessRun r = view("--width 320 --height 180 --script " + std::string(VB_SOURCE_DIR) + "/tests/view/tour.txt", dir);
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_EQ(r.err.find("validation error"), std::string::npos) << r.err;
    for (const char* seen : {"pipeline: gbuffer, 1 spp, 320x180", "pipeline: forward, 1 spp", "pipeline: forward, 4 spp",
                             "pipeline: visibility, 4 spp, 320x180", "swapchain: 400x220", "pipeline: visibility, 4 spp, 400x220",
                             "script: iconify\npaused: the window is minimised", "script: restore\nresumed", "camera: orbit", "shaders reloaded", "visibility, 4 spp, 480x270", "visibility, 4 spp, 640x360", "visibility, 4 spp, 80x45", "shading statistics", "view lights", "window capture:",
                             "exit after 280 frames"})
        EXPECT_NE(r.out.find(seen), std::string::npos) << "missing '" << seen << "' in\n" << r.out;

    std::smatch m;
    std::regex shot(R"(screenshot: (\S+) \((\w+), (\d+) spp, (\d+)x(\d+), view shaded\))");
    std::regex cam(R"(camera: (\S+\.json))");
    std::string out = r.out;
    ASSERT_TRUE(std::regex_search(out, m, cam)) << out;
    std::string camera = m[1];
    ASSERT_TRUE(std::regex_search(out, m, shot)) << out;
    std::string png = m[1], pipeline = m[2], samples = m[3], width = m[4], height = m[5];
    EXPECT_EQ(pipeline, "gbuffer");
    EXPECT_EQ(samples, "4");
    EXPECT_EQ(width + "x" + height, "320x180");

    // The same frame from `visbuf render` with the saved camera.
    fs::path ref = dir / "render.png";
    ProcessRun rr = shell(std::string(VB_VISBUF_EXE) + " render --validate --scene spheres --pipeline " + pipeline + " --samples " +
                       samples + " --width " + width + " --height " + height + " --camera " + camera + " --out " + ref.string(),
                   dir);
    ASSERT_EQ(rr.status, 0) << rr.err;
    Rgba8Image a = readPng(png), b = readPng(ref.string());
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    ImageDifference d = compareImages(a, b, 4);
    EXPECT_GE(d.psnr, 40.0);
    EXPECT_LE(d.fractionOver, 0.001) << "max channel difference " << d.maxChannelDiff;
    // The camera moved during the tour: the scene's own camera gives another picture.
    fs::path home = dir / "home.png";
    ASSERT_EQ(shell(std::string(VB_VISBUF_EXE) + " render --scene spheres --pipeline gbuffer --samples 4 --width 320 "
                    "--height 180 --out " + home.string(), dir).status, 0);
    EXPECT_LT(compareImages(a, readPng(home.string()), 4).psnr, 30.0);
    if (!HasFailure()) fs::remove_all(dir);
}

// With the overlay hidden, the window shows exactly the screenshot: the blit
// encodes linear color to sRGB as readColorRGBA8 does, through an sRGB
// swapchain (presenting with vsync) or through the sRGB sibling image of a
// UNORM one (immediate), with synchronization validation on. Also: a failing shader rebuild keeps the
// running pipeline and the viewer exits 0.
TEST(View, WindowShowsTheRenderedPicture) {
    REQUIRE_XVFB();
    for (const char* format : {"srgb", "unorm"}) {
        SCOPED_TRACE(format);
        fs::path dir = scratch(std::string("window_") + format);
        std::string script = writeScript(dir, "2 key R\n6 key F12\n6 key shift+F12\n8 quit\n");
        const bool srgb = std::string(format) == "srgb";
        ProcessRun r = view(std::string("--width 200 --height 120 --hide-overlay --pipeline forward ") +
                                (srgb ? "--vsync " : "") + "--surface-format " + format +
                         " --reload-command 'echo \"shader.glsl:1: error: broken\"; exit 1' --script " + script,
                     dir, "VISBUF_SYNC_VALIDATION=1");
        ASSERT_EQ(r.status, 0) << r.out << r.err;
        EXPECT_EQ(r.err.find("validation error"), std::string::npos) << r.err;
        EXPECT_NE(r.out.find("shader reload failed (status 1)"), std::string::npos) << r.out;
        if (srgb) {
            EXPECT_NE(r.out.find("fifo (vsync), "), std::string::npos) << r.out;
        }
        EXPECT_NE(r.out.find(srgb ? "8_SRGB" : "8_UNORM"), std::string::npos) << r.out;
        std::smatch m;
        std::string out = r.out;
        ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(screenshot: (\S+))"))) << out;
        Rgba8Image shot = readPng(m[1]);
        ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(window capture: (\S+) \(\d+x\d+, without overlay\))"))) << out;
        Rgba8Image window = readPng(m[1]);
        ASSERT_EQ(window.width, shot.width);
        ASSERT_EQ(window.height, shot.height);
        ImageDifference d = compareImages(shot, window, 1);
        EXPECT_LE(d.maxChannelDiff, 1) << "PSNR " << d.psnr;
        if (!HasFailure()) fs::remove_all(dir);
    }
}

TEST(View, BadInputIsOneLineAndStatus2) {
    fs::path dir = scratch("bad");
    const std::string exe = VB_VISBUF_EXE;
    std::string bad = writeScript(dir, "# fine\n10 key F2\n20 kez F3\n");
    ProcessRun r = shell(exe + " view --script " + bad, dir);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("script.txt:3: unknown event 'kez'"), std::string::npos) << r.err;

    std::string badKey = writeScript(dir, "5 press NOPE\n");
    r = shell(exe + " view --script " + badKey, dir);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("script.txt:1: unknown key 'NOPE'"), std::string::npos) << r.err;

    r = shell(exe + " view --script " + (dir / "missing.txt").string(), dir);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("cannot open script"), std::string::npos) << r.err;

    // No display: GLFW cannot initialise.
    r = shell("env -u DISPLAY -u WAYLAND_DISPLAY " + exe + " view --frames 1", dir);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("cannot open a window"), std::string::npos) << r.err;
    if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace vb::test
