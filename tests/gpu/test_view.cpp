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

ProcessRun view(const std::string& args, const fs::path& dir, const std::string& env = "",
               const std::string& scene = "spheres") {
    // -a searches upwards from -n for a free display: starting from a number of
    // our own keeps tests that ctest runs in parallel from racing for one.
    const std::string server = std::to_string(100 + ::getpid() % 800);
    return shell(env + " xvfb-run -a -n " + server + " -s '-screen 0 1024x768x24' " + std::string(VB_VISBUF_EXE) +
                     " view --validate --scene " + scene + " --out-dir " + dir.string() + " " + args,
                 dir);
}

size_t lines(const std::string& s) { return size_t(std::count(s.begin(), s.end(), '\n')); }

#define REQUIRE_XVFB() \
    if (!haveXvfb()) GTEST_SKIP() << "xvfb-run not found: install xvfb and xauth (scripts/setup.sh) to test the viewer"

// Screenshots the viewer reported on stdout, in order.
struct Shot {
    std::string png, pipeline, samples, width, height, view;
};

std::vector<Shot> screenshots(const std::string& out) {
    std::vector<Shot> shots;
    std::regex re(R"(screenshot: (\S+) \((\w+), (\d+) spp, (\d+)x(\d+), view (\w+)\))");
    for (std::sregex_iterator it(out.begin(), out.end(), re), e; it != e; ++it)
        shots.push_back({(*it)[1], (*it)[2], (*it)[3], (*it)[4], (*it)[5], (*it)[6]});
    return shots;
}

std::vector<std::string> cameras(const std::string& out) {
    std::vector<std::string> files;
    std::regex re(R"(camera: (\S+\.json))");
    for (std::sregex_iterator it(out.begin(), out.end(), re), e; it != e; ++it) files.push_back((*it)[1]);
    return files;
}

// `visbuf render` of a screenshot's configuration from a saved camera.
Rgba8Image renderLike(const Shot& s, const std::string& camera, const fs::path& dir) {
    fs::path png = dir / ("render_" + s.view + ".png");
    std::string args = " render --validate --scene spheres --pipeline " + s.pipeline + " --samples " + s.samples +
                       " --width " + s.width + " --height " + s.height + " --out " + png.string();
    if (!camera.empty()) args += " --camera " + camera;
    if (s.view != "shaded") args += " --view " + s.view;
    ProcessRun r = shell(std::string(VB_VISBUF_EXE) + args, dir);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? readPng(png.string()) : Rgba8Image{};
}

TEST(View, ScriptedTourMatchesRender) {
    REQUIRE_XVFB();
    fs::path dir = scratch("tour");
    ProcessRun r = view("--width 320 --height 180 --script " + std::string(VB_SOURCE_DIR) + "/tests/view/tour.txt", dir);
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_EQ(r.err.find("validation error"), std::string::npos) << r.err;
    for (const char* seen : {"pipeline: gbuffer, 1 spp, 320x180", "pipeline: forward, 1 spp", "pipeline: forward, 4 spp",
                             "pipeline: visibility, 4 spp, 320x180", "swapchain: 400x220",
                             "pipeline: visibility, 4 spp, 400x220", "script: iconify\npaused: the window is minimised",
                             "script: restore\nresumed", "camera: orbit", "shaders reloaded", "visibility, 4 spp, 480x270",
                             "visibility, 4 spp, 640x360", "visibility, 4 spp, 80x45", "shading statistics",
                             "window capture:", "exit after 280 frames"})
        EXPECT_NE(r.out.find(seen), std::string::npos) << "missing '" << seen << "' in\n" << r.out;

    // C and F12 in the same frame: the k-th camera belongs to the k-th shaded or ids screenshot.
    std::vector<Shot> shots = screenshots(r.out);
    std::vector<std::string> cams = cameras(r.out);
    ASSERT_EQ(shots.size(), 3u) << r.out;
    ASSERT_EQ(cams.size(), 2u) << r.out;
    EXPECT_EQ(shots[0].view, "ids");
    EXPECT_EQ(shots[1].view, "lights");
    const Shot& last = shots[2];
    EXPECT_EQ(last.view + " " + last.pipeline + " " + last.samples + " " + last.width + "x" + last.height,
              "shaded gbuffer 4 320x180");

    // The debug view is the one `render --view` computes: the same IDs, exactly.
    Rgba8Image ids = readPng(shots[0].png), idsRef = renderLike(shots[0], cams[0], dir);
    ASSERT_EQ(ids.width, idsRef.width);
    EXPECT_LE(compareImages(ids, idsRef, 0).fractionOver, 0.001);

    // The final frame against `visbuf render` with the saved camera: the cross-pipeline tolerance.
    Rgba8Image a = readPng(last.png), b = renderLike(last, cams[1], dir);
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    ImageDifference d = compareImages(a, b, 4);
    EXPECT_GE(d.psnr, 40.0);
    EXPECT_LE(d.fractionOver, 0.001) << "max channel difference " << d.maxChannelDiff;
    // The camera moved during the tour: the scene's own camera gives another picture.
    EXPECT_LT(compareImages(a, renderLike(last, "", dir), 4).psnr, 30.0);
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

// The transparency method from the command line: oit in the visibility
// pipeline; F2 to the G-buffer, which lacks it, draws sorted there.
TEST(View, TransparencyMethodFromTheCommandLine) {
    REQUIRE_XVFB();
    fs::path dir = scratch("transparency");
    std::string script = writeScript(dir, "4 key F2\n");
    ProcessRun r = view("--width 160 --height 90 --transparency oit --frames 8 --script " + script, dir, "", "glass");
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_EQ(r.err.find("validation error"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("shading, oit transparency"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("pipeline: gbuffer, 1 spp, 160x90, sorted transparency"), std::string::npos) << r.out;
    if (!HasFailure()) fs::remove_all(dir);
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
