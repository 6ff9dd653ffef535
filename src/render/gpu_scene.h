// A scene uploaded for every pipeline: vertex/index buffers, instances,
// materials, lights, textures, the frame constants, and the descriptor sets
// that bind them (set 0: scene, set 2: one per material for its texture).
#pragma once

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "gpu/pipeline.h"
#include "render/culling.h"
#include "render/shading_strategy.h"
#include "render/transparency.h"
#include "scene/id_layout.h"
#include "scene/scene.h"
#include "shared/bindings.h"
#include "shared/cluster.h"
#include "shared/gpu_types.h"
#include "shared/id_encoding.h"

namespace vb {

using vbgl::FrameConstants;
using vbgl::GpuInstance;
using vbgl::GpuLight;
using vbgl::GpuMaterial;
using vbgl::kMaxLights;
using vbgl::kMaxMaterials;
using vbgl::kTileHeight;
using vbgl::kTileWidth;

struct FrameSettings {
    uint32_t width = 1920, height = 1080, samples = 1;
    float time = 0;
    Camera camera;
    bool shadingStats = false;   // per-pixel shading-sample counts
    bool barycentrics = false;   // per-pixel barycentrics (1 sample per pixel)
    uint32_t maxGroupsX = 0;     // shading dispatch width limit; 0 = the device's (tests lower it)
    bool corruptIds = false;     // test hook: the visibility pass writes corrupted IDs (visibility_pass.frag.glsl)
    bool depthReadback = false;  // test hook: 1-sample depth kept copyable for readDepth (renderer.h)
    // The visibility pipeline's shading; the CLI, bench and viewer pass defaultShading().
    ShadingStrategy shading = ShadingStrategy::Paper;
    TransparencyMethod transparency = TransparencyMethod::Sorted;
    float oitNodesPerPixel = 4.0f;  // the OIT node pool, per pixel of the frame (capped by maxStorageBufferRange)
    uint32_t transparencySeed = 0;  // stochastic transparency: which samples each fragment covers this frame
    // Patches (paper §5.1, shared/patch.h): the fixed tessellation level, or,
    // with tessEdgePixels > 0, adaptive levels aiming at generated edges that
    // many pixels long. Checked against the device by checkTessellation.
    uint32_t tessLevel = kDefaultTessLevel;
    float tessEdgePixels = 0.0f;
    Culling culling = Culling::Off;
    // The visibility pass's rasterizer (checked by checkRaster); the other
    // pipelines' raster passes are always hardware.
    Raster raster = Raster::Hardware;
    // Raster::Hybrid: a cluster goes to compute where its screen rectangle
    // per triangle is at most this many pixels.
    float computeRasterArea = kDefaultComputeRasterArea;
    // Occlusion culling also culls triangle by triangle within the clusters
    // it keeps (triangle_cull.comp.glsl).
    bool triangleCulling = kDefaultTriangleCulling;
    // The triangle steps run: occlusion culling with triangle culling.
    bool cullsTriangles() const { return culling == Culling::Occlusion && triangleCulling; }
};
// Throws vb::Error (exit 2) naming the problem when the scene has patches and
// the device lacks tessellation shaders, or a level exceeds its maximum.
void checkTessellation(const DeviceInfo& device, const Scene& scene, const FrameSettings& settings);

// Set 0 bindings (common.glsl) and set 2 (fragments/surface.glsl).
std::vector<BindingDesc> sceneSetBindings();
std::vector<BindingDesc> materialSetBindings();

// The textures a material samples beside its base color (vbgl::kMap* bits).
uint32_t materialMaps(const Material& m);
// What selects a material's specialized shaders: surface shader, vertex
// shader and maps. The maps are specialization constants, so a material
// without a map has no code for it (on a CPU device both sides of a branch
// run, so a runtime test would cost every material the map's sampling).
using MaterialKernel = std::tuple<uint32_t, uint32_t, uint32_t>;
MaterialKernel materialKernel(const Material& m);

// Sets each draw's culling (GpuScene::Draw) where it changes; every graphics
// pipeline has cull mode and front face dynamic.
class CullState {
public:
    void apply(VkCommandBuffer cmd, VkCullModeFlags cull, VkFrontFace frontFace);

private:
    VkCullModeFlags cull_ = VK_CULL_MODE_FLAG_BITS_MAX_ENUM;
    VkFrontFace frontFace_ = VK_FRONT_FACE_MAX_ENUM;
};

class GpuScene {
public:
    GpuScene(const Context& ctx, const Scene& scene);
    ~GpuScene();
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;

    const Scene& scene() const { return scene_; }
    const SceneStats& stats() const { return stats_; }
    const IdLayout& ids() const { return ids_; }
    // The materials of opaque instances, ascending (the deferred passes' kernels).
    const std::vector<uint32_t>& usedMaterials() const { return usedMaterials_; }
    // The materials a deferred pass shades from the samples: the opaque ones,
    // and with stochastic transparency the transparent ones too, ascending.
    std::vector<uint32_t> shadedMaterials(TransparencyMethod method) const;
    // Transparent (Material::blend) instances and their materials, ascending.
    const std::vector<uint32_t>& transparentInstances() const { return transparent_; }
    const std::vector<uint32_t>& transparentMaterials() const { return transparentMaterials_; }
    bool hasTransparency() const { return !transparent_.empty(); }
    // The transparent instances back to front from `eye`: by the distance to
    // the centre of each one's world-space bounds, farthest first (ties by
    // index). Per instance, not per triangle: where instances interpenetrate
    // or one wraps another the order is wrong for part of them.
    std::vector<uint32_t> backToFront(glm::vec3 eye) const;
    bool hasEmissiveTextures() const { return hasEmissiveTextures_; }  // the G-buffer then adds a target
    // The light loops read the lights from a uniform block where
    // maxUniformBufferRange holds them, else from the storage buffer; renderers
    // made after readLightsFromStorage() use the storage buffer.
    bool lightBlock() const { return lightBlock_; }
    void readLightsFromStorage() { lightBlock_ = false; }

    // Fills and uploads the frame constants for `settings`.
    FrameConstants frameConstants(const FrameSettings& settings) const;
    void setFrame(const FrameConstants& constants);
    // What the last setFrame uploaded: the frame being recorded.
    const FrameConstants& frame() const { return lastFrame_; }

    VkDescriptorSet sceneSet() const { return sceneSet_; }
    VkDescriptorSet materialSet(uint32_t material) const { return materialSets_[material]; }
    VkSampler nearestSampler() const { return nearest_; }

    const Buffer& vertexBuffer() const { return vertices_; }
    const Buffer& indexBuffer() const { return indices_; }
    // The vertices or indices exceed maxStorageBufferRange: the shading passes
    // read both by device address (kSpecGeometryByAddress).
    bool geometryByAddress() const { return geometryByAddress_; }
    // The specialization constants every pass that shades this scene sets:
    // the light types and how geometry is read; with a material, also its
    // surface shader, vertex shader and maps.
    SpecConstants specConstants() const;
    SpecConstants specConstants(const Material& m) const;
    struct Draw {
        uint32_t indexCount, firstIndex;
        int32_t vertexOffset;
        uint32_t instance;
        VkCullModeFlags cull;  // back faces of single-sided materials
        VkFrontFace frontFace; // clockwise where the instance transform mirrors
        // Its clusters' draw slots (clusterSlots), [firstSlot, firstSlot +
        // slotCount); none for patches and transparent instances, which are
        // drawn whole. They are the spans (clusterSpans) from firstSpan on.
        uint32_t firstSlot = 0, slotCount = 0, firstSpan = 0;
    };
    const std::vector<Draw>& draws() const { return draws_; }
    // The one order every opaque raster pass draws instances in: opaque ones,
    // then alpha-tested ones, each sorted by material; no transparent ones. With LESS_OR_EQUAL depth
    // tests, coplanar triangles then resolve to the same one in every pipeline.
    const std::vector<uint32_t>& drawOrder() const { return drawOrder_; }
    // Every mesh's clusters (vbgl::Cluster), meshes one after another, and
    // the draw slots: one per cluster of each opaque instance that is not
    // made of patches (vbgl::ClusterSlot), instance by instance.
    const Buffer& clusters() const { return clusters_; }
    const Buffer& clusterSlots() const { return clusterSlots_; }
    const Buffer& clusterSpans() const { return clusterSpans_; }  // vbgl::ClusterSpan, instance by instance
    uint32_t slotCount() const { return slotCount_; }
    // Occlusion culling's culled index buffer: every slotted instance's
    // triangles, instance after instance (ClusterSlot::indexBase).
    uint64_t culledIndexCount() const { return culledIndexCount_; }
    uint32_t spanCount() const { return spanCount_; }
    // Bytes of every scene buffer and texture, by name.
    std::vector<std::pair<std::string, uint64_t>> resourceBytes() const;

private:
    const Context& ctx_;
    const Scene& scene_;
    SceneStats stats_;
    IdLayout ids_;
    std::vector<uint32_t> usedMaterials_, transparent_, transparentMaterials_;
    std::vector<glm::vec3> transparentCentre_;  // per transparent instance: its world bounds' centre
    FrameConstants lastFrame_{};
    bool hasEmissiveTextures_ = false;
    Buffer vertices_, indices_, instances_, materials_, lights_, frame_;
    bool lightBlock_ = false;  // the lights fit one uniform block (kSpecLightBlock)
    Buffer materialParams_;  // each material's GpuMaterial at an aligned offset (set 2's uniform block)
    Buffer positions_;  // the vertices' positions alone (kBindPositions)
    Buffer vertexExtras_;  // VertexExtra[], only where a mesh has extras
    Buffer vertexColors_;  // vec4[] (glTF COLOR_0), only where a mesh has colors
    Buffer clusters_, clusterSlots_, clusterSpans_;
    uint32_t slotCount_ = 0, spanCount_ = 0;
    uint64_t culledIndexCount_ = 0;
    bool geometryByAddress_ = false;
    uint32_t lightTypes_ = 0;  // bit 1 << kLight* for each light type the scene has (kSpecLightTypes)
    Buffer geometryPlaceholder_;  // bound in place of vertices and indices read by address
    std::vector<Image> textures_;
    Image white_;
    VkSampler nearest_ = VK_NULL_HANDLE;
    std::map<std::tuple<uint32_t, uint32_t, bool, bool, bool, bool>, VkSampler> samplers_;  // by texture sampler state
    VkSampler samplerFor(const Texture& tex);
    VkDescriptorSetLayout sceneLayout_ = VK_NULL_HANDLE, materialLayout_ = VK_NULL_HANDLE;
    DescriptorPool pool_;
    VkDescriptorSet sceneSet_ = VK_NULL_HANDLE;
    std::vector<VkDescriptorSet> materialSets_;
    std::vector<Draw> draws_;
    std::vector<uint32_t> drawOrder_;
};

// How many patches one draw holds at the frame's levels: llvmpipe (Mesa
// 22.3) numbers a draw's generated vertices in 16 bits and joins vertices of
// different patches into stray triangles past 2^16, so a draw's patches stay
// under that at the frame's highest level. A few more draws cost other
// devices next to nothing.
uint32_t patchesPerDraw(const FrameConstants& frame);

// Records one instance's draw: indexed, or for patches (paper §5.1) as many
// vertices as indices without the index buffer (patch.vert.glsl reads it),
// in draws of `perDraw` patches.
// The cluster culling pass's output (common/cluster_cull_pass.h): per
// instance with draw slots, its draws from its first slot on, and their count.
struct ClusterDraws {
    VkBuffer draws = VK_NULL_HANDLE, counts = VK_NULL_HANDLE;
    // Occlusion culling: the culled index buffer its draws index (the mesh's
    // triangles with the hidden ones made degenerate); null: the scene's.
    VkBuffer indices = VK_NULL_HANDLE;
    bool late = false;  // occlusion culling's late phase: instances without draw slots were drawn whole early
};

// The index buffer a raster pass's draws read: the scene's, or for culled
// draws the culled one; bound where it changes.
class IndexBinding {
public:
    explicit IndexBinding(const GpuScene& scene) : scene_(scene.indexBuffer().handle()) {}
    void bind(VkCommandBuffer cmd, VkBuffer buffer) {
        if (buffer == VK_NULL_HANDLE) buffer = scene_;
        if (buffer != bound_) vkCmdBindIndexBuffer(cmd, buffer, 0, VK_INDEX_TYPE_UINT32);
        bound_ = buffer;
    }

private:
    VkBuffer scene_, bound_ = VK_NULL_HANDLE;
};

// With `cluster` draws, an instance with draw slots draws what culling kept
// of it: one indirect draw per run of kept clusters, counted on the GPU.
inline void drawInstance(VkCommandBuffer cmd, const GpuScene::Draw& d, bool patches, uint32_t perDraw,
                         ClusterDraws cluster, IndexBinding& indices) {
    if (cluster.late && (patches || d.slotCount == 0)) return;
    if (patches) {
        for (uint32_t first = 0; first < d.indexCount; first += 3 * perDraw)
            vkCmdDraw(cmd, std::min(d.indexCount - first, 3 * perDraw), 1, d.firstIndex + first, 0);
    } else if (cluster.draws != VK_NULL_HANDLE && d.slotCount > 0) {
        indices.bind(cmd, cluster.indices);
        // A span's draws from its first slot on (cluster_runs.comp.glsl).
        for (uint32_t k = 0, slot = 0; slot < d.slotCount; ++k, slot += vbgl::kClusterSpanSlots)
            vkCmdDrawIndexedIndirectCount(cmd, cluster.draws,
                                          VkDeviceSize(d.firstSlot + slot) * sizeof(vbgl::ClusterDrawArgs), cluster.counts,
                                          VkDeviceSize(d.firstSpan + k) * sizeof(uint32_t),
                                          std::min(d.slotCount - slot, vbgl::kClusterSpanSlots),
                                          sizeof(vbgl::ClusterDrawArgs));
    } else {
        indices.bind(cmd, VK_NULL_HANDLE);
        vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
    }
}

}  // namespace vb
