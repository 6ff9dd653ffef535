// Host copies of the visibility pipeline's intermediate buffers (found in
// its frame graph by name), for tests, --dump-ids, statistics and the
// false-color debug views.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/image_io.h"
#include "render/renderer.h"

namespace vb {

struct WorklistReadback {
    uint32_t recordCount = 0;
    std::vector<uint32_t> tileCount, tileOffset;  // per material
    std::vector<uint32_t> dispatchX, dispatchY;   // per material (z = 1 checked on read)
    std::vector<std::pair<uint32_t, uint32_t>> records;  // (tile, material), in emission order
    std::vector<uint32_t> tileList;                      // packed, recordCount entries
    bool dispatchZOk = true;
};

// The bins shading strategy's bins (rank * materials + material), when it ran.
struct BinsReadback {
    std::vector<vbgl::BinWork> work;           // per bin
    std::vector<vbgl::DispatchArgs> dispatch;  // per bin
    std::vector<uint32_t> records;             // the bin records buffer, packed by bin
};

struct FrameReadback {
    uint32_t width = 0, height = 0, samples = 0, tilesX = 0, tilesY = 0;
    std::vector<glm::uvec2> ids;          // decoded (instance, triangle) per sample; background = all ones
    std::vector<glm::vec2> patchUv;       // scenes with patches: each sample's patch UV (id_encoding.h); else empty
    std::vector<uint32_t> instanceMaterial;
    WorklistReadback worklist;
    BinsReadback bins;
    std::vector<uint32_t> shadingCounts;  // per pixel, when FrameSettings::shadingStats
    std::vector<glm::vec2> barycentrics;  // per pixel, when FrameSettings::barycentrics
    std::vector<uint32_t> tileLightCount; // per tile
    std::vector<uint32_t> tileLights;     // per tile: count, point and spot counts, indices (vbgl::kTileLightStride uints)
    uint32_t droppedLights = 0;

    glm::uvec2 id(uint32_t x, uint32_t y, uint32_t s) const { return ids[(size_t(y) * width + x) * samples + s]; }
    // Average lights in the tile of each covered pixel; shading records per covered pixel.
    double lightsPerCoveredPixel() const;
    double shadingSamplesPerCoveredPixel() const;
    uint64_t coveredPixels() const;
};

// The transparent layers' per-pixel lists of --transparency oit
// (visibility/oit_visibility_pass.h) and their counters.
struct OitReadback {
    uint32_t capacity = 0;        // nodes the pool holds
    uint32_t requested = 0;       // fragments that asked for a node
    uint32_t overflowPixels = 0;  // pixels with more than kOitMaxLayers layers (those behind are dropped)
    uint32_t maxLayers = 0;       // the most layers of one pixel
    uint64_t layers = 0;          // layers in the lists, all pixels
    uint64_t listedPixels = 0;    // pixels with at least one layer (with `lists`)
    std::vector<uint32_t> heads;         // per pixel (with `lists`)
    std::vector<vbgl::OitNode> nodes;    // the pool (with `lists`)
    uint32_t dropped() const { return requested > capacity ? requested - capacity : 0; }  // the pool was full
    // Pixel (x, y)'s nodes, newest first, as the list links them.
    std::vector<vbgl::OitNode> list(uint32_t x, uint32_t y, uint32_t width) const;
};
// Null for a pipeline without the lists.
std::unique_ptr<OitReadback> readOit(const Context& ctx, const Renderer& pipeline, bool lists);

// After Renderer::render() of a pipeline with a visibility buffer and a
// worklist (the visibility pipeline, or one assembled from its passes).
FrameReadback readFrame(const Context& ctx, const Renderer& pipeline);
// Every raw sample of the visibility buffer: samples x (1 or 2) words, pixel-major, sample-major.
std::vector<uint32_t> readRawIds(const Context& ctx, const Renderer& pipeline);

enum class DebugView { Ids, Instances, Materials, Tiles, Samples, Lights };  // Lights: per-tile light list length
DebugView parseDebugView(const std::string& name);  // throws vb::Error listing the views
Rgba8Image renderDebugView(const FrameReadback& frame, DebugView view);

// --dump-ids: (instance, triangle) of every sample as little-endian uint32
// pairs, row-major, sample-major within a pixel, background 0xFFFFFFFF twice.
void writeIdDump(const std::string& path, const FrameReadback& frame);

}  // namespace vb
