// The camera of conventions.md §1: the K-th glTF camera (node transform, yfov, aspect from the image),
// or, with none, the bounding box framed along -Z with a 45 degree vertical field of view.
// Orthographic cameras (glTF's xmag, ymag) see along the camera's -Z from every point of the
// view rectangle; the image's aspect sets its width, as it does a perspective camera's.
#pragma once

#include <glm/glm.hpp>

#include "irad/renderer.h"
#include "scene/scene_geometry.h"

namespace irad {

struct CameraSetup {
    glm::mat4 worldToView{1.0f};
    glm::vec3 position{0};
    float yfov = 0.785398f;
    float nearPlane = 1e-3f;
    // Orthographic: half the view's height in scene units, and the far end of the depth range,
    // which covers the scene's bounding sphere (an orthographic depth range must be finite).
    bool orthographic = false;
    float ymag = 0;
    float farPlane = 0;
    std::string description;
};

Result<CameraSetup> cameraFor(const SceneGeometry& geometry, int cameraIndex);

// Vulkan (y down) reversed-Z projection, shifted by a sub-pixel jitter in pixels (-0.5 .. 0.5)
// so that the pass samples that point of each pixel's area: infinite perspective, or
// orthographic from the near plane to the far plane.
glm::mat4 jitteredClipFromWorld(const CameraSetup& camera, uint32_t width, uint32_t height, glm::vec2 jitter);

// Where the shaders take the viewer to be: they form the view vector as viewer - x. An
// orthographic camera's viewer is at infinity along its +Z; a point 10^6 scene radii back stands
// in for it (the view vectors then differ by at most 1e-6 rad).
glm::vec3 viewerPosition(const CameraSetup& camera, float sceneRadius);

// A pixel's footprint per unit of distance from viewerPosition(), for the resolve's filter: its
// angular size for a perspective camera; for an orthographic one, whose footprint is the same
// everywhere, that footprint over the viewer's distance.
float pixelFootprintPerDistance(const CameraSetup& camera, uint32_t height, float sceneRadius);

// The way from a world point back to the camera along the primary ray that sees it: the unit
// direction toward the camera and the distance to its origin. False when the point is outside
// the view (behind the camera or outside the image).
bool pathToCamera(const CameraSetup& camera, glm::vec3 point, float aspect, glm::vec3& direction, float& distance);
// How far a point is from where the camera's ray toward it starts: from the camera's position,
// or from its plane for an orthographic camera.
float distanceToCamera(const CameraSetup& camera, glm::vec3 point);

}  // namespace irad
