// glTF 2.0 loader: tinygltf parses, these files check and convert
// (gltf_loader_impl.h lists them). Images are decoded by our own callback
// (gltf_images.cpp) so an undecodable image costs its texture, not the file.
//
// Order of work: read the bytes ourselves (missing / directory / empty), check
// the GLB container, parse the JSON once with nlohmann to refuse glTF 1.0,
// unsupported required extensions, URIs leaving the folder and buffer views
// outside their buffers (tinygltf itself reads image buffer views without a
// bounds check), then let tinygltf build its Model, then check every accessor
// we read before reading it.
#include "scene/gltf_loader.h"

#include <algorithm>
#include <cctype>
#include <cstring>

#include <fmt/format.h>

#include "scene/gltf_loader_impl.h"

namespace vb {

bool isGltfPath(const std::string& path) {
    std::string lower = path;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    auto endsWith = [&](const std::string& suffix) {
        return lower.size() >= suffix.size() && lower.compare(lower.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    return endsWith(".gltf") || endsWith(".glb");
}

Scene loadGltf(const std::string& path) {
    try {
        return gltf::GltfLoader(path).load();
    } catch (const std::bad_alloc&) {
        throw Error(gltf::oneLine(path + ": out of memory while loading"));
    }
}

}  // namespace vb

namespace vb::gltf {

std::string oneLine(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        if (c == '\n' || c == '\r' || c == '\t') {
            if (!out.empty() && out.back() != ' ') out += ' ';
        } else {
            out += c;
        }
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}

Scene GltfLoader::load() {
    std::vector<uint8_t> bytes = readFile();
    bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    if (!glb && toLower(fs::path(path_).extension().string()) == ".glb")
        fail("truncated or not a binary glTF file (no 'glTF' magic at the start)");
    uint32_t glbLength = 0;
    std::string jsonText;
    uint64_t binChunkBytes = 0;
    bool hasBinChunk = false;
    if (glb) {
        parseGlbContainer(bytes, glbLength, jsonText, hasBinChunk, binChunkBytes);
    } else {
        jsonText.assign(bytes.begin(), bytes.end());
    }
    precheckJson(jsonText, glb, hasBinChunk, binChunkBytes);
    rewriteForTinygltf(bytes, glb, glbLength, jsonText);
    parseWithTinyGltf(bytes, glb, glbLength, jsonText);
    return convert();
}

std::string GltfLoader::toLower(std::string s) {
    for (char& c : s) c = char(std::tolower((unsigned char)c));
    return s;
}

void GltfLoader::warnOnce(const std::string& key, const std::string& message) {
    if (warnedOnce_.insert(key).second) warn(message);
}

Scene GltfLoader::convert() {
    scene_.name = fs::path(path_).stem().string();
    std::vector<int> parent = checkNodeGraph();
    std::vector<int> roots;
    if (!model_.scenes.empty()) {
        int s = model_.defaultScene >= 0 ? model_.defaultScene : 0;
        if (size_t(s) >= model_.scenes.size())
            fail(fmt::format("default scene {} does not exist (the file has {})", s, model_.scenes.size()));
        roots = model_.scenes[size_t(s)].nodes;
        for (int r : roots) {
            if (r < 0 || size_t(r) >= model_.nodes.size())
                fail(fmt::format("scene {} lists node {}, which does not exist", s, r));
            if (parent[size_t(r)] >= 0)
                fail(fmt::format("scene {} lists node {} as a root, but it is a child of node {}", s, r,
                                 parent[size_t(r)]));
        }
        std::set<int> unique(roots.begin(), roots.end());
        if (unique.size() != roots.size()) fail(fmt::format("scene {} lists a node twice", s));
        // The background `visbuf export` records (glTF has none): scene.extras.background, linear RGB.
        const tinygltf::Value& extras = model_.scenes[size_t(s)].extras;
        if (extras.IsObject() && extras.Has("background") && extras.Get("background").IsArray() &&
            extras.Get("background").ArrayLen() == 3) {
            glm::vec3 bg;
            for (int c = 0; c < 3; ++c) bg[c] = float(extras.Get("background").Get(c).GetNumberAsDouble());
            if (finite3(bg) && glm::all(glm::greaterThanEqual(bg, glm::vec3(0.0f)))) scene_.clearColor = bg;
        }
    } else {
        for (size_t i = 0; i < model_.nodes.size(); ++i)
            if (parent[i] < 0) roots.push_back(int(i));
    }
    for (int r : roots) visit(r, glm::mat4(1.0f), 0);
    if (!model_.animations.empty()) warnOnce("anim", "ignores animations (the scene is shown at rest)");
    if (skippedPrimitives_)
        warn(fmt::format("skipped {} point or line primitives (visbuf draws triangles)", skippedPrimitives_));
    if (scene_.instances.empty())
        fail(skippedPrimitives_ ? fmt::format("has no triangle meshes in its scene (only {} point or line "
                                              "primitives, which visbuf does not draw)",
                                              skippedPrimitives_)
                                : std::string("has no triangle meshes in its scene"));
    keepUsedExtras();
    Bounds b = worldBounds();
    setCamera(b);
    setLights(b);
    try {
        validateScene(scene_);
    } catch (const Error& e) {
        fail(e.what());
    }
    return std::move(scene_);
}

}  // namespace vb::gltf
