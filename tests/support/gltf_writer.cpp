#include "gltf_writer.h"

#include <cmath>
#include <initializer_list>
#include <utility>

#include <stb_image_write.h>

namespace vb::test::gltf {

namespace {
// stb's write callback: appends to a std::vector<uint8_t>.
void appendBytes(void* ctx, void* data, int size) {
    auto* v = static_cast<std::vector<uint8_t>*>(ctx);
    v->insert(v->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
}
}  // namespace

std::string base64(const std::vector<uint8_t>& data) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < data.size(); i += 3) {
        uint32_t v = uint32_t(data[i]) << 16;
        if (i + 1 < data.size()) v |= uint32_t(data[i + 1]) << 8;
        if (i + 2 < data.size()) v |= data[i + 2];
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += i + 1 < data.size() ? table[(v >> 6) & 63] : '=';
        out += i + 2 < data.size() ? table[v & 63] : '=';
    }
    return out;
}

json doc() { return {{"asset", {{"version", "2.0"}}}}; }

int addView(json& d, size_t offset, size_t length, size_t stride) {
    json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
    if (stride) v["byteStride"] = stride;
    d["bufferViews"].push_back(v);
    return int(d["bufferViews"].size() - 1);
}

int addAccessor(json& d, int view, int componentType, uint64_t count, const char* type, size_t byteOffset,
                bool normalized) {
    json a = {{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}};
    if (byteOffset) a["byteOffset"] = byteOffset;
    if (normalized) a["normalized"] = true;
    d["accessors"].push_back(a);
    return int(d["accessors"].size() - 1);
}

void addSingleMesh(json& d, json primitive) {
    d["meshes"] = json::array({{{"name", "m"}, {"primitives", json::array({primitive})}}});
    d["nodes"] = json::array({{{"mesh", 0}}});
    d["scenes"] = json::array({{{"nodes", {0}}}});
    d["scene"] = 0;
}

json triangleDoc(Bin& bin) {
    json d = doc();
    size_t off = bin.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
    int pos = addAccessor(d, addView(d, off, 36), kFloat, 3, "VEC3");
    addSingleMesh(d, {{"attributes", {{"POSITION", pos}}}});
    return d;
}

json quadDoc(Bin& bin, float half, bool mirrored) {
    json d = doc();
    float u0 = mirrored ? 1.0f : 0.0f, u1 = 1.0f - u0;
    size_t pos = bin.add(std::vector<float>{-half, -half, 0, half, -half, 0, half, half, 0, -half, half, 0});
    size_t nrm = bin.add(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
    size_t uv = bin.add(std::vector<float>{u0, 1, u1, 1, u1, 0, u0, 0});
    size_t idx = bin.add(std::vector<uint32_t>{0, 1, 2, 0, 2, 3});
    json prim = {{"attributes",
                  {{"POSITION", addAccessor(d, addView(d, pos, 48), kFloat, 4, "VEC3")},
                   {"NORMAL", addAccessor(d, addView(d, nrm, 48), kFloat, 4, "VEC3")},
                   {"TEXCOORD_0", addAccessor(d, addView(d, uv, 32), kFloat, 4, "VEC2")}}},
                 {"indices", addAccessor(d, addView(d, idx, 24), kUInt, 6, "SCALAR")},
                 {"material", 0}};
    d["accessors"][0]["min"] = {-half, -half, 0};
    d["accessors"][0]["max"] = {half, half, 0};
    addSingleMesh(d, prim);
    return d;
}

std::vector<uint8_t> glbBytes(const json& d, const std::vector<uint8_t>& bin) {
    std::string text = d.dump();
    while (text.size() % 4) text += ' ';
    std::vector<uint8_t> binPadded = bin;
    while (binPadded.size() % 4) binPadded.push_back(0);
    std::vector<uint8_t> out;
    out.reserve(64 + text.size() + binPadded.size());
    auto put32 = [&](uint32_t v) {
        for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
    };
    uint32_t total = 12 + 8 + uint32_t(text.size()) + (bin.empty() ? 0 : 8 + uint32_t(binPadded.size()));
    for (char c : std::string("glTF")) out.push_back(uint8_t(c));
    put32(2);
    put32(total);
    put32(uint32_t(text.size()));
    put32(0x4E4F534A);
    out.insert(out.end(), text.begin(), text.end());
    if (!bin.empty()) {
        put32(uint32_t(binPadded.size()));
        put32(0x004E4942);
        out.insert(out.end(), binPadded.begin(), binPadded.end());
    }
    return out;
}

std::vector<uint8_t> pngBytes(int w, int h, const std::vector<uint8_t>& rgba) {
    std::vector<uint8_t> out;
    stbi_write_png_to_func(
        appendBytes,
        &out, w, h, 4, rgba.data(), w * 4);
    return out;
}

std::vector<uint8_t> jpegBytes(int w, int h, const std::vector<uint8_t>& rgba) {
    std::vector<uint8_t> out;
    stbi_write_jpg_to_func(
        appendBytes,
        &out, w, h, 4, rgba.data(), 95);
    return out;
}

json soupGridDoc(Bin& bin, int n) {
    std::vector<float> pos, nrm, uv;
    auto corner = [&](int i, int j) {
        float x = -1.0f + 2.0f * float(i) / float(n), y = -1.0f + 2.0f * float(j) / float(n);
        float z = 0.15f * std::sin(3.0f * x) * std::cos(2.0f * y);
        float dzdx = 0.45f * std::cos(3.0f * x) * std::cos(2.0f * y), dzdy = -0.3f * std::sin(3.0f * x) * std::sin(2.0f * y);
        float len = std::sqrt(dzdx * dzdx + dzdy * dzdy + 1.0f);
        pos.insert(pos.end(), {x, y, z});
        nrm.insert(nrm.end(), {-dzdx / len, -dzdy / len, 1.0f / len});
        uv.insert(uv.end(), {float(i) / float(n) * 2.0f, float(n - j) / float(n) * 2.0f});
    };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            for (auto [ci, cj] : std::initializer_list<std::pair<int, int>>{
                     {i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j}, {i + 1, j + 1}, {i, j + 1}})
                corner(ci, cj);
    json d = doc();
    uint64_t count = pos.size() / 3;
    int pa = addAccessor(d, addView(d, bin.add(pos), pos.size() * 4), kFloat, count, "VEC3");
    d["accessors"][pa]["min"] = {-1, -1, -0.15};
    d["accessors"][pa]["max"] = {1, 1, 0.15};
    int na = addAccessor(d, addView(d, bin.add(nrm), nrm.size() * 4), kFloat, count, "VEC3");
    int ta = addAccessor(d, addView(d, bin.add(uv), uv.size() * 4), kFloat, count, "VEC2");
    std::vector<uint8_t> rgba(16 * 16 * 4);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            bool on = ((x / 2) + (y / 2)) % 2;
            uint8_t* p = &rgba[size_t(y * 16 + x) * 4];
            p[0] = on ? 230 : 40, p[1] = on ? 200 : 90, p[2] = uint8_t(x * 16), p[3] = 255;
        }
    d["images"] = json::array({{{"uri", "data:image/png;base64," + base64(pngBytes(16, 16, rgba))}}});
    d["textures"] = json::array({{{"source", 0}}});
    d["materials"] = json::array({{{"name", "checker"}, {"doubleSided", true},
                                   {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0}}}}});
    addSingleMesh(d, {{"attributes", {{"POSITION", pa}, {"NORMAL", na}, {"TEXCOORD_0", ta}}}, {"material", 0}});
    return d;
}

std::string embedded(json d, const Bin& bin) {
    d["buffers"] = json::array({{{"byteLength", bin.bytes.size()},
                                 {"uri", "data:application/octet-stream;base64," + base64(bin.bytes)}}});
    return d.dump();
}

}  // namespace vb::test::gltf
