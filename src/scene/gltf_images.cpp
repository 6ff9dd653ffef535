// The glTF loader's images (PNG and JPEG through stb_image, WebP through
// libwebp, always to RGBA8: an undecodable image costs its textures, not
// the file) and the textures and samplers made from them.
#include "scene/gltf_loader_impl.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <stb_image.h>
#include <webp/decode.h>

namespace vb::gltf {

// Decoded images larger than this are refused (a hostile header must not
// allocate gigabytes): 16384^2 texels, as Vulkan's largest common 2D image.
constexpr uint64_t kMaxImageTexels = uint64_t(16384) * 16384;

bool GltfLoader::loadImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                           const unsigned char* bytes, int size, void* user) {
    auto* self = static_cast<GltfLoader*>(user);
    // EXT_texture_webp: libwebp; PNG and JPEG: stb_image.
    bool webp = bytes && size >= 12 && std::memcmp(bytes, "RIFF", 4) == 0 && std::memcmp(bytes + 8, "WEBP", 4) == 0;
    if (webp) {
        int w = 0, h = 0;
        uint8_t* data = nullptr;
        if (WebPGetInfo(bytes, size_t(size), &w, &h) && w > 0 && h > 0 && uint64_t(w) * uint64_t(h) <= kMaxImageTexels)
            data = WebPDecodeRGBA(bytes, size_t(size), &w, &h);
        if (!data) {
            self->warn(fmt::format("image {} '{}' could not be decoded (invalid or oversized WebP); its textures are dropped",
                                   index, image->name));
            return true;
        }
        image->width = w, image->height = h, image->component = 4, image->bits = 8;
        image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
        image->image.assign(data, data + size_t(w) * size_t(h) * 4);
        WebPFree(data);
        return true;
    }
    int w = 0, h = 0, comp = 0;
    unsigned char* data = (bytes && size > 0) ? stbi_load_from_memory(bytes, size, &w, &h, &comp, 4) : nullptr;
    if (!data || w < 1 || h < 1) {
        const char* why = stbi_failure_reason();
        if (data) stbi_image_free(data);
        self->warn(fmt::format("image {} '{}' could not be decoded ({}); its textures are dropped", index,
                               image->name, why ? why : "no data"));
        return true;  // the file still loads, without this image
    }
    image->width = w;
    image->height = h;
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image.assign(data, data + size_t(w) * size_t(h) * 4);
    stbi_image_free(data);
    return true;
}

// `srgb`: color data (base color, emissive); false for the linear maps.
int32_t GltfLoader::textureFor(int textureIndex, const std::string& who, bool srgb) {
    if (textureIndex < 0 || size_t(textureIndex) >= model_.textures.size())
        fail(fmt::format("{} refers to texture {}, which does not exist", who, textureIndex));
    tinygltf::Texture t = model_.textures[size_t(textureIndex)];
    // EXT_texture_webp names its WebP image in the extension (source may be a fallback or absent).
    if (auto e = t.extensions.find("EXT_texture_webp"); e != t.extensions.end() && e->second.Has("source") &&
                                                         e->second.Get("source").IsInt())
        t.source = e->second.Get("source").GetNumberAsInt();
    if (t.sampler >= int(model_.samplers.size()))
        fail(fmt::format("texture {} refers to sampler {}, which does not exist", textureIndex, t.sampler));
    if (t.source < 0) {
        warn(fmt::format("texture {} has no PNG, JPEG or WebP source (KHR_texture_basisu and other image "
                         "extensions are not supported); dropped",
                         textureIndex));
        return -1;
    }
    if (size_t(t.source) >= model_.images.size())
        fail(fmt::format("texture {} refers to image {}, which does not exist", textureIndex, t.source));
    auto cached = textureCache_.find({t.source, t.sampler, srgb});
    if (cached != textureCache_.end()) return cached->second;
    const tinygltf::Image& img = model_.images[size_t(t.source)];
    int32_t result = -1;
    if (img.image.empty() || img.width < 1 || img.height < 1 ||
        img.image.size() != size_t(img.width) * size_t(img.height) * 4) {
        warn(fmt::format("image {} '{}' has no decoded pixels (missing or undecodable file {}); materials using it "
                         "keep their base color",
                         t.source, img.name, img.uri.empty() ? "data" : "'" + img.uri + "'"));
    } else {
        Texture tex;
        tex.name = img.name.empty() ? (img.uri.empty() ? fmt::format("image{}", t.source) : img.uri) : img.name;
        tex.width = uint32_t(img.width);
        tex.height = uint32_t(img.height);
        tex.mips.push_back(img.image);
        tex.srgb = srgb;
        generateMips(tex);
        if (t.sampler >= 0) applySampler(model_.samplers[size_t(t.sampler)], tex);
        scene_.textures.push_back(std::move(tex));
        result = int32_t(scene_.textures.size() - 1);
    }
    textureCache_[{t.source, t.sampler, srgb}] = result;
    return result;
}

// glTF sampler enums (OpenGL values) onto the texture's sampler state.
void GltfLoader::applySampler(const tinygltf::Sampler& s, Texture& tex) {
    auto wrap = [](int mode) {
        if (mode == 33071) return Texture::Wrap::ClampToEdge;
        if (mode == 33648) return Texture::Wrap::MirroredRepeat;
        return Texture::Wrap::Repeat;  // 10497 and unset
    };
    tex.wrapU = wrap(s.wrapS);
    tex.wrapV = wrap(s.wrapT);
    tex.magNearest = s.magFilter == 9728;
    switch (s.minFilter) {
        case 9728: tex.minNearest = true, tex.useMips = false; break;          // NEAREST
        case 9729: tex.useMips = false; break;                                 // LINEAR
        case 9984: tex.minNearest = true, tex.mipNearest = true; break;        // NEAREST_MIPMAP_NEAREST
        case 9985: tex.mipNearest = true; break;                               // LINEAR_MIPMAP_NEAREST
        case 9986: tex.minNearest = true; break;                               // NEAREST_MIPMAP_LINEAR
        default: break;                                                        // LINEAR_MIPMAP_LINEAR, unset
    }
}

}  // namespace vb::gltf
