#include "view/script.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include <GLFW/glfw3.h>  // key codes only: the parser links without GLFW
#include <fmt/format.h>

#include "core/error.h"

namespace vb::view {

namespace {

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

struct NamedKey {
    const char* name;
    int key;
};

const NamedKey kNamedKeys[] = {
    {"SPACE", GLFW_KEY_SPACE},         {"TAB", GLFW_KEY_TAB},
    {"ENTER", GLFW_KEY_ENTER},         {"ESCAPE", GLFW_KEY_ESCAPE},
    {"BACKSPACE", GLFW_KEY_BACKSPACE}, {"UP", GLFW_KEY_UP},
    {"DOWN", GLFW_KEY_DOWN},           {"LEFT", GLFW_KEY_LEFT},
    {"RIGHT", GLFW_KEY_RIGHT},         {"LEFT_SHIFT", GLFW_KEY_LEFT_SHIFT},
    {"LEFT_CONTROL", GLFW_KEY_LEFT_CONTROL}, {"LEFT_ALT", GLFW_KEY_LEFT_ALT},
};

bool parseNumber(const std::string& s, double& out) {
    if (s.empty()) return false;
    size_t used = 0;
    try {
        out = std::stod(s, &used);
    } catch (...) {
        return false;
    }
    return used == s.size() && std::isfinite(out);
}

}  // namespace

int keyByName(const std::string& name) {
    std::string n = upper(name);
    if (n.size() == 1 && n[0] >= 'A' && n[0] <= 'Z') return GLFW_KEY_A + (n[0] - 'A');
    if (n.size() == 1 && n[0] >= '0' && n[0] <= '9') return GLFW_KEY_0 + (n[0] - '0');
    if (n.size() >= 2 && n[0] == 'F' && std::all_of(n.begin() + 1, n.end(), ::isdigit)) {
        int f = std::stoi(n.substr(1));
        if (f >= 1 && f <= 12) return GLFW_KEY_F1 + f - 1;
    }
    for (auto& k : kNamedKeys)
        if (n == k.name) return k.key;
    return -1;
}

std::string keyName(int key) {
    if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z) return std::string(1, char('A' + key - GLFW_KEY_A));
    if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9) return std::string(1, char('0' + key - GLFW_KEY_0));
    if (key >= GLFW_KEY_F1 && key <= GLFW_KEY_F12) return fmt::format("F{}", key - GLFW_KEY_F1 + 1);
    for (auto& k : kNamedKeys)
        if (key == k.key) return k.name;
    return fmt::format("key {}", key);
}

std::vector<ScriptEvent> parseScript(const std::string& text, const std::string& file) {
    std::vector<ScriptEvent> events;
    std::istringstream in(text);
    std::string line;
    int lineNo = 0;
    for (; std::getline(in, line); ) {
        ++lineNo;
        if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::istringstream words(line);
        std::vector<std::string> w;
        for (std::string s; words >> s;) w.push_back(s);
        if (w.empty()) continue;
        auto fail = [&](const std::string& what) -> Error {
            return Error(fmt::format("{}:{}: {}", file, lineNo, what));
        };
        auto number = [&](size_t i, const char* what) {
            double v;
            if (i >= w.size()) throw fail(fmt::format("'{}' needs {}", w[1], what));
            if (!parseNumber(w[i], v)) throw fail(fmt::format("'{}' is not a number ({})", w[i], what));
            return v;
        };
        auto key = [&](const std::string& name) {
            int k = keyByName(name);
            if (k < 0) throw fail(fmt::format("unknown key '{}' (keys: A-Z, 0-9, F1-F12, SPACE, TAB, ENTER, ESCAPE, "
                                              "BACKSPACE, UP, DOWN, LEFT, RIGHT, LEFT_SHIFT, LEFT_CONTROL, LEFT_ALT)", name));
            return k;
        };

        ScriptEvent e;
        e.line = lineNo;
        // When: a frame number, or seconds with an 's' suffix.
        double when;
        const std::string& t = w[0];
        if (!t.empty() && (t.back() == 's' || t.back() == 'S')) {
            if (!parseNumber(t.substr(0, t.size() - 1), when) || when < 0)
                throw fail(fmt::format("bad time '{}' (seconds like 1.5s, or a frame number)", t));
            e.frame = uint64_t(std::llround(when / kScriptFrameSeconds));
        } else {
            if (t.empty() || !std::all_of(t.begin(), t.end(), ::isdigit) || t.size() > 12)
                throw fail(fmt::format("bad time '{}' (a frame number, or seconds like 1.5s)", t));
            e.frame = std::stoull(t);
        }
        if (w.size() < 2) throw fail("an event must follow the time");
        const std::string ev = lower(w[1]);
        size_t args = 0;
        if (ev == "key") {
            e.type = ScriptEvent::Type::Key;
            if (w.size() < 3) throw fail("'key' needs a key name");
            std::string name = w[2];
            // Modifiers before the key: shift+F12, ctrl+alt+S.
            for (size_t plus; (plus = name.find('+')) != std::string::npos && plus + 1 < name.size();) {
                std::string mod = lower(name.substr(0, plus));
                if (mod == "shift") e.mods |= GLFW_MOD_SHIFT;
                else if (mod == "ctrl") e.mods |= GLFW_MOD_CONTROL;
                else if (mod == "alt") e.mods |= GLFW_MOD_ALT;
                else throw fail(fmt::format("unknown modifier '{}' (shift, ctrl, alt)", mod));
                name = name.substr(plus + 1);
            }
            e.key = key(name);
            args = 1;
        } else if (ev == "press" || ev == "release") {
            e.type = ev == "press" ? ScriptEvent::Type::Press : ScriptEvent::Type::Release;
            if (w.size() < 3) throw fail(fmt::format("'{}' needs a key name", ev));
            e.key = key(w[2]);
            args = 1;
        } else if (ev == "mouse") {
            e.type = ScriptEvent::Type::Mouse;
            e.x = number(2, "X and Y");
            e.y = number(3, "X and Y");
            args = 2;
        } else if (ev == "button") {
            e.type = ScriptEvent::Type::Button;
            if (w.size() < 4) throw fail("'button' needs left|right|middle and press|release");
            std::string b = lower(w[2]), a = lower(w[3]);
            if (b == "left") e.button = GLFW_MOUSE_BUTTON_LEFT;
            else if (b == "right") e.button = GLFW_MOUSE_BUTTON_RIGHT;
            else if (b == "middle") e.button = GLFW_MOUSE_BUTTON_MIDDLE;
            else throw fail(fmt::format("unknown mouse button '{}' (left, right, middle)", w[2]));
            if (a != "press" && a != "release") throw fail(fmt::format("'{}': expected press or release", w[3]));
            e.down = a == "press";
            args = 2;
        } else if (ev == "scroll") {
            e.type = ScriptEvent::Type::Scroll;
            e.y = number(2, "a wheel step count");
            args = 1;
        } else if (ev == "resize") {
            e.type = ScriptEvent::Type::Resize;
            e.x = number(2, "WIDTH and HEIGHT");
            e.y = number(3, "WIDTH and HEIGHT");
            if (e.x < 1 || e.y < 1 || e.x > 16384 || e.y > 16384 || e.x != std::floor(e.x) || e.y != std::floor(e.y))
                throw fail("'resize' needs whole WIDTH and HEIGHT from 1 to 16384");
            args = 2;
        } else if (ev == "iconify") {
            e.type = ScriptEvent::Type::Iconify;
        } else if (ev == "restore") {
            e.type = ScriptEvent::Type::Restore;
        } else if (ev == "quit") {
            e.type = ScriptEvent::Type::Quit;
        } else {
            throw fail(fmt::format("unknown event '{}' (key, press, release, mouse, button, scroll, resize, iconify, "
                                   "restore, quit)", w[1]));
        }
        if (w.size() > 2 + args) throw fail(fmt::format("unexpected '{}' after '{}'", w[2 + args], w[1]));
        events.push_back(e);
    }
    std::stable_sort(events.begin(), events.end(), [](auto& a, auto& b) { return a.frame < b.frame; });
    return events;
}

std::vector<ScriptEvent> readScript(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(fmt::format("{}: cannot open script", path));
    std::stringstream ss;
    ss << f.rdbuf();
    return parseScript(ss.str(), path);
}

}  // namespace vb::view
