// The render targets each pipeline allocates per frame, described without a
// device so memory can be accounted (and tested) anywhere. Paper §2: at
// 1920x1080 with 8 samples, 4-byte IDs take 64 MB, a 24-byte G-buffer 398 MB.
#pragma once

#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace vb {

enum class PipelineKind { Visibility, GBuffer, Forward, Depth };
const std::vector<PipelineKind>& allPipelines();
const std::vector<std::string>& pipelineNames();  // in allPipelines() order
std::string pipelineName(PipelineKind kind);
PipelineKind parsePipeline(const std::string& name);  // throws vb::Error listing the names

struct TargetDesc {
    std::string name;
    VkFormat format;
    uint32_t samples;
    uint32_t bytesPerTexel;
    uint64_t bytes(uint32_t width, uint32_t height) const { return uint64_t(width) * height * samples * bytesPerTexel; }
};

// In creation order. Names are stable: tests and reports look them up.
// emissiveTarget: the G-buffer adds a 4-byte emissive texel target (scenes
// with emissive textures; Listing 1 has no room for them).
std::vector<TargetDesc> pipelineTargets(PipelineKind kind, uint32_t samples, bool wideIds, bool emissiveTarget = false);
const TargetDesc& findTarget(const std::vector<TargetDesc>& targets, const std::string& name);

// Bytes of the targets whose names start with `prefix` ("gbuffer " gives the G-buffer).
uint64_t targetBytes(const std::vector<TargetDesc>& targets, const std::string& prefix, uint32_t width, uint32_t height);

}  // namespace vb
