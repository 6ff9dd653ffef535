#include "render/gpu_scene.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <set>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/clusters.h"

namespace vb {

std::vector<BindingDesc> sceneSetBindings() {
    using namespace vbgl;
    return {{kBindFrame, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER}, {kBindInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
            {kBindMaterials, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {kBindVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
            {kBindIndices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {kBindLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
            {kBindPositions, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {kBindLightBlock, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER}};
}

std::vector<BindingDesc> materialSetBindings() {
    return {{vbgl::kBindMaterialTexture, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
            {vbgl::kBindEmissiveTexture, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
            {vbgl::kBindMetalRoughTexture, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
            {vbgl::kBindOcclusionTexture, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
            {vbgl::kBindNormalTexture, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
            {vbgl::kBindHeightTexture, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
            {vbgl::kBindMaterialParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER}};
}

uint32_t materialMaps(const Material& m) {
    return (m.metalRoughTexture >= 0 ? vbgl::kMapMetalRough : 0u) | (m.occlusionTexture >= 0 ? vbgl::kMapOcclusion : 0u) |
           (m.normalTexture >= 0 ? vbgl::kMapNormal : 0u) | (m.emissiveTexture >= 0 ? vbgl::kMapEmissive : 0u) |
           (m.normalTexture >= 0 && m.vertexTangents ? vbgl::kMapTangents : 0u) | (m.patches ? vbgl::kMapPatches : 0u) |
           (m.readsTexCoord1() ? vbgl::kMapUv1 : 0u) | (m.vertexColors ? vbgl::kMapVertexColors : 0u);
}

MaterialKernel materialKernel(const Material& m) { return {uint32_t(m.surface), uint32_t(m.vertex), materialMaps(m)}; }

SpecConstants GpuScene::specConstants() const {
    return SpecConstants()
        .set(vbgl::kSpecLightTypes, lightTypes_)
        .set(vbgl::kSpecLightBlock, lightBlock_ ? 1u : 0u)
        .set(vbgl::kSpecGeometryByAddress, geometryByAddress_ ? 1u : 0u);
}

SpecConstants GpuScene::specConstants(const Material& m) const {
    return specConstants()
        .set(vbgl::kSpecSurfaceShader, uint32_t(m.surface))
        .set(vbgl::kSpecVertexShader, uint32_t(m.vertex))
        .set(vbgl::kSpecMaterialMaps, materialMaps(m));
}

namespace {

VkSamplerAddressMode addressMode(Texture::Wrap w) {
    switch (w) {
        case Texture::Wrap::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
        case Texture::Wrap::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
        default: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    }
}

// The sampler a texture asks for (repeat and trilinear by default).
VkSampler makeSampler(VkDevice device, const Texture& t) {
    VkSamplerCreateInfo ci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    ci.magFilter = t.magNearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
    ci.minFilter = t.minNearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
    ci.mipmapMode = t.mipNearest ? VK_SAMPLER_MIPMAP_MODE_NEAREST : VK_SAMPLER_MIPMAP_MODE_LINEAR;
    ci.addressModeU = addressMode(t.wrapU);
    ci.addressModeV = addressMode(t.wrapV);
    ci.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    ci.maxLod = t.useMips ? VK_LOD_CLAMP_NONE : 0.0f;
    VkSampler s;
    VK_CHECK(vkCreateSampler(device, &ci, nullptr, &s));
    return s;
}

// RGBA8 texture with all its mips, left in SHADER_READ_ONLY_OPTIMAL: _SRGB for
// color data (the sampler decodes to linear), _UNORM for linear data (Texture::srgb).
Image uploadTexture(const Context& ctx, const Texture& tex) {
    VkDeviceSize total = 0;
    for (auto& m : tex.mips) total += m.size();
    Buffer staging(ctx, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, Memory::Host, tex.name + " (staging)");
    const VkFormat format = tex.srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
    Image image(ctx, {format, tex.width, tex.height, uint32_t(tex.mips.size()), VK_SAMPLE_COUNT_1_BIT,
                      VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, tex.name});
    std::vector<VkBufferImageCopy> regions;
    VkDeviceSize offset = 0;
    for (uint32_t level = 0; level < tex.mips.size(); ++level) {
        std::memcpy(static_cast<uint8_t*>(staging.mapped()) + offset, tex.mips[level].data(), tex.mips[level].size());
        VkBufferImageCopy r{};
        r.bufferOffset = offset;
        r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
        r.imageExtent = {std::max(1u, tex.width >> level), std::max(1u, tex.height >> level), 1};
        regions.push_back(r);
        offset += tex.mips[level].size();
    }
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        imageBarrier(cmd, image.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_COPY_BIT,
                     VK_ACCESS_2_TRANSFER_WRITE_BIT);
        vkCmdCopyBufferToImage(cmd, staging.handle(), image.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                               uint32_t(regions.size()), regions.data());
        imageBarrier(cmd, image.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                     VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_SHADER_READ_BIT);
    });
    return image;
}

}  // namespace

GpuScene::GpuScene(const Context& ctx, const Scene& scene) : ctx_(ctx), scene_(scene) {
    validateScene(scene);
    stats_ = computeStats(scene);
    ids_ = chooseIdLayout(stats_.instances, stats_.maxMeshTriangles, stats_.patches > 0);
    if (scene.lights.size() > kMaxLights)
        throw Error(fmt::format("scene '{}' has {} lights; light lists support at most {}", scene.name,
                                scene.lights.size(), kMaxLights));
    if (scene.materials.size() > kMaxMaterials)
        throw Error(fmt::format("scene '{}' has {} materials; worklists support at most {}", scene.name,
                                scene.materials.size(), kMaxMaterials));

    // One vertex and one index buffer for all meshes; instances point into them.
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    std::vector<uint32_t> vertexBase, indexBase;
    uint64_t vcount = 0, icount = 0;
    for (auto& m : scene.meshes) vcount += m.vertices.size(), icount += m.indices.size();
    if (vcount > 0xFFFFFFFFull || icount > 0xFFFFFFFFull)
        throw Error(fmt::format("scene '{}' has more than 2^32 vertices or indices", scene.name));
    vertices.reserve(vcount);
    indices.reserve(icount);
    // The extra stream, parallel to the vertices, only where some mesh has one.
    bool anyExtras = std::any_of(scene.meshes.begin(), scene.meshes.end(), [](const Mesh& m) { return !m.extras.empty(); });
    std::vector<VertexExtra> extras;
    if (anyExtras) extras.reserve(vcount);
    // The color stream likewise; white where a mesh has none.
    bool anyColors = std::any_of(scene.meshes.begin(), scene.meshes.end(), [](const Mesh& m) { return !m.colors.empty(); });
    std::vector<glm::vec4> colors;
    if (anyColors) colors.reserve(vcount);
    for (auto& m : scene.meshes) {
        vertexBase.push_back(uint32_t(vertices.size()));
        indexBase.push_back(uint32_t(indices.size()));
        vertices.insert(vertices.end(), m.vertices.begin(), m.vertices.end());
        indices.insert(indices.end(), m.indices.begin(), m.indices.end());
        if (anyExtras) {
            if (m.extras.empty()) extras.resize(extras.size() + m.vertices.size(), VertexExtra{});
            else extras.insert(extras.end(), m.extras.begin(), m.extras.end());
        }
        if (anyColors) {
            if (m.colors.empty()) colors.resize(colors.size() + m.vertices.size(), glm::vec4(1.0f));
            else colors.insert(colors.end(), m.colors.begin(), m.colors.end());
        }
    }
    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    // Shaders read them as storage buffers where both fit maxStorageBufferRange,
    // else by device address (FrameConstants), which lifts the limit but loads
    // slower on some devices (llvmpipe's visibility frame took 1.2-1.3x).
    const uint64_t range = ctx.info().maxStorageBufferRange;
    geometryByAddress_ = vertices.size() * sizeof(Vertex) > range || indices.size() * sizeof(uint32_t) > range;
    const VkBufferUsageFlags geometry = VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT | (geometryByAddress_ ? 0u : storage);
    vertices_ = uploadVector(ctx, vertices, geometry | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "vertices");
    indices_ = uploadVector(ctx, indices, geometry | VK_BUFFER_USAGE_INDEX_BUFFER_BIT, "indices");
    std::vector<glm::vec3> positions(vertices.size());
    std::transform(vertices.begin(), vertices.end(), positions.begin(), [](const Vertex& v) { return v.position; });
    positions_ = uploadVector(ctx, positions, geometry, "positions");
    // The bindings need a buffer either way; read only where the geometry fits.
    if (geometryByAddress_) geometryPlaceholder_ = uploadVector(ctx, std::vector<Vertex>{}, storage, "geometry placeholder");
    if (anyExtras) vertexExtras_ = uploadVector(ctx, extras, VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT, "vertex extras");
    if (anyColors) vertexColors_ = uploadVector(ctx, colors, VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT, "vertex colors");

    // Clusters: the mesh's own, or for a mesh made without them (by hand),
    // runs of its triangles as they are.
    std::vector<vbgl::Cluster> clusters;
    std::vector<uint32_t> clusterBase, clusterCount;
    for (const Mesh& m : scene.meshes) {
        clusterBase.push_back(uint32_t(clusters.size()));
        if (m.clusters.empty() && !m.indices.empty()) {
            Mesh scanned = m;
            buildClusters(scanned, ClusterOrder::Keep);
            clusters.insert(clusters.end(), scanned.clusters.begin(), scanned.clusters.end());
        } else {
            clusters.insert(clusters.end(), m.clusters.begin(), m.clusters.end());
        }
        clusterCount.push_back(uint32_t(clusters.size()) - clusterBase.back());
    }
    std::vector<vbgl::ClusterSlot> slots;
    std::vector<vbgl::ClusterSpan> spans;

    std::vector<GpuInstance> instances;
    std::set<uint32_t> used, transparentUsed;
    for (uint32_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& in = scene.instances[i];
        GpuInstance g{};
        g.objectToWorld = glm::mat4x3(in.transform);
        g.normalToWorld = glm::transpose(glm::inverse(glm::mat3(in.transform)));
        g.vertexBase = vertexBase[in.mesh];
        g.indexBase = indexBase[in.mesh];
        g.triangleCount = scene.meshes[in.mesh].triangleCount();
        g.material = in.material;
        instances.push_back(g);
        if (scene.materials[in.material].blend) {
            transparent_.push_back(i);
            transparentUsed.insert(in.material);
            // The sort key of backToFront: where the mesh has no vertices, the instance's origin.
            Bounds b = meshBounds(scene.meshes[in.mesh]);
            transparentCentre_.push_back(b.empty() ? glm::vec3(in.transform[3]) : b.transformed(in.transform).centre());
        } else {
            used.insert(in.material);
        }
        // glTF (and every scene here) winds front faces counter-clockwise; the
        // y-flipped projection keeps that orientation in framebuffer space.
        bool mirrored = glm::determinant(glm::mat3(in.transform)) < 0.0f;
        const Material& mat = scene.materials[in.material];
        Draw d{g.triangleCount * 3, g.indexBase, int32_t(g.vertexBase), i,
               mat.doubleSided ? VkCullModeFlags(VK_CULL_MODE_NONE) : VkCullModeFlags(VK_CULL_MODE_BACK_BIT),
               mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE};
        if (!mat.blend && !mat.patches) {
            // The cone may cull where back faces are culled and the vertices stay put.
            uint32_t flags = !mat.doubleSided && mat.vertex == VertexShader::Static ? vbgl::kSlotConeTest : 0u;
            // The compute rasterizer tests no texture and culls as the draw does.
            if (!mat.alphaMasked()) flags |= vbgl::kSlotComputeRaster;
            if (!mat.doubleSided) flags |= vbgl::kSlotBackfaceCull;
            if (mirrored) flags |= vbgl::kSlotMirrored;
            d.firstSlot = uint32_t(slots.size());
            d.slotCount = clusterCount[in.mesh];
            d.firstSpan = uint32_t(spans.size());
            for (uint32_t c = 0; c < d.slotCount; ++c) {
                const vbgl::Cluster& cl = clusters[clusterBase[in.mesh] + c];
                slots.push_back({i, clusterBase[in.mesh] + c, flags, 0, uint32_t(culledIndexCount_ + 3 * cl.firstTriangle)});
            }
            culledIndexCount_ += 3ull * g.triangleCount;
            for (uint32_t c = 0; c < d.slotCount; c += vbgl::kClusterSpanSlots)
                spans.push_back({i, d.firstSlot + c, std::min(d.slotCount - c, vbgl::kClusterSpanSlots)});
        }
        draws_.push_back(d);
    }
    for (uint32_t i = 0; i < scene.instances.size(); ++i)
        if (!scene.materials[scene.instances[i].material].blend) drawOrder_.push_back(i);
    std::stable_sort(drawOrder_.begin(), drawOrder_.end(), [&](uint32_t a, uint32_t b) {
        const Material &ma = scene.materials[scene.instances[a].material], &mb = scene.materials[scene.instances[b].material];
        if (ma.alphaMasked() != mb.alphaMasked()) return mb.alphaMasked();
        return scene.instances[a].material < scene.instances[b].material;
    });
    // Each slot's place in the draw order (occlusion culling keeps its tie-breaking, cluster_cull.comp.glsl).
    uint32_t rank = 0;
    for (uint32_t i : drawOrder_)
        for (uint32_t k = 0; k < draws_[i].slotCount; ++k) slots[draws_[i].firstSlot + k].rank = rank++;
    slotCount_ = uint32_t(slots.size());
    // Never empty: a binding needs a buffer.
    if (clusters.empty()) clusters.push_back({});
    if (slots.empty()) slots.push_back({});
    clusters_ = uploadVector(ctx, clusters, storage, "clusters");
    clusterSlots_ = uploadVector(ctx, slots, storage, "cluster slots");
    spanCount_ = uint32_t(spans.size());
    if (spans.empty()) spans.push_back({});
    clusterSpans_ = uploadVector(ctx, spans, storage, "cluster slot spans");
    usedMaterials_.assign(used.begin(), used.end());
    transparentMaterials_.assign(transparentUsed.begin(), transparentUsed.end());
    for (uint32_t m : usedMaterials_) hasEmissiveTextures_ = hasEmissiveTextures_ || scene.materials[m].emissiveTexture >= 0;
    instances_ = uploadVector(ctx, instances, storage, "instances");

    std::vector<GpuMaterial> materials;
    for (auto& m : scene.materials) {
        GpuMaterial g{};
        g.diffuse = m.diffuse;
        g.exponent = m.exponent;
        g.specular = m.specular;
        g.surfaceShader = uint32_t(m.surface);
        g.params = m.params;
        g.vertexParams = m.vertexParams;
        g.vertexShader = uint32_t(m.vertex);
        g.textured = m.texture >= 0;
        g.opacity = m.opacity;
        g.alphaCutoff = m.alphaCutoff;
        g.uvRow0 = m.uvRow0;
        g.uvRow1 = m.uvRow1;
        g.baseTexCoord = m.baseTexCoord;
        g.emissive = m.emissive;
        g.metallic = m.metallic;
        g.roughness = m.roughness;
        g.occlusionStrength = m.occlusionStrength;
        g.normalScale = m.normalScale;
        auto uv = [](const UvTransform& t) { return vbgl::GpuUvTransform{t.row0, t.row1, t.texCoord}; };
        g.emissiveUv = uv(m.emissiveUv);
        g.metalRoughUv = uv(m.metalRoughUv);
        g.occlusionUv = uv(m.occlusionUv);
        g.normalUv = uv(m.normalUv);
        g.displacement = m.heightTexture >= 0 ? m.displacement : 0.0f;  // no map: the white stand-in would offset
        g.phongShape = m.phongShape;
        g.vertexColors = m.vertexColors ? 1u : 0u;
        materials.push_back(g);
    }
    materials_ = uploadVector(ctx, materials, storage, "materials");
    // The same parameters once more, each at an offset a uniform binding may start at.
    const size_t align = std::max<size_t>(ctx.info().minUniformBufferOffsetAlignment, 4);
    const size_t materialStride = (sizeof(GpuMaterial) + align - 1) / align * align;
    std::vector<uint8_t> params(std::max<size_t>(materials.size(), 1) * materialStride);
    for (size_t i = 0; i < materials.size(); ++i) std::memcpy(params.data() + i * materialStride, &materials[i], sizeof(GpuMaterial));
    materialParams_ = uploadVector(ctx, params, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, "material parameters");

    std::vector<GpuLight> lights;
    for (auto& l : scene.lights) {
        GpuLight g{};
        g.position = l.position;
        g.radius = l.radius;
        g.color = l.color;
        g.invRadiusSquared = 1.0f / (l.radius * l.radius);
        g.direction = glm::normalize(l.direction);
        g.type = uint32_t(l.type);
        lightTypes_ |= 1u << g.type;
        // KHR_lights_punctual's cone: scale = 1 / max(0.001, cos inner - cos outer), offset = -cos outer * scale.
        float cosInner = std::cos(l.innerCone), cosOuter = std::cos(l.outerCone);
        g.spotScale = 1.0f / std::max(0.001f, cosInner - cosOuter);
        g.spotOffset = -cosOuter * g.spotScale;
        g.cosOuter = cosOuter;
        g.sinOuter = std::sin(l.outerCone);
        lights.push_back(g);
    }
    lights_ = uploadVector(ctx, lights, storage | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, "lights");
    lightBlock_ = lights_.size() <= ctx.info().maxUniformBufferRange;
    frame_ = Buffer(ctx, sizeof(FrameConstants), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, Memory::Host, "frame constants");

    for (auto& t : scene.textures) textures_.push_back(uploadTexture(ctx, t));
    Texture white{"white", 1, 1, {{255, 255, 255, 255}}};
    white_ = uploadTexture(ctx, white);
    Texture point;  // texelFetch of the visibility and G-buffer targets; the depth pyramid's gathers clamp
    point.magNearest = point.minNearest = point.mipNearest = true;
    point.wrapU = point.wrapV = Texture::Wrap::ClampToEdge;
    point.useMips = false;
    nearest_ = makeSampler(ctx.device(), point);

    sceneLayout_ = makeSetLayout(ctx.device(), sceneSetBindings());
    materialLayout_ = makeSetLayout(ctx.device(), materialSetBindings());
    pool_ = DescriptorPool(ctx.device(), uint32_t(scene.materials.size()) + 1);
    sceneSet_ = pool_.allocate(sceneLayout_);
    DescriptorWriter(sceneSet_)
        .uniform(vbgl::kBindFrame, frame_).storage(vbgl::kBindInstances, instances_).storage(vbgl::kBindMaterials, materials_)
        .storage(vbgl::kBindVertices, geometryByAddress_ ? geometryPlaceholder_ : vertices_)
        .storage(vbgl::kBindIndices, geometryByAddress_ ? geometryPlaceholder_ : indices_).storage(vbgl::kBindLights, lights_)
        .uniform(vbgl::kBindLightBlock, lights_, 0, std::min<VkDeviceSize>(lights_.size(), ctx.info().maxUniformBufferRange))
        .storage(vbgl::kBindPositions, geometryByAddress_ ? geometryPlaceholder_ : positions_)
        .update(ctx.device());
    for (size_t mi = 0; mi < scene.materials.size(); ++mi) {
        const Material& m = scene.materials[mi];
        VkDescriptorSet set = pool_.allocate(materialLayout_);
        auto image = [&](int32_t t) -> const Image& { return t >= 0 ? textures_[size_t(t)] : white_; };
        auto sampler = [&](int32_t t) { return samplerFor(t >= 0 ? scene.textures[size_t(t)] : Texture{}); };
        DescriptorWriter(set)
            .sampled(vbgl::kBindMaterialTexture, image(m.texture).view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, sampler(m.texture))
            .sampled(vbgl::kBindEmissiveTexture, image(m.emissiveTexture).view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, sampler(m.emissiveTexture))
            .sampled(vbgl::kBindMetalRoughTexture, image(m.metalRoughTexture).view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, sampler(m.metalRoughTexture))
            .sampled(vbgl::kBindOcclusionTexture, image(m.occlusionTexture).view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, sampler(m.occlusionTexture))
            .sampled(vbgl::kBindNormalTexture, image(m.normalTexture).view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, sampler(m.normalTexture))
            .sampled(vbgl::kBindHeightTexture, image(m.heightTexture).view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, sampler(m.heightTexture))
            .uniform(vbgl::kBindMaterialParams, materialParams_, mi * materialStride, sizeof(GpuMaterial))
            .update(ctx.device());
        materialSets_.push_back(set);
    }
}

GpuScene::~GpuScene() {
    VkDevice d = ctx_.device();
    vkDestroySampler(d, nearest_, nullptr);
    for (auto& [key, s] : samplers_) vkDestroySampler(d, s, nullptr);
    vkDestroyDescriptorSetLayout(d, sceneLayout_, nullptr);
    vkDestroyDescriptorSetLayout(d, materialLayout_, nullptr);
}

void CullState::apply(VkCommandBuffer cmd, VkCullModeFlags cull, VkFrontFace frontFace) {
    if (cull != cull_) vkCmdSetCullMode(cmd, cull_ = cull);
    if (frontFace != frontFace_) vkCmdSetFrontFace(cmd, frontFace_ = frontFace);
}

uint32_t patchesPerDraw(const FrameConstants& f) {
    // The vertices of one patch at level n: its rings of n, n - 2, ...
    // segments a side, and the centre where n is even.
    // At most the device's maximum, which the tessellator clamps to (and 1 without tessellation).
    const float level = f.tessEdgePixels > 0 ? f.tessMaxLevel : std::min(f.tessLevel, f.tessMaxLevel);
    const uint32_t n = uint32_t(std::ceil(std::max(1.0f, level)));
    uint32_t vertices = n % 2 == 0 ? 1 : 0;
    for (uint32_t m = n; m >= 1 && m <= n; m -= 2) vertices += 3 * m;
    return std::max(1u, 65535u / vertices);
}

void checkTessellation(const DeviceInfo& device, const Scene& scene, const FrameSettings& s) {
    if (s.tessLevel < 1) throw Error("tessellation level 0: levels start at 1");
    if (!(s.tessEdgePixels >= 0.0f) || !std::isfinite(s.tessEdgePixels))
        throw Error(fmt::format("adaptive tessellation edge length {} pixels is not a positive number", s.tessEdgePixels));
    bool patches = false;
    for (const Material& m : scene.materials) patches = patches || m.patches;
    if (!patches) return;
    if (!device.tessellation)
        throw Error(fmt::format("scene '{}' has patches, but device '{}' lacks tessellationShader", scene.name, device.name));
    if (s.tessLevel > device.maxTessellationLevel)
        throw Error(fmt::format("tessellation level {} exceeds the maxTessellationGenerationLevel {} of device '{}'",
                                s.tessLevel, device.maxTessellationLevel, device.name));
}

FrameConstants GpuScene::frameConstants(const FrameSettings& s) const {
    const Camera& cam = s.camera;
    FrameConstants f{};
    float aspect = float(s.width) / float(s.height);
    f.view = glm::lookAt(cam.position, cam.target, cam.up);
    f.proj = glm::perspective(glm::radians(cam.fovYDegrees), aspect, cam.nearPlane, cam.farPlane);
    f.proj[1][1] *= -1.0f;  // Vulkan's framebuffer y points down: keep row 0 at the top
    f.viewProj = f.proj * f.view;
    f.cameraPos = cam.position;
    f.time = s.time;
    glm::vec3 forward = glm::normalize(cam.target - cam.position);
    glm::vec3 right = glm::normalize(glm::cross(forward, cam.up));
    glm::vec3 up = glm::cross(right, forward);
    float tanHalf = std::tan(glm::radians(cam.fovYDegrees) * 0.5f);
    f.cameraForward = forward;
    f.cameraRight = right * tanHalf * aspect;
    f.cameraDown = -up * tanHalf;
    f.nearPlane = cam.nearPlane;
    f.farPlane = cam.farPlane;
    f.clearColor = glm::vec4(scene_.clearColor, 1.0f);
    f.width = s.width;
    f.height = s.height;
    f.samples = s.samples;
    f.tilesX = (s.width + kTileWidth - 1) / kTileWidth;
    f.tilesY = (s.height + kTileHeight - 1) / kTileHeight;
    f.lightCount = uint32_t(scene_.lights.size());
    f.triBits = ids_.triangleBits;
    f.wideIds = ids_.mode();
    f.tessLevel = float(s.tessLevel);
    f.tessEdgePixels = s.tessEdgePixels;
    f.tessMaxLevel = float(ctx_.info().maxTessellationLevel);
    f.materialCount = uint32_t(scene_.materials.size());
    f.instanceCount = uint32_t(scene_.instances.size());
    auto words = [](VkDeviceAddress a) { return glm::uvec2(uint32_t(a), uint32_t(a >> 32)); };
    f.vertexAddress = words(vertices_.address());
    f.indexAddress = words(indices_.address());
    f.vertexExtraAddress = words(vertexExtras_ ? vertexExtras_.address() : 0);
    f.positionAddress = words(positions_.address());
    f.vertexColorAddress = words(vertexColors_ ? vertexColors_.address() : 0);
    f.flags = (s.shadingStats ? vbgl::kFlagShadingStats : 0u) | (s.barycentrics ? vbgl::kFlagBarycentrics : 0u) |
              (ctx_.info().standardSampleLocations ? vbgl::kFlagStandardSamples : 0u);
    f.transparencySeed = s.transparencySeed;
    return f;
}

VkSampler GpuScene::samplerFor(const Texture& t) {
    auto key = std::make_tuple(uint32_t(t.wrapU), uint32_t(t.wrapV), t.magNearest, t.minNearest, t.mipNearest, t.useMips);
    auto it = samplers_.find(key);
    if (it == samplers_.end()) it = samplers_.emplace(key, makeSampler(ctx_.device(), t)).first;
    return it->second;
}

void GpuScene::setFrame(const FrameConstants& constants) {
    std::memcpy(frame_.mapped(), &constants, sizeof constants);
    lastFrame_ = constants;
}

std::vector<uint32_t> GpuScene::shadedMaterials(TransparencyMethod method) const {
    if (method != TransparencyMethod::Stochastic) return usedMaterials_;
    std::vector<uint32_t> out = usedMaterials_;
    out.insert(out.end(), transparentMaterials_.begin(), transparentMaterials_.end());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

std::vector<uint32_t> GpuScene::backToFront(glm::vec3 eye) const {
    std::vector<std::pair<float, uint32_t>> keyed;
    for (size_t k = 0; k < transparent_.size(); ++k) {
        glm::vec3 d = transparentCentre_[k] - eye;
        keyed.push_back({-glm::dot(d, d), transparent_[k]});
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<uint32_t> order;
    for (auto& k : keyed) order.push_back(k.second);
    return order;
}

std::vector<std::pair<std::string, uint64_t>> GpuScene::resourceBytes() const {
    std::vector<std::pair<std::string, uint64_t>> out;
    for (const Buffer* b : {&vertices_, &indices_, &instances_, &materials_, &lights_, &clusters_, &clusterSlots_, &clusterSpans_})
        out.push_back({b->name(), b->size()});
    if (vertexExtras_) out.push_back({vertexExtras_.name(), vertexExtras_.size()});
    if (vertexColors_) out.push_back({vertexColors_.name(), vertexColors_.size()});
    uint64_t tex = 0;
    for (auto& t : textures_) tex += t.bytes();
    out.push_back({"textures", tex});
    return out;
}

}  // namespace vb
