#include "view/renderer_cache.h"

namespace vb::view {

Renderer* RendererCache::find(const RendererKey& key) {
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        if (it->first == key) {
            entries_.splice(entries_.begin(), entries_, it);
            return entries_.front().second.get();
        }
    }
    return nullptr;
}

Renderer* RendererCache::insert(const RendererKey& key, std::unique_ptr<Renderer> renderer) {
    entries_.emplace_front(key, std::move(renderer));
    while (entries_.size() > capacity_) entries_.pop_back();
    return entries_.front().second.get();
}

void RendererCache::keepOnly(uint32_t width, uint32_t height) {
    entries_.remove_if([&](auto& e) { return e.first.width != width || e.first.height != height; });
}

}  // namespace vb::view
