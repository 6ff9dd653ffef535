// Renderers the viewer has built, by (pipeline, samples, size, statistics),
// so switching back to a configuration never recompiles its pipelines.
#pragma once

#include <list>
#include <memory>

#include "render/renderer.h"

namespace vb::view {

struct RendererKey {
    PipelineKind pipeline = PipelineKind::Visibility;
    uint32_t samples = 1, width = 0, height = 0;
    ShadingStrategy shading = ShadingStrategy::Paper;
    TransparencyMethod transparency = TransparencyMethod::Sorted;
    bool shadingStats = false;
    bool operator==(const RendererKey&) const = default;
};

class RendererCache {
public:
    explicit RendererCache(size_t capacity) : capacity_(capacity) {}
    Renderer* find(const RendererKey& key);  // marks it most recently used
    // Takes a built renderer; drops the least recently used beyond the capacity.
    Renderer* insert(const RendererKey& key, std::unique_ptr<Renderer> renderer);
    void clear() { entries_.clear(); }
    void keepOnly(uint32_t width, uint32_t height);  // drops renderers of other sizes

private:
    size_t capacity_;
    std::list<std::pair<RendererKey, std::unique_ptr<Renderer>>> entries_;  // most recent first
};

}  // namespace vb::view
