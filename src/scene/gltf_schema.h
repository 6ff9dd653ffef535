// JSON types of the glTF 2.0 properties visbuf reads (the core schema's
// types, not its value ranges): a file whose property has the wrong type is
// malformed, and refused, rather than read with that property dropped.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace vb {

// The first property of `root` (a parsed .gltf or GLB JSON chunk) whose type
// differs from the schema, as "materials[0].normalTexture.scale must be a
// number (it is a string)"; nullopt when every known property is well typed.
std::optional<std::string> gltfTypeProblem(const nlohmann::json& root);

}  // namespace vb
