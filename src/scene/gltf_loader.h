// glTF 2.0 (.gltf with external or data-URI buffers and images, or .glb) into
// the scene model. Parsing is tinygltf's (Debian libtinygltf); everything the
// renderer relies on is checked here on the CPU first: GLB chunk layout, URIs
// that stay inside the file's folder, accessors inside their buffer views,
// buffer views inside their buffers, strides, index ranges, finite positions,
// acyclic node trees. Any problem throws vb::Error with one line naming the
// file; problems that only lose a feature become Scene::loadWarnings.
#pragma once

#include <string>

#include "scene/scene.h"

namespace vb {

// True for a name ending in .gltf or .glb (case-insensitive).
bool isGltfPath(const std::string& path);

// Loads the file's default scene (or scene 0, or every root node when the file
// lists no scenes). One vb::Mesh per used (mesh, primitive) pair, shared by
// every node that uses the mesh; one instance per (node, primitive) with the
// node's world transform. Camera: the first camera node, else one framing the
// bounds. Lights: KHR_lights_punctual point, spot and directional lights, else 8 point lights around the bounds.
// Ends with validateScene.
Scene loadGltf(const std::string& path);

}  // namespace vb
