// The glTF loader's accessors (every one checked against its buffer view
// before it is read) and KHR_draco_mesh_compression (Debian libdraco).
#include "scene/gltf_loader_impl.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <draco/compression/decode.h>

namespace vb::gltf {

constexpr uint64_t kMaxDatalessElements = uint64_t(1) << 24;  // all-zero / sparse-only accessors

int componentBytes(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;  // double (not glTF 2.0) and garbage
    }
}

const char* typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "unknown";
    }
}

// One component as a double, with the glTF normalization rules (signed
// values clamp at -1 so both -128 and -127 map to -1).
double readComponent(const uint8_t* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t v;
            std::memcpy(&v, p, 1);
            return normalized ? std::max(v / 127.0, -1.0) : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : double(p[0]);
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(v / 32767.0, -1.0) : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0 : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_INT: {
            int32_t v;
            std::memcpy(&v, p, 4);
            return normalized ? std::max(v / 2147483647.0, -1.0) : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return normalized ? v / 4294967295.0 : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v;
            std::memcpy(&v, p, 4);
            return double(v);
        }
        default: return 0.0;
    }
}

// Start of `bytes` bytes at `offset` in buffer view `view`, checked.
const uint8_t* GltfLoader::viewRange(int view, uint64_t offset, uint64_t bytes, const std::string& who) const {
    if (view < 0 || size_t(view) >= model_.bufferViews.size())
        fail(fmt::format("{} refers to buffer view {}, which does not exist", who, view));
    const tinygltf::BufferView& bv = model_.bufferViews[size_t(view)];
    if (bv.buffer < 0 || size_t(bv.buffer) >= model_.buffers.size())
        fail(fmt::format("buffer view {} refers to buffer {}, which does not exist", view, bv.buffer));
    const tinygltf::Buffer& buf = model_.buffers[size_t(bv.buffer)];
    uint64_t have = buf.data.size();
    if (bv.byteOffset > have || bv.byteLength > have - bv.byteOffset)
        fail(fmt::format("buffer view {} reads past its buffer {} (bytes {}..{}, the buffer has {})", view,
                         bv.buffer, bv.byteOffset, uint64_t(bv.byteOffset) + bv.byteLength, have));
    if (offset > bv.byteLength || bytes > bv.byteLength - offset)
        fail(fmt::format("{} reads past its buffer view {} (needs {} bytes from offset {}, the view has {})", who,
                         view, bytes, offset, bv.byteLength));
    return buf.data.data() + bv.byteOffset + offset;
}

const tinygltf::Accessor& GltfLoader::accessor(int index, const std::string& role) const {
    if (index < 0 || size_t(index) >= model_.accessors.size())
        fail(fmt::format("{} refers to accessor {}, which does not exist (the file has {})", role, index,
                         model_.accessors.size()));
    return model_.accessors[size_t(index)];
}

// Every element of an accessor (sparse substitution applied) as doubles.
Decoded GltfLoader::readAccessor(int index) const {
    const tinygltf::Accessor& a = model_.accessors[size_t(index)];
    std::string who = fmt::format("accessor {}", index);
    int cbytes = componentBytes(a.componentType);
    if (cbytes == 0) fail(fmt::format("{} has unsupported component type {}", who, a.componentType));
    int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (comps <= 0 || comps > 4) fail(fmt::format("{} has type {}; expected SCALAR or VEC2..VEC4", who, typeName(a.type)));
    if (uint64_t(a.count) > kMaxVertices)
        fail(fmt::format("{} count {} exceeds the 32-bit limit of {} elements", who, uint64_t(a.count), kMaxVertices));
    uint64_t count = a.count, elem = uint64_t(cbytes) * uint64_t(comps);
    // Check the whole range before allocating anything for it.
    const uint8_t* base = nullptr;
    uint64_t stride = elem;
    if (a.bufferView >= 0 && count > 0) {
        if (size_t(a.bufferView) >= model_.bufferViews.size())
            fail(fmt::format("{} refers to buffer view {}, which does not exist", who, a.bufferView));
        const tinygltf::BufferView& bv = model_.bufferViews[size_t(a.bufferView)];
        stride = bv.byteStride ? uint64_t(bv.byteStride) : elem;
        if (stride < elem)
            fail(fmt::format("{}: byte stride {} of buffer view {} is smaller than its {}-byte element", who, stride,
                             a.bufferView, elem));
        // 64-bit: count <= 2^32 and stride <= 252, so this cannot wrap.
        uint64_t span = (count - 1) * stride + elem;
        base = viewRange(a.bufferView, a.byteOffset, span, who);
    } else if (count > kMaxDatalessElements) {
        fail(fmt::format("{} count {} is too large for an accessor without a buffer view", who, count));
    }
    Decoded d;
    d.comps = comps;
    d.count = count;
    d.values.assign(count * uint64_t(comps), 0.0);
    if (base) {
        for (uint64_t i = 0; i < count; ++i)
            for (int c = 0; c < comps; ++c)
                d.values[i * comps + c] = readComponent(base + i * stride + uint64_t(c) * cbytes, a.componentType,
                                                        a.normalized);
    }
    if (a.sparse.isSparse) {
        int64_t n = a.sparse.count;
        if (n < 1 || uint64_t(n) > count)
            fail(fmt::format("{}: sparse count {} is outside 1..{}", who, n, count));
        int icType = a.sparse.indices.componentType;
        int ibytes = componentBytes(icType);
        if (icType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && icType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            icType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            fail(fmt::format("{}: sparse indices have component type {}; expected an unsigned integer type", who,
                             icType));
        if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
            fail(fmt::format("{}: sparse byteOffset is negative", who));
        const uint8_t* idx = viewRange(a.sparse.indices.bufferView, uint64_t(a.sparse.indices.byteOffset),
                                       uint64_t(n) * ibytes, who + " sparse indices");
        const uint8_t* val = viewRange(a.sparse.values.bufferView, uint64_t(a.sparse.values.byteOffset),
                                       uint64_t(n) * elem, who + " sparse values");
        for (int64_t s = 0; s < n; ++s) {
            uint64_t target = uint64_t(readComponent(idx + s * ibytes, icType, false));
            if (target >= count)
                fail(fmt::format("{}: sparse index {} is >= the accessor count {}", who, target, count));
            for (int c = 0; c < comps; ++c)
                d.values[target * comps + c] = readComponent(val + s * elem + uint64_t(c) * cbytes, a.componentType,
                                                             a.normalized);
        }
    }
    return d;
}

Decoded GltfLoader::readAttribute(const tinygltf::Primitive& prim, const char* name, int type, const std::string& who,
                                  uint64_t expectCount, bool& present) const {
    present = false;
    auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) return {};
    std::string role = fmt::format("{} attribute {}", who, name);
    const tinygltf::Accessor& a = accessor(it->second, role);
    if (a.type != type)
        fail(fmt::format("{} (accessor {}) has type {}; expected {}", role, it->second, typeName(a.type),
                         typeName(type)));
    Decoded d = readAccessor(it->second);
    if (expectCount != UINT64_MAX && d.count != expectCount)
        fail(fmt::format("{} has {} elements but POSITION has {}", role, d.count, expectCount));
    present = true;
    return d;
}

std::optional<GltfLoader::DracoPrimitive> GltfLoader::decodeDraco(const tinygltf::Primitive& prim, const std::string& who) const {
    auto ext = prim.extensions.find("KHR_draco_mesh_compression");
    if (ext == prim.extensions.end()) return std::nullopt;
    const tinygltf::Value& e = ext->second;
    std::string role = who + " KHR_draco_mesh_compression";
    if (!e.IsObject() || !e.Has("bufferView") || !e.Get("bufferView").IsInt() || !e.Has("attributes") ||
        !e.Get("attributes").IsObject())
        fail(role + " needs a bufferView and an attributes object");
    int view = e.Get("bufferView").GetNumberAsInt();
    if (view < 0 || size_t(view) >= model_.bufferViews.size())
        fail(fmt::format("{} refers to buffer view {}, which does not exist", role, view));
    uint64_t length = model_.bufferViews[size_t(view)].byteLength;
    const uint8_t* bytes = viewRange(view, 0, length, role);
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(bytes), size_t(length));
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) fail(fmt::format("{}: Draco could not decode it ({})", role, decoded.status().error_msg_string()));
    std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
    if (!mesh) fail(role + ": Draco decoded no mesh");
    DracoPrimitive out;
    const uint32_t points = mesh->num_points();
    const tinygltf::Value& attrs = e.Get("attributes");
    for (const std::string& name : attrs.Keys()) {
        if (!attrs.Get(name).IsInt()) fail(fmt::format("{}: attribute {} needs an integer id", role, name));
        int id = attrs.Get(name).GetNumberAsInt();
        const draco::PointAttribute* att = id >= 0 ? mesh->GetAttributeByUniqueId(uint32_t(id)) : nullptr;
        if (!att) fail(fmt::format("{}: attribute {} (id {}) is not in the compressed data", role, name, id));
        Decoded d;
        d.comps = att->num_components();
        if (d.comps < 1 || d.comps > 4) fail(fmt::format("{}: attribute {} has {} components", role, name, d.comps));
        d.count = points;
        d.values.resize(size_t(points) * size_t(d.comps));
        float value[4];
        for (uint32_t i = 0; i < points; ++i) {
            if (!att->ConvertValue<float>(att->mapped_index(draco::PointIndex(i)), int8_t(d.comps), value))
                fail(fmt::format("{}: attribute {} could not be read as numbers", role, name));
            for (int c = 0; c < d.comps; ++c) d.values[size_t(i) * size_t(d.comps) + size_t(c)] = value[c];
        }
        out.attributes[name] = std::move(d);
    }
    out.indices.reserve(size_t(mesh->num_faces()) * 3);
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
        for (int k = 0; k < 3; ++k) {
            uint32_t index = mesh->face(f)[k].value();
            if (index >= points) fail(fmt::format("{}: face {} has index {} past its {} points", role, f.value(), index, points));
            out.indices.push_back(index);
        }
    return out;
}

}  // namespace vb::gltf
