// Camera JSON files and OBJ export.
//   camera: {"position":[x,y,z], "target":[x,y,z], "up":[x,y,z],
//            "fov_y_degrees":f, "near":n, "far":f}
#pragma once

#include <string>

#include "scene/scene.h"

namespace vb {

Camera readCameraFile(const std::string& path);  // throws vb::Error naming file and problem
void writeCameraFile(const std::string& path, const Camera& camera);

// World-space geometry at `time`: one object per instance named by its
// instance ID ("o instance_<id>"), faces in the mesh's triangle order (face i
// of an object is triangle ID i of that instance), usemtl with material names.
// Also writes the scene's default camera beside it: FILE.obj gives
// FILE.camera.json (the .obj extension replaced). Throws vb::Error naming the
// path that cannot be written.
void exportObj(const Scene& scene, float time, const std::string& objPath);

}  // namespace vb
