// The built-in pipelines, each an ordered list of passes over the render
// targets render/targets.cpp describes. Adding a pass to a pipeline is its
// own file plus one entry here; the frame graph orders the steps and
// derives every barrier from what the passes declare.
#include "render/common/cluster_cull_pass.h"
#include "render/common/depth_pyramid_pass.h"
#include "render/common/light_cull_pass.h"
#include "render/common/transparent_pass.h"
#include "render/forward/forward_pass.h"
#include "render/gbuffer/gbuffer_pass.h"
#include "render/gbuffer/lighting_pass.h"
#include "render/renderer.h"
#include "render/visibility/compute_raster_pass.h"
#include "render/visibility/material_depth_pass.h"
#include "render/visibility/oit_shading_pass.h"
#include "render/visibility/oit_visibility_pass.h"
#include "render/visibility/shading_pass.h"
#include "render/visibility/shading_raster_pass.h"
#include "render/visibility/visibility_pass.h"
#include "render/visibility/worklist_pass.h"

namespace vb {

namespace {
// The visibility pipeline's shading: the strategy's passes.
void addShading(std::vector<std::unique_ptr<Pass>>& out, const Context& ctx, GpuScene& scene, const FrameSettings& s) {
    if (s.shading == ShadingStrategy::MaterialDepth) {
        out.push_back(std::make_unique<MaterialDepthPass>(ctx, scene, s));
        out.push_back(std::make_unique<ShadingRasterPass>(ctx, scene, s));
        return;
    }
    out.push_back(std::make_unique<ShadingPass>(ctx, scene, s));  // the compute strategies
}

template <class... P>
std::vector<std::unique_ptr<Pass>> passes(std::unique_ptr<P>... p) {
    std::vector<std::unique_ptr<Pass>> out;
    (out.push_back(std::move(p)), ...);
    return out;
}
}  // namespace

PipelineDesc pipelineDesc(PipelineKind kind, const Context& ctx, GpuScene& scene, const FrameSettings& settings) {
    // The compute rasterizer is the visibility pass's alone: every other raster pass draws in hardware.
    FrameSettings s = settings;
    if (kind != PipelineKind::Visibility) s.raster = Raster::Hardware;
    PipelineDesc d;
    d.name = pipelineName(kind);
    // A strategy other than the default is a pipeline of its own in the bench and the images.
    if (kind == PipelineKind::Visibility && s.shading != defaultShading(ctx.info(), s.samples, s.width, s.height))
        d.name += ":" + shadingName(s.shading);
    const bool transparency = kind != PipelineKind::Depth && scene.hasTransparency();
    if (transparency) requireTransparency(kind, s.transparency, s.samples);
    if (transparency && s.transparency != TransparencyMethod::Sorted) d.name += "+" + transparencyName(s.transparency);
    // A culling mode other than the device's default is a pipeline of its own too.
    if (s.culling != defaultCulling(ctx.info())) d.name += "@" + cullingName(s.culling);
    if (s.raster != Raster::Hardware) d.name += "~" + rasterName(s.raster);
    // So is occlusion culling without its triangle steps.
    if (s.culling == Culling::Occlusion && s.triangleCulling != kDefaultTriangleCulling)
        d.name += s.triangleCulling ? "@triangles" : "@clusters";
    // The G-buffer keeps its IDs for anti-aliasing only: a patch sample's UV word has no use there.
    const bool wide = scene.ids().wide && !(kind == PipelineKind::GBuffer && scene.ids().patchUv);
    d.targets = pipelineTargets(kind, s.samples, wide, scene.hasEmissiveTextures());
    switch (kind) {
        case PipelineKind::Visibility:  // the paper (Figure 2, bottom)
            d.passes = passes(std::make_unique<VisibilityPass>(ctx, scene, s, VisibilityOutput::Ids),
                              std::make_unique<LightCullPass>(ctx, scene, s),
                              std::make_unique<WorklistPass>(ctx, scene, s));
            addShading(d.passes, ctx, scene, s);
            break;
        case PipelineKind::GBuffer:  // the paper's reference (§3.1, Figure 2, top)
            d.passes = passes(std::make_unique<GBufferPass>(ctx, scene, s), std::make_unique<LightCullPass>(ctx, scene, s),
                              std::make_unique<LightingPass>(ctx, scene, s));
            break;
        case PipelineKind::Forward:  // z-prepass + Forward+
            d.passes = passes(std::make_unique<VisibilityPass>(ctx, scene, s, VisibilityOutput::DepthOnly),
                              std::make_unique<LightCullPass>(ctx, scene, s), std::make_unique<ForwardPass>(ctx, scene, s));
            break;
        case PipelineKind::Depth:  // the prepass alone: the visibility pass's lower bound
            d.passes = passes(std::make_unique<VisibilityPass>(ctx, scene, s, VisibilityOutput::DepthOnly));
            break;
    }
    // Culling first: every raster pass after it draws what it left. Occlusion
    // culling's late phase follows the first raster pass (the visibility
    // pass, the depth prepass or the G-buffer pass): the depth pyramid of
    // what it drew, the late culling step, and its second draw.
    size_t afterRaster = 1;  // where the first raster pass's work ends
    if (s.culling != Culling::Off) {
        checkCulling(ctx.info(), s.culling);
        d.passes.insert(d.passes.begin(), std::make_unique<ClusterCullPass>(ctx, scene, s, CullStep::First));
        afterRaster = 2;
    }
    // The compute rasterizer after the visibility pass's hardware draws, each phase.
    std::vector<RasterScenePass*> raster = {static_cast<RasterScenePass*>(d.passes[afterRaster - 1].get())};
    if (s.raster != Raster::Hardware) {
        checkRaster(ctx.info(), s.raster, s.culling, s.samples, scene.ids().mode() == vbgl::kIdsNarrow);
        auto cr = std::make_unique<ComputeRasterPass>(ctx, scene, s);
        raster.push_back(cr.get());
        d.passes.insert(d.passes.begin() + afterRaster++, std::move(cr));
    }
    if (s.culling == Culling::Occlusion) {
        const bool forward = kind == PipelineKind::Forward;  // its colour pass draws both phases' clusters
        auto at = d.passes.begin() + afterRaster;
        at = d.passes.insert(at, std::make_unique<DepthPyramidPass>(ctx, scene, s)) + 1;
        at = d.passes.insert(at, std::make_unique<ClusterCullPass>(ctx, scene, s, CullStep::Late, forward)) + 1;
        for (RasterScenePass* r : raster) at = d.passes.insert(at, std::make_unique<LatePhase>(*r)) + 1;
        afterRaster = size_t(at - d.passes.begin());
    }
    if (!transparency) return d;
    if (s.transparency == TransparencyMethod::Oit) {
        // The transparent layers' IDs listed per pixel after the opaque ones,
        // resolved and shaded through their own worklist after the opaque shading.
        auto at = d.passes.begin() + afterRaster;  // after the visibility pass
        d.passes.insert(at, std::make_unique<OitVisibilityPass>(ctx, scene, s));
        d.passes.push_back(std::make_unique<OitResolvePass>(ctx, scene, s));
        d.passes.push_back(std::make_unique<WorklistPass>(ctx, scene, s, WorklistSource::OitLists));
        d.passes.push_back(std::make_unique<OitShadingPass>(ctx, scene, s));
        return d;
    }
    // Stochastic: the transparent samples are in the visibility buffer or G-buffer already.
    if (s.transparency == TransparencyMethod::Stochastic) return d;
    // Transparent surfaces over the opaque frame, the same pass in every pipeline with a color.
    d.passes.push_back(std::make_unique<TransparentPass>(ctx, scene, s));
    return d;
}

}  // namespace vb
