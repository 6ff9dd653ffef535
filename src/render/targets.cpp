#include "render/targets.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "core/name_table.h"

namespace vb {

namespace {
// Every pipeline and its command-line name, listed once.
const NameTable<PipelineKind>& pipelines() {
    static const NameTable<PipelineKind> table({{PipelineKind::Visibility, "visibility"},
                                                {PipelineKind::GBuffer, "gbuffer"},
                                                {PipelineKind::Forward, "forward"},
                                                {PipelineKind::Depth, "depth"}},
                                               "pipeline", "pipelines");
    return table;
}
}  // namespace

const std::vector<PipelineKind>& allPipelines() { return pipelines().values(); }
const std::vector<std::string>& pipelineNames() { return pipelines().names(); }
std::string pipelineName(PipelineKind kind) { return pipelines().name(kind); }
PipelineKind parsePipeline(const std::string& name) { return pipelines().parse(name); }

std::vector<TargetDesc> pipelineTargets(PipelineKind kind, uint32_t s, bool wideIds, bool emissiveTarget) {
    const TargetDesc ids{"", wideIds ? VK_FORMAT_R32G32_UINT : VK_FORMAT_R32_UINT, s, wideIds ? 8u : 4u};
    const TargetDesc depth{"depth", VK_FORMAT_D32_SFLOAT, s, 4};
    const TargetDesc color{"color", VK_FORMAT_R16G16B16A16_SFLOAT, 1, 8};  // Figure 2: 8 bytes per pixel
    auto named = [](TargetDesc d, const char* name) { d.name = name; return d; };
    switch (kind) {
        case PipelineKind::Visibility:
            return {depth, named(ids, "visibility IDs"), color};
        case PipelineKind::GBuffer: {  // Listing 1
            std::vector<TargetDesc> t = {depth,
                                         {"gbuffer position", VK_FORMAT_R16G16B16A16_SFLOAT, s, 8},
                                         {"gbuffer normal", VK_FORMAT_R16G16_SFLOAT, s, 4},
                                         {"gbuffer diffuse", VK_FORMAT_R8G8B8A8_SRGB, s, 4},
                                         {"gbuffer specular", VK_FORMAT_R8G8B8A8_SRGB, s, 4},
                                         named(ids, "gbuffer IDs")};
            if (emissiveTarget) t.push_back({"gbuffer emissive", VK_FORMAT_R8G8B8A8_SRGB, s, 4});
            t.push_back(color);
            return t;
        }
        case PipelineKind::Forward:
            if (s == 1) return {depth, color};
            return {depth, {"color (multisampled)", VK_FORMAT_R16G16B16A16_SFLOAT, s, 8}, color};
        case PipelineKind::Depth:
            return {depth};
    }
    return {};
}

const TargetDesc& findTarget(const std::vector<TargetDesc>& targets, const std::string& name) {
    for (auto& t : targets)
        if (t.name == name) return t;
    throw Error(fmt::format("no render target named '{}'", name), 1);
}

uint64_t targetBytes(const std::vector<TargetDesc>& targets, const std::string& prefix, uint32_t w, uint32_t h) {
    uint64_t sum = 0;
    for (auto& t : targets)
        if (t.name.rfind(prefix, 0) == 0) sum += t.bytes(w, h);
    return sum;
}

}  // namespace vb
