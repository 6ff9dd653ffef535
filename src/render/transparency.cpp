#include "render/transparency.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"

namespace vb {

namespace {
const std::pair<TransparencyMethod, const char*> kMethods[] = {
    {TransparencyMethod::Sorted, "sorted"},
    {TransparencyMethod::Oit, "oit"},
    {TransparencyMethod::Stochastic, "stochastic"},
};
}  // namespace

const std::vector<std::string>& transparencyNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (auto& [m, n] : kMethods) v.push_back(n);
        return v;
    }();
    return names;
}

std::string transparencyName(TransparencyMethod method) {
    for (auto& [m, n] : kMethods)
        if (m == method) return n;
    return "?";
}

TransparencyMethod parseTransparency(const std::string& name) {
    for (auto& [m, n] : kMethods)
        if (n == name) return m;
    throw Error(fmt::format("unknown transparency method '{}' (methods: {})", name, fmt::join(transparencyNames(), ", ")));
}

bool pipelineHasTransparency(PipelineKind kind, TransparencyMethod m) {
    switch (m) {
        case TransparencyMethod::Sorted: return kind != PipelineKind::Depth;
        case TransparencyMethod::Oit: return kind == PipelineKind::Visibility;
        case TransparencyMethod::Stochastic: return kind == PipelineKind::Visibility || kind == PipelineKind::GBuffer;
    }
    return false;
}

bool pipelineHasTransparency(PipelineKind kind, TransparencyMethod m, uint32_t samples) {
    return pipelineHasTransparency(kind, m) && (m != TransparencyMethod::Stochastic || samples >= 4);
}

void requireTransparency(PipelineKind kind, TransparencyMethod m, uint32_t samples) {
    if (!pipelineHasTransparency(kind, m)) {
        const char* has = m == TransparencyMethod::Oit          ? "visibility"
                          : m == TransparencyMethod::Stochastic ? "visibility, gbuffer"
                                                                : "visibility, gbuffer, forward";
        throw Error(fmt::format("--transparency {}: the {} pipeline does not have it (pipelines that have it: {})",
                                transparencyName(m), pipelineName(kind), has));
    }
    if (samples != 0 && !pipelineHasTransparency(kind, m, samples))
        throw Error(fmt::format("--transparency {} needs at least 4 samples per pixel; {} requested", transparencyName(m),
                                samples));
}

}  // namespace vb
