// Load-time mesh processing (scene/mesh_processing.h) changes how meshes are
// stored, never the picture: every pipeline renders a welded, reordered mesh
// as it renders the file's own. The visibility IDs differ (triangle indices
// follow the new order), so the images are compared.
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "gltf_writer.h"
#include "gpu_test.h"
#include "scene/load.h"

namespace vb::test {
namespace {

struct OnOff {
    Scene on, off;
};

OnOff load(const std::string& path) { return {loadScene(path), loadScene(path, {.meshProcessing = false})}; }

uint64_t vertexCount(const Scene& s) {
    uint64_t n = 0;
    for (const Mesh& m : s.meshes) n += m.vertices.size();
    return n;
}

// Processing on and off in the visibility, G-buffer and forward pipelines:
// identical, or within the golden tolerance (5/255 on at most 0.1% of pixels)
// where coplanar faces may resolve by draw order.
void expectSameImages(const OnOff& s, uint32_t samples, const std::string& label, bool identical) {
    FrameSettings fs = smallFrame(s.off, samples);
    fs.shading = ShadingStrategy::Paper;
    GpuScene on(gpu(), s.on), off(gpu(), s.off);
    for (PipelineKind k : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
        Rgba8Image a = renderWith(k, on, fs).image, b = renderWith(k, off, fs).image;
        ImageDifference d = compareImages(a, b, kGoldenChannelTolerance);
        std::printf("[mesh processing] %s %s %u spp: PSNR %.2f dB, %.4f%% over %d/255 (max %d)\n", label.c_str(),
                    pipelineName(k).c_str(), samples, d.psnr, 100.0 * d.fractionOver, kGoldenChannelTolerance,
                    d.maxChannelDiff);
        EXPECT_LE(d.fractionOver, kGoldenMaxDifferingFraction) << label << " " << pipelineName(k);
        if (identical) {
            EXPECT_EQ(d.maxChannelDiff, 0) << label << " " << pipelineName(k);
        }
    }
}

class MeshProcessingTest : public GpuTest {};

// A smooth textured grid stored as a triangle soup welds to its grid points
// and renders identically: no triangles overlap, so draw order cannot matter
// (the same vertex values and corner order give the same fragments).
TEST_F(MeshProcessingTest, WeldedSoupRendersAsStored) {
    gltf::Bin bin;
    gltf::json d = gltf::soupGridDoc(bin, 24);
    auto path = std::filesystem::temp_directory_path() / ("visbuf_soup_gpu_" + std::to_string(::getpid()) + ".gltf");
    std::ofstream(path) << gltf::embedded(d, bin);
    OnOff s = load(path.string());
    std::filesystem::remove(path);
    EXPECT_EQ(vertexCount(s.off), 6u * 24 * 24);
    EXPECT_EQ(vertexCount(s.on), 25u * 25);
    // The grid covers a good part of the frame (measured 20.6%).
    RenderedFrame f = renderVisibility(s.on, smallFrame(s.on, 1));
    uint64_t covered = 0;
    for (uint32_t y = 0; y < f.readback.height; ++y)
        for (uint32_t x = 0; x < f.readback.width; ++x) covered += f.readback.id(x, y, 0).x != vbgl::kBackgroundId;
    EXPECT_GT(covered, uint64_t(f.readback.width) * f.readback.height / 8);
    expectSameImages(s, 1, "soup grid", true);
    if (supports(4)) expectSameImages(s, 4, "soup grid", true);
}

// A real file: 2CylinderEngine (many meshes, coplanar duplicate faces, which
// may resolve differently when their triangles are drawn in another order;
// identical on lavapipe).
TEST_F(MeshProcessingTest, RealFileRendersAsStored) {
    const std::string path = assimpGltf2("2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing: install assimp-testmodels";
    OnOff s = load(path);
    std::printf("[mesh processing] 2CylinderEngine: %llu vertices off, %llu on\n",
                (unsigned long long)vertexCount(s.off), (unsigned long long)vertexCount(s.on));
    EXPECT_LE(vertexCount(s.on), vertexCount(s.off));
    expectSameImages(s, 1, "2CylinderEngine", false);
}

}  // namespace
}  // namespace vb::test
