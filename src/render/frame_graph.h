// A small frame graph (models: Falcor's RenderGraph reflect(), Filament's
// FrameGraph, Granite's render graph). Passes declare the images and buffers
// each of their steps reads and writes, and how; the graph creates the
// resources with the usage those declarations imply, orders the steps,
// derives every layout transition and barrier, and times the steps. No pass
// records a barrier itself. Resources are shared by name: a later pass that
// reads "visibility IDs" or "tile light lists" plugs in without touching the
// pass that writes them.
//
//   pass->declare(graph)   resources the pass creates; its steps and their accesses
//   graph.compile()        resources created, steps ordered, barriers planned
//   pass->build(graph)     pipelines and descriptor sets, from the created resources
//   graph.execute(cmd)     each step: its barriers, its timer scopes, its commands
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gpu/resources.h"
#include "gpu/timer.h"

namespace vb {

// How a step uses a resource. The step's kind gives the shader stages.
enum class Use {
    ColorTarget,       // color attachment; previous contents are replaced (cleared or resolved into)
    DepthTarget,       // depth attachment, tested and written; previous contents are replaced (cleared)
    DepthTest,         // read-only depth attachment
    ColorTargetLoad,   // color attachment drawn over: previous contents kept (a second raster phase)
    DepthTargetLoad,   // depth attachment tested and written over its previous contents
    Sampled,           // sampled image
    StorageRead,       // storage buffer or image, read
    StorageWrite,      // storage buffer or image, written (not read)
    StorageReadWrite,  // storage buffer or image, read and written (atomics, blending)
    IndirectArgs,      // indirect dispatch or draw arguments
    IndexRead,         // index buffer of draws
    TransferDst,       // clear, fill or copy destination; previous contents are replaced
    TransferSrc,       // copy source
};

enum class StepKind { Graphics, Compute, Transfer };

struct Access {
    std::string resource;
    Use use;
};

// One unit of recorded work: the graph puts its barriers before it.
struct Step {
    std::string name;
    StepKind kind = StepKind::Compute;
    std::vector<Access> accesses;
    // GPU timer scopes, outermost first. Consecutive steps that name the same
    // scope share it ("shading" around every material's "shading: <name>").
    std::vector<std::string> scopes;
    std::function<void(VkCommandBuffer)> record;
};

class FrameGraph;

// A pass: one file under src/render, one entry in a pipeline's list (render/pipelines.cpp).
class Pass {
public:
    virtual ~Pass() = default;
    // Creates the pass's own resources and adds its steps (FrameGraph::createBuffer, addStep).
    virtual void declare(FrameGraph& graph) = 0;
    // After FrameGraph::compile: pipelines and descriptor sets from the created resources.
    virtual void build(const FrameGraph& graph) = 0;
};

class FrameGraph {
public:
    explicit FrameGraph(const Context& ctx);
    ~FrameGraph();
    FrameGraph(const FrameGraph&) = delete;
    FrameGraph& operator=(const FrameGraph&) = delete;

    // Declaration (before compile). Steps that use one resource see each
    // other in declaration order: a read sees the writes declared before it,
    // and a write declared after a read waits for it. A read declared before
    // every write of its resource sees all of them (passes may be listed in
    // any order where each resource has one writer). Images and buffers get the usage flags their accesses need.
    void createImage(const std::string& name, const ImageDesc& desc);  // desc.usage: extra flags
    void createBuffer(const std::string& name, VkDeviceSize bytes, VkBufferUsageFlags extraUsage = 0);
    void addStep(Step step);
    // An image the world outside the graph reads after each frame (copies,
    // samples, blits): the frame ends with it in `layout`, visible to every
    // command, and it is created with `usage` too.
    void exportImage(const std::string& name, VkImageLayout layout, VkImageUsageFlags usage);

    // Creates the resources, orders the steps and plans their barriers. Throws
    // vb::Error on a step that reads what no step writes, an unknown resource,
    // a cycle, a use the resource cannot have, or resources that together
    // exceed the device's memory (checked before any is allocated).
    // `frame` names the frame in that message.
    void compile(const std::string& frame = "the frame");

    // After compile.
    const Image& image(const std::string& name) const;
    const Buffer& buffer(const std::string& name) const;
    const Image* findImage(const std::string& name) const;
    const Buffer* findBuffer(const std::string& name) const;
    const ImageDesc& imageDesc(const std::string& name) const;  // also before compile
    bool has(const std::string& name) const;
    // Step names in execution order; timer scopes a frame opens (GpuTimer capacity).
    std::vector<std::string> order() const;
    uint32_t scopeCount() const { return scopeCount_; }
    // Every resource with its size in bytes (images: width x height x samples x texel), in creation order.
    std::vector<std::pair<std::string, uint64_t>> resourceBytes() const;

    void execute(VkCommandBuffer cmd, GpuTimer& timer);

    // The image layout a use needs (descriptor writes use it too).
    static VkImageLayout layout(Use use);

private:
    struct Resource;
    struct Barriers;
    Resource& resource(const std::string& name);
    const Resource& resource(const std::string& name) const;
    void orderSteps();
    void checkMemory(const std::string& frame) const;

    const Context& ctx_;
    std::vector<std::unique_ptr<Resource>> resources_;
    std::map<std::string, Resource*> byName_;
    std::vector<Step> steps_;
    std::vector<uint32_t> order_;  // indices into steps_
    struct Export {
        std::string name;
        VkImageLayout layout;
    };
    std::vector<Export> exports_;
    uint32_t scopeCount_ = 0;
    bool compiled_ = false;
};

}  // namespace vb
