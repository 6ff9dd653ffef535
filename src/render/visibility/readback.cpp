#include "render/visibility/readback.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include <fmt/format.h>
#include <glm/gtc/packing.hpp>

#include "render/visibility/worklist_pass.h"

namespace vb {

namespace {

uint32_t hash32(uint32_t x) {
    x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
    return x;
}

glm::vec3 hashColor(uint32_t key) {
    uint32_t h = hash32(key + 0x9e3779b9u);
    return glm::vec3(0.2f) + 0.8f * glm::vec3(h & 255, (h >> 8) & 255, (h >> 16) & 255) / 255.0f;
}

// Blue (low) to red (high).
glm::vec3 heat(float t) {
    t = std::clamp(t, 0.0f, 1.0f);
    return glm::clamp(glm::vec3(1.5f - std::abs(4.0f * t - 3.0f), 1.5f - std::abs(4.0f * t - 2.0f),
                                1.5f - std::abs(4.0f * t - 1.0f)), 0.0f, 1.0f);
}

uint8_t to8(float v) { return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

constexpr uint32_t kBg = vbgl::kBackgroundId;

}  // namespace

std::vector<uint32_t> readRawIds(const Context& ctx, const Renderer& r) {
    const Image* ids = r.visibilityIds();
    if (!ids) throw Error(fmt::format("the {} pipeline has no visibility buffer", r.name()), 1);
    const FrameSettings& s = r.settings();
    const uint32_t words = r.scene().ids().wide ? 2 : 1;
    const uint64_t samples = uint64_t(s.width) * s.height * s.samples;
    Buffer out(ctx, samples * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, Memory::Device,
               "id readback");
    Pipeline p(ctx.device(),
               {sceneSetBindings(),
                {{vbgl::kBindReadbackIds, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                 {vbgl::kBindReadbackOut, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}}},
               0);
    p.createCompute(s.samples > 1 ? spv::vis_readback_comp_ms1 : spv::vis_readback_comp_ms0);
    DescriptorPool pool(ctx.device(), 1);
    VkDescriptorSet set = pool.allocate(p.setLayout(vbgl::kSetPass));
    // The frame graph leaves the IDs sampled-readable (Renderer's export).
    DescriptorWriter(set)
        .sampled(vbgl::kBindReadbackIds, ids->view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, r.scene().nearestSampler())
        .storage(vbgl::kBindReadbackOut, out)
        .update(ctx.device());
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        bindSets(cmd, p, {r.scene().sceneSet(), set});
        vkCmdDispatch(cmd, (s.width + kTileWidth - 1) / kTileWidth, (s.height + kTileHeight - 1) / kTileHeight, 1);
    });
    auto pairs = readBufferAs<uint32_t>(ctx, out);
    if (words == 2) return pairs;
    std::vector<uint32_t> single(samples);
    for (uint64_t i = 0; i < samples; ++i) single[i] = pairs[2 * i];
    return single;
}

std::vector<vbgl::OitNode> OitReadback::list(uint32_t x, uint32_t y, uint32_t width) const {
    std::vector<vbgl::OitNode> out;
    uint32_t n = heads.at(size_t(y) * width + x);
    for (uint32_t prev = n + 1; n != vbgl::kOitEnd && n < prev && n < nodes.size(); prev = n, n = nodes[n].next)
        out.push_back(nodes[n]);
    return out;
}

std::unique_ptr<OitReadback> readOit(const Context& ctx, const Renderer& p, bool lists) {
    const FrameGraph& g = p.graph();
    const Buffer* counters = g.findBuffer(res::kOitCounters);
    if (!counters) return nullptr;
    auto out = std::make_unique<OitReadback>();
    const Buffer& nodes = g.buffer(res::kOitNodes);
    out->capacity = uint32_t(nodes.size() / sizeof(vbgl::OitNode));
    const auto c = readBufferAs<vbgl::OitCounters>(ctx, *counters).at(0);
    out->requested = c.nodes;
    out->overflowPixels = c.overflowPixels;
    out->maxLayers = c.maxLayers;
    out->layers = c.layers;
    if (lists) {
        out->heads = readBufferAs<uint32_t>(ctx, g.buffer(res::kOitHeads));
        out->nodes = readBufferAs<vbgl::OitNode>(ctx, nodes);
        out->listedPixels = uint64_t(std::count_if(out->heads.begin(), out->heads.end(),
                                                   [](uint32_t h) { return h != vbgl::kOitEnd; }));
    }
    return out;
}

FrameReadback readFrame(const Context& ctx, const Renderer& p) {
    const FrameSettings& s = p.settings();
    const GpuScene& gs = p.scene();
    const Scene& scene = gs.scene();
    const FrameGraph& g = p.graph();
    if (!g.findBuffer(res::kWorklistCounters) || !g.findBuffer(res::kTileLights))
        throw Error(fmt::format("the {} pipeline has no worklist and light lists to read back", p.name()), 1);
    FrameReadback f;
    f.width = s.width;
    f.height = s.height;
    f.samples = s.samples;
    f.tilesX = (s.width + kTileWidth - 1) / kTileWidth;
    f.tilesY = (s.height + kTileHeight - 1) / kTileHeight;
    for (auto& inst : scene.instances) f.instanceMaterial.push_back(inst.material);

    // Decode on the host with the same header the shaders use.
    auto raw = readRawIds(ctx, p);
    const IdLayout& layout = gs.ids();
    const size_t n = size_t(s.width) * s.height * s.samples;
    f.ids.resize(n);
    if (layout.patchUv) f.patchUv.resize(n);
    for (size_t i = 0; i < n; ++i) {
        glm::uvec2 r = layout.wide ? glm::uvec2(raw[2 * i], raw[2 * i + 1]) : glm::uvec2(raw[i], 0u);
        if (layout.patchUv) f.patchUv[i] = glm::unpackHalf2x16(r.y);
        f.ids[i] = vbgl::decodeVisId(r, layout.triangleBits, layout.mode());
        // As the shaders do: an ID outside the scene (a corrupted buffer) is background.
        if (f.ids[i].x != kBg && (f.ids[i].x >= scene.instances.size() ||
                                  f.ids[i].y >= scene.meshes[scene.instances[f.ids[i].x].mesh].triangleCount()))
            f.ids[i] = glm::uvec2(kBg);
    }

    const uint32_t materials = uint32_t(scene.materials.size());
    auto work = readBufferAs<uint32_t>(ctx, g.buffer(res::kWorklistCounters));
    WorklistReadback& w = f.worklist;
    w.recordCount = work[0];
    for (uint32_t m = 0; m < materials; ++m) {
        w.tileCount.push_back(work[4 + 4 * m]);
        w.tileOffset.push_back(work[4 + 4 * m + 1]);
    }
    auto args = readBufferAs<vbgl::DispatchArgs>(ctx, g.buffer(res::kDispatchArgs));
    for (uint32_t m = 0; m < materials; ++m) {
        w.dispatchX.push_back(args[m].x);
        w.dispatchY.push_back(args[m].y);
        w.dispatchZOk = w.dispatchZOk && args[m].z == 1;
    }
    const uint32_t kept = std::min(w.recordCount, WorklistPass::recordCapacity(gs, s));
    auto records = readBufferAs<uint32_t>(ctx, g.buffer(res::kWorklistRecords));
    for (uint32_t i = 0; i < kept; ++i) w.records.push_back({records[2 * i], records[2 * i + 1]});
    auto tiles = readBufferAs<uint32_t>(ctx, g.buffer(res::kTileList));
    w.tileList.assign(tiles.begin(), tiles.begin() + kept);

    if (g.findBuffer(res::kBinWork)) {
        f.bins.work = readBufferAs<vbgl::BinWork>(ctx, g.buffer(res::kBinWork));
        f.bins.dispatch = readBufferAs<vbgl::DispatchArgs>(ctx, g.buffer(res::kBinDispatchArgs));
        f.bins.records = readBufferAs<uint32_t>(ctx, g.buffer(res::kBinRecords));
    }
    if (s.shadingStats) f.shadingCounts = readBufferAs<uint32_t>(ctx, g.buffer(res::kShadingCounts));
    if (s.barycentrics) f.barycentrics = readBufferAs<glm::vec2>(ctx, g.buffer(res::kBarycentrics));
    f.tileLights = readBufferAs<uint32_t>(ctx, g.buffer(res::kTileLights));
    for (uint32_t t = 0; t < f.tilesX * f.tilesY; ++t) f.tileLightCount.push_back(f.tileLights[size_t(t) * vbgl::kTileLightStride]);
    f.droppedLights = readBufferAs<uint32_t>(ctx, g.buffer(res::kLightStats))[0];
    return f;
}

uint64_t FrameReadback::coveredPixels() const {
    uint64_t covered = 0;
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x)
            for (uint32_t s = 0; s < samples; ++s)
                if (id(x, y, s).x != kBg) { ++covered; break; }
    return covered;
}

double FrameReadback::lightsPerCoveredPixel() const {
    uint64_t covered = 0, lights = 0;
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x)
            for (uint32_t s = 0; s < samples; ++s)
                if (id(x, y, s).x != kBg) {
                    ++covered;
                    lights += tileLightCount[(y / vbgl::kTileHeight) * tilesX + x / vbgl::kTileWidth];
                    break;
                }
    return covered ? double(lights) / double(covered) : 0.0;
}

double FrameReadback::shadingSamplesPerCoveredPixel() const {
    uint64_t covered = coveredPixels(), total = 0;
    for (uint32_t c : shadingCounts) total += c;
    return covered ? double(total) / double(covered) : 0.0;
}

DebugView parseDebugView(const std::string& name) {
    if (name == "ids") return DebugView::Ids;
    if (name == "instances") return DebugView::Instances;
    if (name == "materials") return DebugView::Materials;
    if (name == "tiles") return DebugView::Tiles;
    if (name == "samples") return DebugView::Samples;
    if (name == "lights") return DebugView::Lights;
    throw Error(fmt::format("unknown view '{}' (views: ids, instances, materials, tiles, samples, lights)", name));
}

Rgba8Image renderDebugView(const FrameReadback& f, DebugView view) {
    Rgba8Image img{f.width, f.height, std::vector<uint8_t>(size_t(f.width) * f.height * 4, 255)};
    // Tiles: how many materials' worklists hold each tile (1 = blue ... 8+ = red).
    std::vector<uint32_t> materialsPerTile(size_t(f.tilesX) * f.tilesY, 0);
    for (uint32_t t : f.worklist.tileList)
        if (t < materialsPerTile.size()) materialsPerTile[t]++;
    for (uint32_t y = 0; y < f.height; ++y) {
        for (uint32_t x = 0; x < f.width; ++x) {
            glm::vec3 c(0.0f);
            if (view == DebugView::Tiles) {
                uint32_t n = materialsPerTile[(y / vbgl::kTileHeight) * f.tilesX + x / vbgl::kTileWidth];
                c = n == 0 ? glm::vec3(0.0f) : heat(float(n - 1) / 7.0f);
                if (x % vbgl::kTileWidth == 0 || y % vbgl::kTileHeight == 0) c *= 0.6f;  // tile grid
            } else if (view == DebugView::Lights) {
                // Lights in the tile's list: 0 black, 1 blue ... 64+ red (the paper's scenes average about 30).
                uint32_t n = f.tileLightCount[(y / vbgl::kTileHeight) * f.tilesX + x / vbgl::kTileWidth];
                c = n == 0 ? glm::vec3(0.0f) : heat(float(n - 1) / 63.0f);
                if (x % vbgl::kTileWidth == 0 || y % vbgl::kTileHeight == 0) c *= 0.6f;  // tile grid
            } else if (view == DebugView::Samples) {
                uint32_t n = f.shadingCounts.empty() ? 0 : f.shadingCounts[size_t(y) * f.width + x];
                c = n == 0 ? glm::vec3(0.0f) : heat(float(n - 1) / float(std::max(1u, f.samples - 1)));
            } else {
                // Average of the samples' colors, so edges show the coverage split.
                for (uint32_t s = 0; s < f.samples; ++s) {
                    glm::uvec2 id = f.id(x, y, s);
                    if (id.x == kBg) continue;
                    uint32_t key = view == DebugView::Ids ? hash32(id.x) ^ id.y
                                 : view == DebugView::Instances ? id.x
                                 : f.instanceMaterial[id.x];
                    c += hashColor(key);
                }
                c /= float(f.samples);
            }
            uint8_t* px = &img.pixels[(size_t(y) * f.width + x) * 4];
            px[0] = to8(c.r), px[1] = to8(c.g), px[2] = to8(c.b);
        }
    }
    return img;
}

void writeIdDump(const std::string& path, const FrameReadback& f) {
    std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "wb"), &std::fclose);
    if (!file) throw Error(fmt::format("{}: cannot open for writing", path));
    std::vector<uint32_t> words;
    words.reserve(f.ids.size() * 2);
    for (auto& id : f.ids) words.push_back(id.x), words.push_back(id.y);  // little-endian hosts only (x86, arm)
    if (std::fwrite(words.data(), 4, words.size(), file.get()) != words.size())
        throw Error(fmt::format("{}: write failed", path));
}

}  // namespace vb
