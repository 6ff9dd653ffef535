#include "gltf_writer.h"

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

std::string embedded(json d, const Bin& bin) {
    d["buffers"] = json::array({{{"byteLength", bin.bytes.size()},
                                 {"uri", "data:application/octet-stream;base64," + base64(bin.bytes)}}});
    return d.dump();
}

}  // namespace vb::test::gltf
