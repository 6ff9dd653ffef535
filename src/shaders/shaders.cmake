# Every shader of every pass. Variants: ms1 reads a multisampled visibility
# buffer (Vulkan forbids binding a 1-sample image to a 2DMS declaration).
# Visibility and depth passes: opaque, and alpha-tested (masked) materials.
vb_shader(visibility_pass.vert.glsl VARIANT opaque MASKED=0 VARIANT masked MASKED=1)
vb_shader(visibility_pass.frag.glsl VARIANT ids MASKED=0 DEPTH_ONLY=0 STOCHASTIC=0
          VARIANT ids_masked MASKED=1 DEPTH_ONLY=0 STOCHASTIC=0 VARIANT depth_masked MASKED=1 DEPTH_ONLY=1 STOCHASTIC=0
          VARIANT ids_stochastic MASKED=1 DEPTH_ONLY=0 STOCHASTIC=1 VARIANT ids_patch MASKED=0 DEPTH_ONLY=0 STOCHASTIC=0 PATCH=1)
# Patches (paper §5.1): one hull and domain stage for every raster pass.
vb_shader(patch.vert.glsl VARIANT visibility SURFACE=0 VARIANT surface SURFACE=1)
vb_shader(patch.tesc.glsl VARIANT visibility SURFACE=0 VARIANT surface SURFACE=1)
vb_shader(patch.tese.glsl VARIANT visibility SURFACE=0 VARIANT surface SURFACE=1)
# Cluster culling for every raster pass.
vb_shader(cluster_cull.comp.glsl VARIANT first LATE=0 VARIANT late LATE=1)
vb_shader(triangle_cull.comp.glsl VARIANT early LATE=0 VARIANT late LATE=1
          VARIANT test_ms0 LATE=1 TEST=1 MS=0 VARIANT test_ms1 LATE=1 TEST=1 MS=1)
vb_shader(cluster_runs.comp.glsl)
vb_shader(depth_pyramid.comp.glsl VARIANT ms0 MS=0 VARIANT ms1 MS=1)
# The compute rasterizer (visibility pass) and its merge into the depth and IDs.
vb_shader(compute_raster.comp.glsl)
vb_shader(compute_raster_merge.frag.glsl VARIANT ms0 MS=0 VARIANT ms1 MS=1)
foreach(s light_cull_pass shading_pass shading_pixel shading_bins vis_readback)
    vb_shader(${s}.comp.glsl VARIANT ms0 MS=0 VARIANT ms1 MS=1)
endforeach()
vb_shader(worklist_build.comp.glsl VARIANT ms0 MS=0 OIT=0 BINS=0 VARIANT ms1 MS=1 OIT=0 BINS=0 VARIANT oit MS=0 OIT=1 BINS=0
          VARIANT bins_ms0 MS=0 OIT=0 BINS=1 VARIANT bins_ms1 MS=1 OIT=0 BINS=1)
vb_shader(worklist_sort.comp.glsl VARIANT plain BINS=0 VARIANT bins BINS=1)
vb_shader(bin_scatter.comp.glsl)
# Material-depth shading strategy.
vb_shader(fullscreen.vert.glsl)
vb_shader(material_depth.frag.glsl VARIANT ms0 MS=0 VARIANT ms1 MS=1)
vb_shader(shading_raster.vert.glsl)
vb_shader(shading_raster.frag.glsl VARIANT ms0 MS=0 VARIANT ms1 MS=1)
vb_shader(surface_pass.vert.glsl)
# G-buffer pass: Listing 1's targets, and plus an emissive texel target for scenes with emissive textures.
vb_shader(gbuffer_pass.frag.glsl VARIANT listing1 EMISSIVE=0 STOCHASTIC=0 VARIANT emissive EMISSIVE=1 STOCHASTIC=0
          VARIANT listing1_stochastic EMISSIVE=0 STOCHASTIC=1 VARIANT emissive_stochastic EMISSIVE=1 STOCHASTIC=1)
vb_shader(forward_pass.frag.glsl)
# Transparent surfaces over the opaque frame, in every pipeline.
vb_shader(transparent_pass.frag.glsl)
vb_shader(transparent_composite.comp.glsl)
# Order-independent transparency in the visibility pipeline.
vb_shader(oit_visibility.frag.glsl)
vb_shader(oit_resolve.comp.glsl VARIANT ms0 MS=0 VARIANT ms1 MS=1)
vb_shader(oit_shading.comp.glsl)
vb_shader(lighting_pass.comp.glsl VARIANT ms0 MS=0 VARIANT ms1 MS=1)
