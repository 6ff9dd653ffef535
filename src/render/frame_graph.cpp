#include "render/frame_graph.h"

#include <algorithm>
#include <queue>
#include <set>

#include <fmt/format.h>

namespace vb {

namespace {

bool isShaderUse(Use u) {
    return u == Use::Sampled || u == Use::StorageRead || u == Use::StorageWrite || u == Use::StorageReadWrite;
}
bool isAttachmentUse(Use u) {
    return u == Use::ColorTarget || u == Use::DepthTarget || u == Use::DepthTest || u == Use::ColorTargetLoad ||
           u == Use::DepthTargetLoad;
}
bool isTransferUse(Use u) { return u == Use::TransferDst || u == Use::TransferSrc; }

bool reads(Use u) {
    return u == Use::DepthTarget || u == Use::ColorTargetLoad || u == Use::DepthTargetLoad || u == Use::DepthTest || u == Use::Sampled || u == Use::StorageRead ||
           u == Use::StorageReadWrite || u == Use::IndirectArgs || u == Use::IndexRead || u == Use::TransferSrc;
}
bool writes(Use u) {
    return u == Use::ColorTarget || u == Use::DepthTarget || u == Use::ColorTargetLoad || u == Use::DepthTargetLoad ||
           u == Use::StorageWrite || u == Use::StorageReadWrite ||
           u == Use::TransferDst;
}
// The previous contents do not matter (an image may start from UNDEFINED).
bool discards(Use u) { return u == Use::ColorTarget || u == Use::DepthTarget || u == Use::TransferDst; }

const char* useName(Use u) {
    switch (u) {
        case Use::ColorTarget: return "color target";
        case Use::DepthTarget: return "depth target";
        case Use::DepthTest: return "depth test";
        case Use::ColorTargetLoad: return "color target (loaded)";
        case Use::DepthTargetLoad: return "depth target (loaded)";
        case Use::Sampled: return "sampled";
        case Use::StorageRead: return "storage read";
        case Use::StorageWrite: return "storage write";
        case Use::StorageReadWrite: return "storage read-write";
        case Use::IndirectArgs: return "indirect arguments";
        case Use::IndexRead: return "index read";
        case Use::TransferDst: return "transfer destination";
        case Use::TransferSrc: return "transfer source";
    }
    return "?";
}

VkPipelineStageFlags2 stages(Use u, StepKind kind) {
    switch (u) {
        case Use::ColorTarget:
        case Use::ColorTargetLoad: return VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
        case Use::DepthTarget:
        case Use::DepthTargetLoad:
        case Use::DepthTest:
            return VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
        case Use::IndirectArgs: return VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT;
        case Use::IndexRead: return VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT;
        case Use::TransferDst:
        case Use::TransferSrc: return VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;
        default:
            return kind == StepKind::Compute ? VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT
                                             : VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    }
}

VkAccessFlags2 access(Use u) {
    switch (u) {
        case Use::ColorTarget:
        case Use::ColorTargetLoad: return VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT;
        case Use::DepthTarget:
        case Use::DepthTargetLoad:
            return VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
        case Use::DepthTest: return VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT;
        case Use::Sampled: return VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
        case Use::StorageRead: return VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
        case Use::StorageWrite: return VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
        case Use::StorageReadWrite: return VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
        case Use::IndirectArgs: return VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT;
        case Use::IndexRead: return VK_ACCESS_2_INDEX_READ_BIT;
        case Use::TransferDst: return VK_ACCESS_2_TRANSFER_WRITE_BIT;
        case Use::TransferSrc: return VK_ACCESS_2_TRANSFER_READ_BIT;
    }
    return 0;
}

constexpr VkAccessFlags2 kWriteAccess = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                                        VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                                        VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT |
                                        VK_ACCESS_2_MEMORY_WRITE_BIT;

VkImageUsageFlags imageUsage(Use u) {
    switch (u) {
        case Use::ColorTarget:
        case Use::ColorTargetLoad: return VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
        case Use::DepthTarget:
        case Use::DepthTargetLoad:
        case Use::DepthTest: return VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
        case Use::Sampled: return VK_IMAGE_USAGE_SAMPLED_BIT;
        case Use::TransferDst: return VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        case Use::TransferSrc: return VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        default: return VK_IMAGE_USAGE_STORAGE_BIT;
    }
}

VkBufferUsageFlags bufferUsage(Use u) {
    switch (u) {
        case Use::IndirectArgs: return VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;
        case Use::IndexRead: return VK_BUFFER_USAGE_INDEX_BUFFER_BIT;
        case Use::TransferDst: return VK_BUFFER_USAGE_TRANSFER_DST_BIT;
        case Use::TransferSrc: return VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
        default: return VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    }
}

}  // namespace

struct FrameGraph::Resource {
    std::string name;
    bool isImage = false;
    ImageDesc desc;
    VkDeviceSize bytes = 0;
    VkBufferUsageFlags bufferUsage = 0;
    Image image;
    Buffer buffer;
    // Synchronization state, carried from step to step and frame to frame.
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags2 writeStages = 0;  // the last write (or layout transition)
    VkAccessFlags2 writeAccess = 0;
    VkPipelineStageFlags2 visibleStages = 0;  // where the last write is already visible
    VkAccessFlags2 visibleAccess = 0;
    VkPipelineStageFlags2 readStages = 0;  // reads since the last write (a later write waits for them)
};

struct FrameGraph::Barriers {
    std::vector<VkImageMemoryBarrier2> images;
    std::vector<VkBufferMemoryBarrier2> buffers;
};

FrameGraph::FrameGraph(const Context& ctx) : ctx_(ctx) {}
FrameGraph::~FrameGraph() = default;

void FrameGraph::createImage(const std::string& name, const ImageDesc& desc) {
    if (compiled_ || byName_.count(name)) throw Error(fmt::format("frame graph: resource '{}' created twice", name), 1);
    auto r = std::make_unique<Resource>();
    r->name = name;
    r->isImage = true;
    r->desc = desc;
    r->desc.name = name;
    byName_[name] = r.get();
    resources_.push_back(std::move(r));
}

void FrameGraph::createBuffer(const std::string& name, VkDeviceSize bytes, VkBufferUsageFlags extraUsage) {
    if (compiled_ || byName_.count(name)) throw Error(fmt::format("frame graph: resource '{}' created twice", name), 1);
    auto r = std::make_unique<Resource>();
    r->name = name;
    r->bytes = bytes;
    // Every buffer can be read back (tests, statistics, debug views).
    r->bufferUsage = extraUsage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    byName_[name] = r.get();
    resources_.push_back(std::move(r));
}

void FrameGraph::addStep(Step step) {
    if (compiled_) throw Error("frame graph: step added after compile", 1);
    steps_.push_back(std::move(step));
}

void FrameGraph::exportImage(const std::string& name, VkImageLayout layout, VkImageUsageFlags usage) {
    resource(name).desc.usage |= usage;
    exports_.push_back({name, layout});
}

FrameGraph::Resource& FrameGraph::resource(const std::string& name) {
    auto it = byName_.find(name);
    if (it == byName_.end()) throw Error(fmt::format("frame graph: no resource named '{}'", name), 1);
    return *it->second;
}

const FrameGraph::Resource& FrameGraph::resource(const std::string& name) const {
    auto it = byName_.find(name);
    if (it == byName_.end()) throw Error(fmt::format("frame graph: no resource named '{}'", name), 1);
    return *it->second;
}

VkImageLayout FrameGraph::layout(Use use) {
    switch (use) {
        case Use::ColorTarget:
        case Use::ColorTargetLoad: return VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        case Use::DepthTarget:
        case Use::DepthTargetLoad: return VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        case Use::DepthTest: return VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL;
        case Use::Sampled: return VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
        case Use::TransferDst: return VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
        case Use::TransferSrc: return VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        default: return VK_IMAGE_LAYOUT_GENERAL;
    }
}

// The order: a stable topological sort of the declared steps. Per resource,
// steps see each other in declaration order: a step that only reads it runs
// after the writes declared before it, and a write waits for the steps
// declared before it. A read declared before every write runs after all of
// them (the last contents).
void FrameGraph::orderSteps() {
    const size_t n = steps_.size();
    std::vector<std::set<uint32_t>> after(n);  // after[i]: steps that must run before step i
    for (auto& res : resources_) {
        std::vector<std::pair<uint32_t, bool>> users;  // (step, writes), in declaration order
        for (uint32_t i = 0; i < n; ++i)
            for (const Access& a : steps_[i].accesses)
                if (a.resource == res->name) users.push_back({i, writes(a.use)});
        const bool written = std::any_of(users.begin(), users.end(), [](auto& u) { return u.second; });
        bool writtenBefore = false;
        std::vector<std::pair<uint32_t, bool>> seen;  // users declared before that order this one
        for (auto [i, w] : users) {
            if (!w && !written)
                throw Error(fmt::format("frame graph: step '{}' reads '{}', which no step writes", steps_[i].name,
                                        res->name), 1);
            if (!w && !writtenBefore) {  // a read before every write: after all of them
                for (auto [j, wj] : users)
                    if (wj) after[i].insert(j);
                continue;
            }
            for (auto [j, wj] : seen)
                if (w || wj) after[i].insert(j);  // a write after every earlier use, a read after earlier writes
            seen.push_back({i, w});
            writtenBefore = writtenBefore || w;
        }
    }
    std::vector<uint32_t> pending(n);
    std::vector<std::vector<uint32_t>> before(n);
    for (uint32_t i = 0; i < n; ++i) {
        pending[i] = uint32_t(after[i].size());
        for (uint32_t j : after[i]) before[j].push_back(i);
    }
    std::priority_queue<uint32_t, std::vector<uint32_t>, std::greater<>> ready;
    for (uint32_t i = 0; i < n; ++i)
        if (!pending[i]) ready.push(i);
    order_.clear();
    while (!ready.empty()) {
        uint32_t i = ready.top();
        ready.pop();
        order_.push_back(i);
        for (uint32_t j : before[i])
            if (--pending[j] == 0) ready.push(j);
    }
    if (order_.size() != n) {
        std::string stuck;
        for (uint32_t i = 0; i < n; ++i)
            if (pending[i]) stuck += (stuck.empty() ? "'" : ", '") + steps_[i].name + "'";
        throw Error(fmt::format("frame graph: steps {} depend on each other in a cycle", stuck), 1);
    }
}

void FrameGraph::checkMemory(const std::string& frame) const {
    // Refused before anything is allocated: one line, not a driver's failure
    // at whichever allocation comes first.
    const DeviceInfo& d = ctx_.info();
    uint64_t total = 0, largest = 0;
    std::string largestName;
    for (auto& r : resources_) {
        // (A buffer past maxBufferSize cannot be asked about; Buffer refuses it by name.)
        const VkDeviceSize size = std::max<VkDeviceSize>(r->bytes, 4);
        const uint64_t bytes = r->isImage ? imageMemoryBytes(ctx_, r->desc)
                               : size > d.maxBufferSize ? size
                                                        : bufferMemoryBytes(ctx_, size, r->bufferUsage);
        total += bytes;
        if (bytes > largest) largest = bytes, largestName = r->name;
    }
    const uint64_t mib = 1 << 20;
    if (d.deviceMemoryBytes && total > d.deviceMemoryBytes)
        throw Error(fmt::format("{}'s targets and buffers need {} bytes ({} MiB; the largest, '{}', {} MiB), more "
                                "than device '{}''s {} bytes ({} MiB) of device memory",
                                frame, total, total / mib, largestName, largest / mib, d.name, d.deviceMemoryBytes,
                                d.deviceMemoryBytes / mib));
    if (d.maxAllocationBytes && largest > d.maxAllocationBytes)
        throw Error(fmt::format("{}'s '{}' needs {} bytes ({} MiB), more than device '{}''s "
                                "maxMemoryAllocationSize ({} bytes)",
                                frame, largestName, largest, largest / mib, d.name, d.maxAllocationBytes));
}

void FrameGraph::compile(const std::string& frame) {
    if (compiled_) return;
    for (const Step& step : steps_) {
        std::set<std::string> seen;
        for (const Access& a : step.accesses) {
            Resource& r = resource(a.resource);
            if (!seen.insert(a.resource).second)
                throw Error(fmt::format("frame graph: step '{}' declares '{}' twice", step.name, a.resource), 1);
            bool ok = r.isImage ? a.use != Use::IndirectArgs && a.use != Use::IndexRead : !isAttachmentUse(a.use) && a.use != Use::Sampled;
            ok = ok && (!isShaderUse(a.use) || step.kind != StepKind::Transfer);
            ok = ok && (!isAttachmentUse(a.use) || step.kind == StepKind::Graphics);
            ok = ok && (!isTransferUse(a.use) || step.kind == StepKind::Transfer);
            if (!ok)
                throw Error(fmt::format("frame graph: step '{}' cannot use {} '{}' as {}", step.name,
                                        r.isImage ? "image" : "buffer", a.resource, useName(a.use)), 1);
            if (r.isImage) r.desc.usage |= imageUsage(a.use);
            else r.bufferUsage |= bufferUsage(a.use);
        }
    }
    orderSteps();
    checkMemory(frame);
    for (auto& r : resources_) {
        if (r->isImage) r->image = Image(ctx_, r->desc);
        else r->buffer = Buffer(ctx_, std::max<VkDeviceSize>(r->bytes, 4), r->bufferUsage, Memory::Device, r->name);
    }
    // Timer scopes a frame opens: one per run of consecutive steps sharing a scope name.
    scopeCount_ = 0;
    std::vector<std::string> open;
    for (uint32_t i : order_) {
        const auto& scopes = steps_[i].scopes;
        size_t common = 0;
        while (common < open.size() && common < scopes.size() && open[common] == scopes[common]) ++common;
        scopeCount_ += uint32_t(scopes.size() - common);
        open = scopes;
    }
    compiled_ = true;
}

const Image& FrameGraph::image(const std::string& name) const {
    const Resource& r = resource(name);
    if (!r.isImage) throw Error(fmt::format("frame graph: '{}' is a buffer, not an image", name), 1);
    return r.image;
}

const Buffer& FrameGraph::buffer(const std::string& name) const {
    const Resource& r = resource(name);
    if (r.isImage) throw Error(fmt::format("frame graph: '{}' is an image, not a buffer", name), 1);
    return r.buffer;
}

const Image* FrameGraph::findImage(const std::string& name) const {
    auto it = byName_.find(name);
    return it != byName_.end() && it->second->isImage ? &it->second->image : nullptr;
}

const Buffer* FrameGraph::findBuffer(const std::string& name) const {
    auto it = byName_.find(name);
    return it != byName_.end() && !it->second->isImage ? &it->second->buffer : nullptr;
}

const ImageDesc& FrameGraph::imageDesc(const std::string& name) const {
    const Resource& r = resource(name);
    if (!r.isImage) throw Error(fmt::format("frame graph: '{}' is a buffer, not an image", name), 1);
    return r.desc;
}

bool FrameGraph::has(const std::string& name) const { return byName_.count(name) != 0; }

std::vector<std::string> FrameGraph::order() const {
    std::vector<std::string> out;
    for (uint32_t i : order_) out.push_back(steps_[i].name);
    return out;
}

std::vector<std::pair<std::string, uint64_t>> FrameGraph::resourceBytes() const {
    std::vector<std::pair<std::string, uint64_t>> out;
    for (auto& r : resources_)
        out.push_back({r->name, r->isImage ? uint64_t(r->desc.width) * r->desc.height * uint64_t(r->desc.samples) *
                                                 formatBytes(r->desc.format)
                                           : uint64_t(r->bytes)});
    return out;
}

namespace {

// Adds the barrier one access needs to `out` and moves the resource's state on.
template <class R, class B>
void sync(R& r, VkPipelineStageFlags2 dstStages, VkAccessFlags2 dstAccess, VkImageLayout layout, bool read, bool write,
          bool discard, B& out) {
    const bool transition = r.isImage && layout != r.layout;
    VkPipelineStageFlags2 srcStages = 0;
    VkAccessFlags2 srcAccess = 0;
    bool needed = false;
    if (transition || write) {
        srcStages = r.writeStages | r.readStages;
        srcAccess = r.writeAccess;
        needed = transition || srcStages != 0;
    } else if (read && r.writeStages &&
               ((dstStages & ~r.visibleStages) != 0 || (dstAccess & ~r.visibleAccess) != 0)) {
        srcStages = r.writeStages;
        srcAccess = r.writeAccess;
        needed = true;
    }
    if (needed) {
        if (!srcStages) srcStages = VK_PIPELINE_STAGE_2_NONE;
        if (r.isImage) {
            VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
            b.srcStageMask = srcStages;
            b.srcAccessMask = srcAccess;
            b.dstStageMask = dstStages;
            b.dstAccessMask = dstAccess;
            b.oldLayout = discard ? VK_IMAGE_LAYOUT_UNDEFINED : r.layout;
            b.newLayout = layout;
            b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
            b.image = r.image.handle();
            b.subresourceRange = {r.image.aspect(), 0, VK_REMAINING_MIP_LEVELS, 0, 1};
            out.images.push_back(b);
        } else {
            VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
            b.srcStageMask = srcStages;
            b.srcAccessMask = srcAccess;
            b.dstStageMask = dstStages;
            b.dstAccessMask = dstAccess;
            b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
            b.buffer = r.buffer.handle();
            b.size = VK_WHOLE_SIZE;
            out.buffers.push_back(b);
        }
    }
    r.layout = layout;
    if (write) {
        r.writeStages = dstStages;
        r.writeAccess = dstAccess & kWriteAccess;
        r.visibleStages = r.visibleAccess = 0;
        r.readStages = 0;
    } else if (transition) {
        // The transition is a write, visible to this access alone.
        r.writeStages = dstStages;
        r.writeAccess = 0;
        r.visibleStages = dstStages;
        r.visibleAccess = dstAccess;
        r.readStages = dstStages;
    } else {
        if (needed) r.visibleStages |= dstStages, r.visibleAccess |= dstAccess;
        r.readStages |= dstStages;
    }
}

template <class B>
void flush(VkCommandBuffer cmd, B& b) {
    if (b.images.empty() && b.buffers.empty()) return;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = uint32_t(b.images.size());
    dep.pImageMemoryBarriers = b.images.data();
    dep.bufferMemoryBarrierCount = uint32_t(b.buffers.size());
    dep.pBufferMemoryBarriers = b.buffers.data();
    vkCmdPipelineBarrier2(cmd, &dep);
    b.images.clear();
    b.buffers.clear();
}

}  // namespace

void FrameGraph::execute(VkCommandBuffer cmd, GpuTimer& timer) {
    if (!compiled_) throw Error("frame graph: execute before compile", 1);
    std::vector<std::pair<std::string, uint32_t>> open;  // timer scopes, outermost first
    Barriers barriers;
    for (uint32_t i : order_) {
        const Step& step = steps_[i];
        size_t common = 0;
        while (common < open.size() && common < step.scopes.size() && open[common].first == step.scopes[common]) ++common;
        while (open.size() > common) timer.end(cmd, open.back().second), open.pop_back();
        for (size_t k = common; k < step.scopes.size(); ++k) open.push_back({step.scopes[k], timer.begin(cmd, step.scopes[k])});
        for (const Access& a : step.accesses)
            sync(resource(a.resource), stages(a.use, step.kind), access(a.use), layout(a.use), reads(a.use),
                 writes(a.use), discards(a.use), barriers);
        flush(cmd, barriers);
        step.record(cmd);
    }
    while (!open.empty()) timer.end(cmd, open.back().second), open.pop_back();
    for (const Export& e : exports_)
        sync(resource(e.name), VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT, e.layout, true, false,
             false, barriers);
    flush(cmd, barriers);
}

}  // namespace vb
