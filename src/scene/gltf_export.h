// Writes a scene as glTF 2.0 (the Khronos specification, with
// KHR_lights_punctual, KHR_texture_transform and
// KHR_materials_emissive_strength), so that other renderers draw the scene
// visbuf draws: meshes per (mesh, material) pair used, a node per instance,
// metallic-roughness materials with their maps and samplers (PNG images),
// lights and the camera. Loading the file back gives the same picture
// (tests/gpu/test_gltf_export.cpp).
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace vb {

// `path` ends in .gltf (JSON, its buffer in <stem>.bin beside it) or .glb
// (one binary file). Returns one line per kind of loss: what glTF cannot say
// (the paper scenes' procedural surface shaders, written as their base
// color; foliage sway, written at rest). Throws vb::Error naming the path.
std::vector<std::string> exportGltf(const Scene& scene, const std::string& path);

}  // namespace vb
