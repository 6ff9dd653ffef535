// Fly and orbit camera for the viewer, on the scene's Camera (position,
// target, up), so a saved camera is exactly what `render --camera` reads.
//   fly:   W/S forward/back, A/D left/right, Q/E down/up (along the camera's
//          up vector), mouse look while the right button is held, scroll
//          changes the speed.
//   orbit: right-drag turns around the target, scroll moves closer/further,
//          W/A/S/D/Q/E move the target.
#pragma once

#include "scene/scene.h"

namespace vb::view {

enum class CameraMode { Fly, Orbit };

struct CameraInput {
    bool forward = false, back = false, left = false, right = false, down = false, up = false;
    bool look = false;          // right mouse button held
    double lookDx = 0, lookDy = 0;  // cursor motion in pixels since the last update
    double scroll = 0;          // wheel steps since the last update
};

class CameraController {
public:
    explicit CameraController(const Camera& start);

    void update(const CameraInput& input, double dt);
    void setMode(CameraMode mode) { mode_ = mode; }
    CameraMode mode() const { return mode_; }
    const Camera& camera() const { return camera_; }
    void setCamera(const Camera& c);
    float speed() const { return speed_; }  // fly speed, scene units per second

private:
    glm::vec3 forward() const;  // unit view direction from yaw and pitch
    Camera camera_;
    CameraMode mode_ = CameraMode::Fly;
    glm::vec3 worldUp_{0, 1, 0};
    glm::vec3 basis0_{0, 0, -1};  // horizontal direction of yaw 0 (the start camera's)
    float yaw_ = 0, pitch_ = 0;   // radians; yaw about worldUp_
    float distance_ = 1;         // position to target
    float speed_ = 1;
};

const char* cameraModeName(CameraMode mode);

}  // namespace vb::view
