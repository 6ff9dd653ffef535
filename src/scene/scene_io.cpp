#include "scene/scene_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace vb {

namespace {

using nlohmann::json;

const char* const kCameraFields[] = {"position", "target", "up", "fov_y_degrees", "near", "far"};

const json& field(const json& j, const char* name) {
    auto it = j.find(name);
    if (it == j.end()) throw Error(fmt::format("missing field '{}'", name));
    return *it;
}

float number(const json& j, const char* name) {
    const json& v = field(j, name);
    if (!v.is_number()) throw Error(fmt::format("field '{}' must be a number", name));
    double d = v.get<double>();
    // The parser rejects double overflow (1e999); 1e39 still overflows a float.
    if (!std::isfinite(d) || !std::isfinite(float(d))) throw Error(fmt::format("field '{}' is not finite", name));
    return float(d);
}

glm::vec3 vec3(const json& j, const char* name) {
    const json& v = field(j, name);
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
        throw Error(fmt::format("field '{}' must be an array of 3 numbers", name));
    glm::vec3 r;
    for (int i = 0; i < 3; ++i) {
        double d = v[i].get<double>();
        if (!std::isfinite(d) || !std::isfinite(float(d))) throw Error(fmt::format("field '{}' is not finite", name));
        r[i] = float(d);
    }
    return r;
}

// Shortest decimal that reads back as the same float: files stay readable
// ("0.1", not "0.10000000149011612") and round-trip exactly.
double tidy(float f) { return std::stod(fmt::format("{}", f)); }

json array(const glm::vec3& v) { return json::array({tidy(v.x), tidy(v.y), tidy(v.z)}); }

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

Camera readCameraFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot open", path));
    std::stringstream text;
    text << in.rdbuf();
    try {
        json j;
        try {
            j = json::parse(text.str());
        } catch (const json::exception& e) {  // syntax errors and number overflow
            throw Error(fmt::format("not valid JSON: {}", e.what()));
        }
        if (!j.is_object()) throw Error("top level must be a JSON object");
        for (const auto& item : j.items()) {
            bool known = false;
            for (const char* f : kCameraFields) known = known || item.key() == f;
            if (!known) throw Error(fmt::format("unknown field '{}'", item.key()));
        }
        Camera c;
        c.position = vec3(j, "position");
        c.target = vec3(j, "target");
        c.up = vec3(j, "up");
        c.fovYDegrees = number(j, "fov_y_degrees");
        c.nearPlane = number(j, "near");
        c.farPlane = number(j, "far");
        validateCamera(c);
        return c;
    } catch (const Error& e) {
        throw Error(fmt::format("{}: {}", path, e.what()), e.exitCode);
    }
}

void writeCameraFile(const std::string& path, const Camera& camera) {
    json j;
    j["position"] = array(camera.position);
    j["target"] = array(camera.target);
    j["up"] = array(camera.up);
    j["fov_y_degrees"] = tidy(camera.fovYDegrees);
    j["near"] = tidy(camera.nearPlane);
    j["far"] = tidy(camera.farPlane);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << j.dump(2) << "\n";
    out.close();
    if (!out) throw Error(fmt::format("{}: cannot write", path));
}

void exportObj(const Scene& scene, float time, const std::string& objPath) {
    validateScene(scene);  // the loops below trust every index
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(objPath.c_str(), "wb"));
    if (!file) throw Error(fmt::format("{}: cannot open for writing", objPath));
    // Formatting into one buffer and writing it in large blocks keeps the
    // 1.4 M-vertex warehouse export to about a second.
    fmt::memory_buffer buf;
    bool ok = true;
    auto flush = [&](size_t threshold) {
        if (buf.size() < threshold) return;
        ok = ok && std::fwrite(buf.data(), 1, buf.size(), file.get()) == buf.size();
        buf.clear();
    };
    auto out = std::back_inserter(buf);
    fmt::format_to(out, "# visbuf scene '{}' at time {}\n", scene.name, time);
    uint64_t base = 1;  // OBJ indices are 1-based and global across objects
    for (size_t id = 0; id < scene.instances.size(); ++id) {
        const Instance& inst = scene.instances[id];
        const Mesh& mesh = scene.meshes[inst.mesh];
        fmt::format_to(out, "o instance_{}\nusemtl {}\n", id, scene.materials[inst.material].name);
        glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(inst.transform)));
        for (const Vertex& v : mesh.vertices) {
            glm::vec3 p = worldPosition(scene, inst, v, time);
            fmt::format_to(out, "v {} {} {}\n", p.x, p.y, p.z);
        }
        for (const Vertex& v : mesh.vertices) {
            glm::vec3 n = normalMatrix * v.normal;
            float len = glm::length(n);
            if (len > 0) n /= len;
            fmt::format_to(out, "vn {} {} {}\n", n.x, n.y, n.z);
        }
        for (const Vertex& v : mesh.vertices) fmt::format_to(out, "vt {} {}\n", v.uv.x, v.uv.y);
        for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
            uint64_t a = base + mesh.indices[i], b = base + mesh.indices[i + 1], c = base + mesh.indices[i + 2];
            fmt::format_to(out, "f {0}/{0}/{0} {1}/{1}/{1} {2}/{2}/{2}\n", a, b, c);
            flush(1 << 22);
        }
        base += mesh.vertices.size();
        flush(1 << 22);
    }
    flush(0);
    ok = std::fclose(file.release()) == 0 && ok;  // a full disk may only show at close
    if (!ok) throw Error(fmt::format("{}: write failed", objPath));

    std::string cameraPath = std::filesystem::path(objPath).replace_extension(".camera.json").string();
    writeCameraFile(cameraPath, scene.camera);
}

}  // namespace vb
