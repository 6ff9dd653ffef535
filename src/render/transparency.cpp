#include "render/transparency.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"

namespace vb {

namespace {
const std::pair<TransparencyMethod, const char*> kMethods[] = {
    {TransparencyMethod::Sorted, "sorted"},
    {TransparencyMethod::Oit, "oit"},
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
    }
    return false;
}

void requireTransparency(PipelineKind kind, TransparencyMethod m) {
    if (!pipelineHasTransparency(kind, m))
        throw Error(fmt::format("--transparency {}: the {} pipeline does not have it ({} has it: {})", transparencyName(m),
                                pipelineName(kind), transparencyName(m),
                                m == TransparencyMethod::Oit ? "visibility" : "visibility, gbuffer, forward"));
}

}  // namespace vb
