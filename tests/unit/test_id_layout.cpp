// ID encoding (paper §2) round-trips at the extremes, and the 64-bit switch.
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/id_layout.h"
#include "shared/id_encoding.h"

namespace vb {
namespace {

glm::uvec2 roundTrip(const IdLayout& l, uint32_t instance, uint32_t triangle) {
    glm::uvec2 raw = vbgl::encodeVisId(instance, triangle, l.triangleBits, l.mode());
    return vbgl::decodeVisId(raw, l.triangleBits, l.mode());
}

TEST(IdLayout, SplitFollowsLargestMesh) {
    EXPECT_EQ(chooseIdLayout(1, 1).triangleBits, 0u);
    EXPECT_EQ(chooseIdLayout(1, 2).triangleBits, 1u);
    EXPECT_EQ(chooseIdLayout(122, 760).triangleBits, 10u);   // spheres
    EXPECT_EQ(chooseIdLayout(10, 1024).triangleBits, 10u);
    EXPECT_EQ(chooseIdLayout(10, 1025).triangleBits, 11u);
    EXPECT_FALSE(chooseIdLayout(122, 760).wide);
    EXPECT_EQ(chooseIdLayout(122, 760).bytesPerSample(), 4u);
}

TEST(IdLayout, ExtremesRoundTrip) {
    for (uint32_t triBits : {0u, 1u, 10u, 17u, 24u, 31u}) {
        IdLayout l{triBits, false};
        uint32_t maxTri = triBits ? (1u << triBits) - 1 : 0;
        uint32_t maxInstance = uint32_t((1ull << (32 - triBits)) - 2);  // all ones is background
        for (uint32_t inst : {0u, 1u, maxInstance}) {
            if (inst > maxInstance) continue;
            for (uint32_t tri : {0u, maxTri}) {
                glm::uvec2 d = roundTrip(l, inst, tri);
                EXPECT_EQ(d.x, inst) << triBits;
                EXPECT_EQ(d.y, tri) << triBits;
                EXPECT_NE(vbgl::encodeVisId(inst, tri, triBits, 0).x, vbgl::kBackgroundId);
            }
        }
        // The chooser accepts exactly up to maxInstance + 1 instances for this split.
        uint64_t meshTris = triBits ? (1ull << triBits) : 1;
        EXPECT_FALSE(chooseIdLayout(uint64_t(maxInstance) + 1, meshTris).wide) << triBits;
        if (triBits > 0) {
            EXPECT_TRUE(chooseIdLayout(uint64_t(maxInstance) + 2, meshTris).wide) << triBits;
        }
    }
}

TEST(IdLayout, BackgroundDecodes) {
    glm::uvec2 bg = vbgl::decodeVisId({vbgl::kBackgroundId, 0}, 10, 0);
    EXPECT_EQ(bg.x, vbgl::kBackgroundId);
    EXPECT_EQ(bg.y, vbgl::kBackgroundId);
    bg = vbgl::decodeVisId({vbgl::kBackgroundId, vbgl::kBackgroundId}, 0, 1);
    EXPECT_EQ(bg.x, vbgl::kBackgroundId);
    EXPECT_EQ(bg.y, vbgl::kBackgroundId);
}

TEST(IdLayout, WideSwitchAndRoundTrip) {
    IdLayout l = chooseIdLayout(40001, 1u << 17);  // 17 triangle bits leave 15 for 40001 instances: no
    EXPECT_TRUE(l.wide);
    EXPECT_EQ(l.bytesPerSample(), 8u);
    glm::uvec2 d = roundTrip(l, 0xFFFFFFFEu, 0xFFFFFFFEu);
    EXPECT_EQ(d.x, 0xFFFFFFFEu);
    EXPECT_EQ(d.y, 0xFFFFFFFEu);
    EXPECT_FALSE(chooseIdLayout(32767, 1u << 17).wide);
    EXPECT_TRUE(chooseIdLayout(32768, 1u << 17).wide);
    EXPECT_FALSE(chooseIdLayout(0xFFFFFFFFull, 1).wide);  // 0 triangle bits: instances 0..2^32-2
    EXPECT_THROW(chooseIdLayout(0xFFFFFFFFull, 2), Error);
    EXPECT_THROW(chooseIdLayout(1, 0xFFFFFFFFull), Error);
}

// Paper §5.1's 8-byte patch sample: word 0 the 32-bit split, word 1 the
// patch UV; both words name the record (two generated triangles of one
// patch in a pixel are two), and word 0 must hold instance and patch.
TEST(IdLayout, PatchSample) {
    IdLayout l = chooseIdLayout(131, 1152, true);
    EXPECT_TRUE(l.patchUv);
    EXPECT_EQ(l.bytesPerSample(), 8u);
    EXPECT_EQ(l.mode(), vbgl::kIdsPatch);
    EXPECT_EQ(l.triangleBits, 11u);
    glm::uvec2 raw = vbgl::encodeVisId(130, 1151, l.triangleBits, l.mode());
    raw.y = glm::packHalf2x16(glm::vec2(0.25f, 0.5f));
    EXPECT_EQ(vbgl::decodeVisId(raw, l.triangleBits, l.mode()), glm::uvec2(130, 1151));
    glm::uvec2 other = raw;
    other.y = glm::packHalf2x16(glm::vec2(0.75f, 0.125f));
    EXPECT_TRUE(vbgl::sameVisId(raw, raw));
    EXPECT_FALSE(vbgl::sameVisId(raw, other));  // one patch, two UVs: two generated triangles
    other = raw;
    other.x ^= 1u;
    EXPECT_FALSE(vbgl::sameVisId(raw, other));
    EXPECT_THROW(chooseIdLayout(40001, 1u << 17, true), Error);  // fits only the two-word (instance, triangle) form
}

}  // namespace
}  // namespace vb
