// Primary rays through the rasteriser's camera (scene/camera_setup.h): the same view, the
// same vertical field of view (or orthographic ymag) and aspect = width / height, image row 0 at
// the top, so a reference pixel covers exactly the area of the renderer's pixel.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

#include "scene/camera_setup.h"

namespace irad {

struct CameraRay {
    glm::vec3 origin;
    glm::vec3 direction;  // unit
};

class CameraRays {
public:
    CameraRays(const CameraSetup& camera, uint32_t width, uint32_t height);

    // The ray through the image point (x, y) in pixels: (0, 0) is the top-left corner of the
    // image, (width, height) the bottom-right one. A perspective camera's rays all start at its
    // position; an orthographic camera's start on its plane and share its -Z.
    CameraRay through(double x, double y) const;

private:
    glm::vec3 origin_;
    glm::mat3 viewToWorld_;
    double tanHalfFov_, aspect_;
    bool orthographic_;
    double ymag_;
    uint32_t width_, height_;
};

}  // namespace irad
