#include "view/camera_controller.h"

#include <algorithm>
#include <cmath>

namespace vb::view {

namespace {
constexpr float kLookRadiansPerPixel = 0.004f;
constexpr float kMaxPitch = 1.55f;  // just under 90 degrees: lookAt needs forward != up

// An axis perpendicular to `up`, the direction of yaw 0.
glm::vec3 yawAxis(glm::vec3 up, glm::vec3 hint) {
    glm::vec3 h = hint - up * glm::dot(hint, up);
    if (glm::length(h) < 1e-4f) {
        h = std::abs(up.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
        h -= up * glm::dot(h, up);
    }
    return glm::normalize(h);
}
}  // namespace

const char* cameraModeName(CameraMode mode) { return mode == CameraMode::Fly ? "fly" : "orbit"; }

CameraController::CameraController(const Camera& start) {
    setCamera(start);
    speed_ = std::max(0.5f * distance_, 0.1f);
}

void CameraController::setCamera(const Camera& c) {
    camera_ = c;
    worldUp_ = glm::length(c.up) > 0 ? glm::normalize(c.up) : glm::vec3(0, 1, 0);
    glm::vec3 d = c.target - c.position;
    distance_ = std::max(glm::length(d), 1e-3f);
    glm::vec3 f = glm::length(d) > 0 ? d / glm::length(d) : glm::vec3(0, 0, -1);
    pitch_ = std::clamp(std::asin(std::clamp(glm::dot(f, worldUp_), -1.0f, 1.0f)), -kMaxPitch, kMaxPitch);
    yaw_ = 0;  // measured from the start's own horizontal direction
    basis0_ = yawAxis(worldUp_, f);
}

glm::vec3 CameraController::forward() const {
    glm::vec3 e1 = basis0_, e2 = glm::cross(worldUp_, e1);
    return std::cos(pitch_) * (std::cos(yaw_) * e1 + std::sin(yaw_) * e2) + std::sin(pitch_) * worldUp_;
}

void CameraController::update(const CameraInput& in, double dtSeconds) {
    const float dt = float(dtSeconds);
    const bool turn = in.look && (in.lookDx != 0 || in.lookDy != 0);
    const float fw = float(in.forward) - float(in.back), rt = float(in.right) - float(in.left),
                up = float(in.up) - float(in.down);
    const bool move = fw != 0 || rt != 0 || up != 0;
    if (!turn && !move && in.scroll == 0) return;  // untouched: the camera stays bit-exact

    if (turn) {
        yaw_ -= float(in.lookDx) * kLookRadiansPerPixel;
        pitch_ = std::clamp(pitch_ - float(in.lookDy) * kLookRadiansPerPixel, -kMaxPitch, kMaxPitch);
    }
    const glm::vec3 f = forward();
    const glm::vec3 r = glm::normalize(glm::cross(f, worldUp_));
    if (mode_ == CameraMode::Fly) {
        if (in.scroll != 0) speed_ = std::clamp(speed_ * std::pow(1.25f, float(in.scroll)), 1e-3f, 1e5f);
        glm::vec3 p = camera_.position + (f * fw + r * rt + worldUp_ * up) * speed_ * dt;
        camera_.position = p;
        camera_.target = p + f * distance_;
    } else {
        if (in.scroll != 0) distance_ = std::clamp(distance_ * std::pow(0.85f, float(in.scroll)), 1e-3f, 1e6f);
        // WASD moves the pivot in the horizontal plane, Q/E along up.
        glm::vec3 flat = glm::normalize(f - worldUp_ * glm::dot(f, worldUp_) + 1e-6f * r);
        glm::vec3 t = camera_.target + (flat * fw + r * rt + worldUp_ * up) * speed_ * dt;
        camera_.target = t;
        camera_.position = t - f * distance_;
    }
    camera_.up = worldUp_;
}

}  // namespace vb::view
