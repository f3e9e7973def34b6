#include "scene/camera_rays.h"

#include <cmath>

namespace irad {

CameraRays::CameraRays(const CameraSetup& camera, uint32_t width, uint32_t height)
    : origin_(camera.position),
      viewToWorld_(glm::inverse(glm::mat3(camera.worldToView))),
      tanHalfFov_(std::tan(0.5 * double(camera.yfov))),
      aspect_(double(width) / double(height)),
      orthographic_(camera.orthographic),
      ymag_(double(camera.ymag)),
      width_(width),
      height_(height) {}

CameraRay CameraRays::through(double x, double y) const {
    // Normalised device coordinates of jitteredClipFromWorld: x right, y down (Vulkan), so
    // the top row looks along +Y of the view; the view looks down -Z (glTF).
    double ndcX = 2.0 * x / double(width_) - 1.0;
    double ndcY = 2.0 * y / double(height_) - 1.0;
    if (orthographic_) {
        glm::vec3 onPlane(float(ndcX * ymag_ * aspect_), float(-ndcY * ymag_), 0.0f);
        return {origin_ + viewToWorld_ * onPlane, glm::normalize(viewToWorld_ * glm::vec3(0, 0, -1))};
    }
    glm::vec3 view(float(ndcX * tanHalfFov_ * aspect_), float(-ndcY * tanHalfFov_), -1.0f);
    return {origin_, glm::normalize(viewToWorld_ * view)};
}

}  // namespace irad
