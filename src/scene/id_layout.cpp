#include "scene/id_layout.h"

#include <bit>

#include <fmt/format.h>

#include "core/error.h"

namespace vb {

std::string IdLayout::describe() const {
    if (patchUv)
        return fmt::format("64-bit: {}-bit instance, {}-bit patch or triangle, patch UV as two 16-bit floats",
                           instanceBits(), triangleBits);
    if (wide) return "64-bit (32-bit instance, 32-bit triangle)";
    return fmt::format("32-bit ({}-bit instance, {}-bit triangle)", instanceBits(), triangleBits);
}

IdLayout chooseIdLayout(uint64_t instanceCount, uint64_t maxMeshTriangles, bool patches) {
    // Largest values stored are count-1; all ones stays reserved for the background.
    uint32_t triBits = maxMeshTriangles <= 1 ? 0 : uint32_t(std::bit_width(maxMeshTriangles - 1));
    if (triBits < 32) {
        uint64_t instanceLimit = (1ull << (32 - triBits)) - 1;  // top instance value kept for the background
        if (instanceCount <= instanceLimit) return {triBits, patches, patches};
    }
    if (patches)
        throw Error(fmt::format("scene too large for the 8-byte patch sample: {} instances and {} patches or triangles "
                                "in one mesh do not share 32 bits", instanceCount, maxMeshTriangles));
    if (instanceCount >= 0xFFFFFFFFull || maxMeshTriangles >= 0xFFFFFFFFull)
        throw Error(fmt::format("scene too large for 64-bit visibility IDs ({} instances, {} triangles in one mesh)",
                                instanceCount, maxMeshTriangles));
    return {0, true};
}

}  // namespace vb
