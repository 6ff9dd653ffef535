#include "render/transparency.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "core/name_table.h"

namespace vb {

namespace {
const NameTable<TransparencyMethod>& methods() {
    static const NameTable<TransparencyMethod> table({{TransparencyMethod::Sorted, "sorted"},
                                                      {TransparencyMethod::Oit, "oit"},
                                                      {TransparencyMethod::Stochastic, "stochastic"}},
                                                     "transparency method", "methods");
    return table;
}
}  // namespace

const std::vector<std::string>& transparencyNames() { return methods().names(); }
std::string transparencyName(TransparencyMethod method) { return methods().name(method); }
TransparencyMethod parseTransparency(const std::string& name) { return methods().parse(name); }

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
