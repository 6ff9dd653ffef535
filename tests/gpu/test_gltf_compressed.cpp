// KHR_draco_mesh_compression (Debian libdraco): a compressed file renders
// like its uncompressed twin, within the quantization Draco applied.
#include <filesystem>

#include "core/image_compare.h"
#include "gpu_test.h"
#include "scene/load.h"

namespace vb::test {
namespace {

// The Khronos sample 2CylinderEngine, stored plain and Draco-compressed (positions
// quantized to 14 bits of the model's extent, normals to 10).
TEST_F(GpuTest, DracoFileRendersLikeItsUncompressedTwin) {
    const std::string plain = assimpGltf2("2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
    const std::string draco = assimpGltf2("draco/2CylinderEngine.gltf");
    if (!std::filesystem::exists(plain) || !std::filesystem::exists(draco)) GTEST_SKIP() << "assimp-testmodels missing";
    Scene a = loadScene(plain), b = loadScene(draco);
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    ASSERT_EQ(a.instances.size(), b.instances.size());
    // The Draco encoder drops degenerate triangles (10,419 of the plain file's 75,730).
    uint64_t trisA = 0, trisB = 0;
    double extent = 0, worst = 0;
    for (size_t m = 0; m < a.meshes.size(); ++m) {
        const Mesh& mesh = a.meshes[m];
        for (uint32_t t = 0; t < mesh.triangleCount(); ++t) {
            uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
            glm::dvec3 p0(mesh.vertices[i0].position), p1(mesh.vertices[i1].position), p2(mesh.vertices[i2].position);
            glm::dvec3 area = glm::cross(p1 - p0, p2 - p0);
            trisA += i0 != i1 && i1 != i2 && i0 != i2 && glm::dot(area, area) > 1e-14;
        }
        trisB += b.meshes[m].triangleCount();
        glm::vec3 loA(1e30f), hiA(-1e30f), loB(1e30f), hiB(-1e30f);
        for (const Vertex& v : a.meshes[m].vertices) loA = glm::min(loA, v.position), hiA = glm::max(hiA, v.position);
        for (const Vertex& v : b.meshes[m].vertices) loB = glm::min(loB, v.position), hiB = glm::max(hiB, v.position);
        extent = std::max(extent, double(glm::length(hiA - loA)));
        worst = std::max({worst, double(glm::length(loA - loB)), double(glm::length(hiA - hiB))});
    }
    EXPECT_EQ(trisA, trisB);
    EXPECT_GT(extent, 0.0);
    EXPECT_LE(worst, extent * 1e-3) << "mesh bounds moved by more than quantization";
    // The same view and lights for both (the framing follows the bounds).
    b.camera = a.camera;
    b.lights = a.lights;
    for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
        FrameSettings s = smallFrame(a, supports(4) ? 4 : 1);
        GpuScene ga(gpu(), a), gb(gpu(), b);
        Rgba8Image ia = renderWith(kind, ga, s).image, ib = renderWith(kind, gb, s).image;
        ImageDifference d = compareImages(ia, ib, 16);
        std::printf("[draco] %s: PSNR %.2f dB, %.4f%% over 16/255 (max %d)\n", pipelineName(kind).c_str(), d.psnr,
                    100.0 * d.fractionOver, d.maxChannelDiff);
        // Quantized positions and normals move edges by a fraction of a pixel and
        // tilt highlights a little.
        EXPECT_GE(d.psnr, 35.0) << pipelineName(kind);
        EXPECT_LE(d.fractionOver, 0.01) << pipelineName(kind);
    }
}

}  // namespace
}  // namespace vb::test
