#include "render/common/surface_draws.h"

namespace vb {

std::tuple<MaterialKernel, bool> SurfaceDraws::kernelKey(const Material& m) const {
    return {materialKernel(m), alphaTest_ && m.alphaMasked()};
}

SurfaceDraws::SurfaceDraws(const Context& ctx, const GpuScene& scene, const SurfaceDrawsDesc& desc)
    : scene_(scene), alphaTest_(desc.alphaTest) {
    const Scene& s = scene.scene();
    for (uint32_t m : desc.transparent ? scene.transparentMaterials() : scene.usedMaterials()) {
        auto key = kernelKey(s.materials[m]);
        if (kernels_.count(key)) continue;
        Pipeline p(ctx.device(), {sceneSetBindings(), desc.passSet, materialSetBindings()}, sizeof(vbgl::SurfaceDraw));
        Pipeline::GraphicsDesc d;
        d.vertex = spv::surface_pass_vert;
        d.fragment = desc.fragment;
        d.colorFormats = desc.colorFormats;
        d.depthFormat = desc.depthFormat;
        d.samples = VkSampleCountFlagBits(desc.samples);
        d.depthCompare = desc.depthCompare;
        d.depthWrite = desc.depthWrite;
        d.blend = desc.blend;
        d.vertexBindings = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
        d.vertexAttributes = {{vbgl::kAttribPosition, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
                              {vbgl::kAttribNormal, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
                              {vbgl::kAttribUv, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)}};
        if (s.materials[m].patches) {  // paper §5.1: the hull and domain stages every pipeline shares
            d.vertex = spv::patch_vert_surface;
            d.tessControl = spv::patch_tesc_surface;
            d.tessEval = spv::patch_tese_surface;
            d.vertexBindings.clear();  // patch.vert.glsl reads its indices and vertices itself
            d.vertexAttributes.clear();
        }
        d.spec = scene_.specConstants(s.materials[m]).set(vbgl::kSpecAlphaTest, std::get<1>(key) ? 1u : 0u);
        p.createGraphics(d);
        kernels_.emplace(key, std::move(p));
    }
}

void SurfaceDraws::record(VkCommandBuffer cmd, VkDescriptorSet passSet, ClusterDraws cluster) const {
    record(cmd, passSet, scene_.drawOrder(), cluster);
}

void SurfaceDraws::record(VkCommandBuffer cmd, VkDescriptorSet passSet, const std::vector<uint32_t>& order,
                          ClusterDraws cluster) const {
    const Scene& s = scene_.scene();
    VkDeviceSize zero = 0;
    VkBuffer vb = scene_.vertexBuffer().handle();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
    IndexBinding indices(scene_);
    uint32_t boundMaterial = UINT32_MAX;
    const Pipeline* bound = nullptr;
    CullState cull;
    const uint32_t perDraw = patchesPerDraw(scene_.frame());
    for (uint32_t i : order) {
        const Instance& inst = s.instances[i];
        const Material& mat = s.materials[inst.material];
        if (inst.material != boundMaterial) {
            const Pipeline& p = kernels_.at(kernelKey(mat));
            if (&p != bound) {
                vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.handle());
                bound = &p;
            }
            VkDescriptorSet sets[] = {scene_.sceneSet(), passSet, scene_.materialSet(inst.material)};
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout(), 0, 3, sets, 0, nullptr);
            boundMaterial = inst.material;
        }
        vbgl::SurfaceDraw push{};
        push.objectToWorld = inst.transform;
        push.normalToWorld = glm::mat3x4(glm::mat4(glm::transpose(glm::inverse(glm::mat3(inst.transform)))));
        push.instance = i;
        push.material = inst.material;
        pushConstants(cmd, *bound, push);
        const GpuScene::Draw& d = scene_.draws()[i];
        cull.apply(cmd, d.cull, d.frontFace);
        drawInstance(cmd, d, mat.patches, perDraw, cluster, indices);
    }
}

}  // namespace vb
