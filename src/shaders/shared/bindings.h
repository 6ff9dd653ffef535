// Every descriptor binding, specialization-constant ID and vertex attribute
// location of the shaders, defined once for C++ and GLSL. Pipeline creation
// checks each shader's SPIR-V against the layout built from these
// (gpu/shader_reflection.cpp), so a mismatch is a start-up error.
#ifndef VB_BINDINGS_H
#define VB_BINDINGS_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

// Descriptor sets: 0 the scene (render/gpu_scene.cpp), 1 the pass's own, 2 the material's textures.
VB_CONST uint kSetScene = 0u;
VB_CONST uint kSetPass = 1u;
VB_CONST uint kSetMaterial = 2u;

// Set 0 (common.glsl).
VB_CONST uint kBindFrame = 0u;      // uniform FrameConstants
VB_CONST uint kBindInstances = 1u;  // GpuInstance[]
VB_CONST uint kBindMaterials = 2u;  // GpuMaterial[]
VB_CONST uint kBindVertices = 3u;   // Vertex[], where it fits maxStorageBufferRange (else FrameConstants' address)
VB_CONST uint kBindIndices = 4u;    // uint[], likewise
VB_CONST uint kBindLights = 5u;     // GpuLight[]
// The vertices' positions alone (vec3[], parallel to Vertex[]; likewise by
// address past the range): the culling and compute-raster steps read a
// vertex's position only, and a third of the bytes is what their loads cost.
VB_CONST uint kBindPositions = 6u;
// The lights again, as a uniform block (GpuLight[kMaxLights]) read where
// maxUniformBufferRange holds the scene's lights (kSpecLightBlock): a
// uniform-block read costs less than a storage-buffer read on drivers that
// load a storage buffer one invocation at a time (lavapipe).
VB_CONST uint kBindLightBlock = 7u;

// Set 2 (fragments/surface.glsl): a 1x1 white texture where a material has none.
VB_CONST uint kBindMaterialTexture = 0u;
VB_CONST uint kBindEmissiveTexture = 1u;
VB_CONST uint kBindMetalRoughTexture = 2u;
VB_CONST uint kBindOcclusionTexture = 3u;
VB_CONST uint kBindNormalTexture = 4u;
VB_CONST uint kBindHeightTexture = 5u;  // patches: displacement (fragments/patch.glsl), linear
// The material's own GpuMaterial, a uniform block (fragments/surface.glsl):
// every pass binds set 2 per material.
VB_CONST uint kBindMaterialParams = 6u;

// Set 1 of light_cull_pass.comp.glsl.
VB_CONST uint kBindCullDepth = 0u;
VB_CONST uint kBindCullStats = 1u;
VB_CONST uint kBindCullTileLights = 2u;
VB_CONST uint kBindCullTileCoverage = 3u;  // uint per tile: an opaque sample covers it

// Set 1 of cluster_cull.comp.glsl and cluster_runs.comp.glsl.
VB_CONST uint kBindClusterClusters = 0u;   // the scene's Cluster[]
VB_CONST uint kBindClusterSlots = 1u;      // ClusterSlot[]
VB_CONST uint kBindClusterDraws = 2u;      // ClusterDrawArgs[], room for one per slot
VB_CONST uint kBindClusterStats = 3u;      // CullStats
VB_CONST uint kBindClusterVisible = 4u;    // uint per slot: kSlotDrawn* bits
VB_CONST uint kBindClusterSpans = 5u;      // ClusterSpan per span of an instance's slots
VB_CONST uint kBindClusterCounts = 6u;     // uint per span: its draws
VB_CONST uint kBindClusterPyramid = 7u;    // occlusion: the depth pyramid (float[], shared/cluster.h)
VB_CONST uint kBindClusterHistory = 8u;    // occlusion: uint per slot, the triangles visible the frame before (a bit each)
VB_CONST uint kBindClusterComputeList = 9u;  // compute raster: slots per phase (shared/cluster.h)
VB_CONST uint kBindClusterComputeArgs = 10u; // compute raster: dispatch arguments per phase
VB_CONST uint kBindClusterTriangleList = 11u; // occlusion: the slots the triangle steps take, per phase
VB_CONST uint kBindClusterIndices = 12u;      // occlusion: the culled index buffer (ClusterSlot::indexBase)
VB_CONST uint kBindClusterMasks = 13u;        // occlusion: uint per slot, the triangles its culled indices draw
VB_CONST uint kBindClusterDepth = 14u;        // occlusion, the late triangle step: the early phase's depth (sampled)
VB_CONST uint kBindClusterTriangleItems = 15u;  // occlusion: the late triangle test's list (shared/cluster.h)
VB_CONST uint kBindClusterTriangleSeen = 16u;   // occlusion: uint per slot, its triangles the late test found visible

// Set 1 of compute_raster.comp.glsl and compute_raster_merge.frag.glsl.
VB_CONST uint kBindRasterClusters = 0u;
VB_CONST uint kBindRasterSlots = 1u;
VB_CONST uint kBindRasterList = 2u;
VB_CONST uint kBindRasterSamples = 3u;  // uint64 per sample: ~depth bits << 32 | ID (0: none)

// Set 1 of depth_pyramid.comp.glsl.
VB_CONST uint kBindPyramidDepth = 0u;
VB_CONST uint kBindPyramidTexels = 1u;
VB_CONST uint kClusterCullGroup = 64u;     // slots (instances) a workgroup

// Set 1 of the worklist pass (worklist_build, worklist_sort).
VB_CONST uint kBindWorklistIds = 0u;
VB_CONST uint kBindWorklistWork = 1u;
VB_CONST uint kBindWorklistRecords = 2u;
VB_CONST uint kBindWorklistTileList = 3u;
VB_CONST uint kBindWorklistDispatch = 4u;
VB_CONST uint kBindWorklistDraws = 5u;
VB_CONST uint kBindWorklistOitHeads = 6u;  // the OIT variant reads the transparent layers' lists instead of the IDs
VB_CONST uint kBindWorklistOitNodes = 7u;
VB_CONST uint kBindWorklistBinWork = 8u;      // the bins strategy: BinWork per (rank, material)
VB_CONST uint kBindWorklistBinRecords = 9u;   // its records, packed by bin (the scatter phase)
VB_CONST uint kBindWorklistBinDispatch = 10u; // DispatchArgs per bin
VB_CONST uint kBindWorklistBinStaging = 11u;  // per tile, its records in scan order (build to scatter)
VB_CONST uint kBindWorklistBinTileRecords = 12u;  // per tile, how many it staged
VB_CONST uint kBindWorklistTileCoverage = 13u;  // the light lists' tile coverage (not the OIT variant)

// Set 1 of the compute shading strategies (shading_pass, shading_pixel, shading_bins).
VB_CONST uint kBindShadingIds = 0u;
VB_CONST uint kBindShadingWork = 1u;
VB_CONST uint kBindShadingTileList = 2u;
VB_CONST uint kBindShadingTileLights = 3u;
VB_CONST uint kBindShadingColor = 4u;
VB_CONST uint kBindShadingCounts = 5u;
VB_CONST uint kBindShadingBarycentrics = 6u;
VB_CONST uint kBindShadingBinWork = 7u;       // shading_bins.comp.glsl only
VB_CONST uint kBindShadingBinRecords = 8u;

// Set 1 of material_depth.frag.glsl.
VB_CONST uint kBindMaterialDepthIds = 0u;

// Set 1 of shading_raster.{vert,frag}.glsl (the material-depth shading strategy).
VB_CONST uint kBindRasterIds = 0u;
VB_CONST uint kBindRasterTileList = 1u;
VB_CONST uint kBindRasterTileLights = 2u;
VB_CONST uint kBindRasterCounts = 3u;
VB_CONST uint kBindRasterBarycentrics = 4u;

// Set 1 of lighting_pass.comp.glsl (the G-buffer's lighting).
VB_CONST uint kBindLightingIds = 0u;
VB_CONST uint kBindLightingPosition = 1u;
VB_CONST uint kBindLightingNormal = 2u;
VB_CONST uint kBindLightingDiffuse = 3u;
VB_CONST uint kBindLightingSpecular = 4u;
VB_CONST uint kBindLightingTileLights = 5u;
VB_CONST uint kBindLightingColor = 6u;
VB_CONST uint kBindLightingCounts = 7u;
VB_CONST uint kBindLightingEmissive = 8u;

// Set 1 of forward_pass.frag.glsl.
VB_CONST uint kBindForwardTileLights = 0u;

// Set 1 of transparent_pass.frag.glsl and transparent_composite.comp.glsl.
VB_CONST uint kBindTransparentTileLights = 0u;  // the lists for transparent surfaces follow the opaque ones
VB_CONST uint kBindCompositeLayers = 0u;        // resolved transparent accumulation: rgb, transmittance
VB_CONST uint kBindCompositeColor = 1u;         // the opaque frame, composited in place

// Set 1 of the order-independent transparency passes (oit_visibility.frag,
// oit_resolve.comp, oit_shading.comp; worklist_build.comp's OIT variant).
VB_CONST uint kBindOitHeads = 0u;     // uint per pixel: its newest node or kOitEnd
VB_CONST uint kBindOitNodes = 1u;     // OitNode[] pool
VB_CONST uint kBindOitCounters = 2u;  // OitCounters
VB_CONST uint kBindOitDepth = 3u;     // resolve: the opaque depth per sample
VB_CONST uint kBindOitColor = 4u;     // resolve, shading: the opaque frame, composited in place
VB_CONST uint kBindOitWork = 5u;      // shading: the transparent layers' worklist (WorklistHeader + MaterialWork[])
VB_CONST uint kBindOitTileList = 6u;  // shading: its tiles packed by material
VB_CONST uint kBindOitTileLights = 7u;  // shading: the tiles' lists for transparent surfaces follow the opaque ones

// Set 1 of vis_readback.comp.glsl.
VB_CONST uint kBindReadbackIds = 0u;
VB_CONST uint kBindReadbackOut = 1u;

// Specialization-constant IDs.
VB_CONST uint kSpecSurfaceShader = 0u;  // shading pass, surface passes: SurfaceShader
VB_CONST uint kSpecVertexShader = 1u;   // shading pass, surface passes: VertexShader
VB_CONST uint kSpecMaterialMaps = 4u;   // shading pass, surface passes: the kMap* bits of the material's textures
VB_CONST uint kSpecGeometryByAddress = 5u;  // shading passes: vertices and indices by device address (GpuScene::geometryByAddress)
VB_CONST uint kSpecLightTypes = 6u;      // passes that shade lights: bit 1 << kLight* per light type the scene has
VB_CONST uint kSpecLightBlock = 7u;      // passes that shade lights: the lights from kBindLightBlock, not kBindLights
VB_CONST uint kSpecSamples = 2u;        // shading and lighting passes, depth pyramid: samples per pixel
VB_CONST uint kSpecAlphaTest = 3u;      // surface passes: alpha-masked materials discard
VB_CONST uint kSpecEmissiveTarget = 3u; // lighting pass: the G-buffer has the emissive texel target
VB_CONST uint kSpecTriBits = 0u;        // visibility pass: the ID split (id_encoding.h)
VB_CONST uint kSpecWideIds = 1u;        // visibility pass: 64-bit IDs
VB_CONST uint kSpecCorruptIds = 2u;     // visibility pass: the corrupted-ID test hook
VB_CONST uint kSpecTransparentLists = 0u;  // light cull pass: also the tiles' lists for transparent surfaces
VB_CONST uint kSpecOitCapacity = 3u;       // OIT visibility pass: the node pool's size

// Vertex attribute locations (the Vertex struct, gpu_types.h).
VB_CONST uint kAttribPosition = 0u;
VB_CONST uint kAttribNormal = 1u;
VB_CONST uint kAttribUv = 2u;

VB_NAMESPACE_END

#endif
