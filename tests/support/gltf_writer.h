// Writes small glTF 2.0 files for tests: JSON documents, their binary
// payload, data URIs and GLB containers, PNG images.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vb::test::gltf {

using json = nlohmann::json;

constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125, kFloat = 5126;

std::string base64(const std::vector<uint8_t>& data);

// Binary payload of a test file.
struct Bin {
    std::vector<uint8_t> bytes;
    template <class T>
    size_t add(const std::vector<T>& values) {
        while (bytes.size() % 4) bytes.push_back(0);
        size_t offset = bytes.size();
        bytes.resize(offset + values.size() * sizeof(T));
        std::memcpy(bytes.data() + offset, values.data(), values.size() * sizeof(T));
        return offset;
    }
};

json doc();
int addView(json& d, size_t offset, size_t length, size_t stride = 0);
int addAccessor(json& d, int view, int componentType, uint64_t count, const char* type, size_t byteOffset = 0,
                bool normalized = false);
// One mesh with one primitive, one node using it, one scene.
void addSingleMesh(json& d, json primitive);
// A triangle in the z = 0 plane, counter-clockwise seen from +z.
json triangleDoc(Bin& bin);
// The square [-half, half]^2 in the z = 0 plane facing +z with normals and
// TEXCOORD_0, uv (0, 0) at its top left (top right when mirrored), material 0.
json quadDoc(Bin& bin, float half = 1.0f, bool mirrored = false);
std::vector<uint8_t> glbBytes(const json& d, const std::vector<uint8_t>& bin);
std::vector<uint8_t> pngBytes(int w, int h, const std::vector<uint8_t>& rgba);
std::vector<uint8_t> jpegBytes(int w, int h, const std::vector<uint8_t>& rgba);  // quality 95
// A wavy n x n grid over [-1, 1]^2 (facing +z) with smooth normals and a
// checker texture, written as a triangle soup: no indices, three vertices of
// its own per triangle, so every interior grid point is stored six times with
// bit-identical position, normal and uv. It welds to (n + 1)^2 vertices.
json soupGridDoc(Bin& bin, int n);
// `d` with `bin` embedded as buffer 0 in a data URI, as .gltf text.
std::string embedded(json d, const Bin& bin);

}  // namespace vb::test::gltf
