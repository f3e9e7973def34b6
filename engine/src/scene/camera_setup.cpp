#include "scene/camera_setup.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <sstream>

namespace irad {
namespace {

// An orthographic camera sees back to its near plane and as far as the bounding sphere reaches.
float orthographicFar(const SceneGeometry& geometry, const CameraSetup& c) {
    const float centreDepth = -(c.worldToView * glm::vec4(geometry.center(), 1.0f)).z;
    return std::max(2.0f * c.nearPlane, 1.01f * (centreDepth + geometry.radius()));
}

std::string number(double v) {
    std::ostringstream s;
    s.precision(4);
    s << v;
    return s.str();
}

// An orthographic view of xmag x ymag is shown with the image's aspect: say so when they differ.
std::string orthographicNote(const Camera& cam) {
    return ", orthographic, ymag " + number(cam.ymag) +
           (cam.xmag != cam.ymag ? " (xmag " + number(cam.xmag) + " not used: the image's aspect sets the width)"
                                 : std::string());
}

}  // namespace

Result<CameraSetup> cameraFor(const SceneGeometry& geometry, int cameraIndex) {
    const Scene& scene = geometry.scene();
    CameraSetup c;
    // Near is relative to the scene, so scaling the scene changes nothing.
    c.nearPlane = 1e-4f * geometry.radius();
    if (scene.cameras.empty()) {
        if (cameraIndex != 0)
            return Status::failure(ErrorCode::InvalidSettings, scene.source + ": camera " + std::to_string(cameraIndex) +
                                   " asked for, but the scene has no camera");
        c.yfov = glm::radians(45.0f);
        float distance = geometry.radius() / std::sin(0.5f * c.yfov);
        c.position = geometry.center() + glm::vec3(0, 0, distance);
        c.worldToView = glm::lookAt(c.position, geometry.center(), glm::vec3(0, 1, 0));
        c.description = "no camera in the scene: framing the bounding box along -Z, 45 degree field of view";
        return c;
    }
    if (cameraIndex < 0 || size_t(cameraIndex) >= scene.cameras.size())
        return Status::failure(ErrorCode::InvalidSettings, scene.source + ": camera " + std::to_string(cameraIndex) + " does not exist (the scene has " +
                               std::to_string(scene.cameras.size()) + ")");
    const Camera& cam = scene.cameras[cameraIndex];
    glm::mat4 toWorld = toGlm(cam.cameraToWorld);
    // Scale in the node transform must not distort the view: keep rotation and translation.
    glm::vec3 x = glm::normalize(glm::vec3(toWorld[0])), y = glm::vec3(toWorld[1]);
    y = glm::normalize(y - glm::dot(y, x) * x);
    glm::vec3 z = glm::cross(x, y);
    glm::mat4 rigid(glm::vec4(x, 0), glm::vec4(y, 0), glm::vec4(z, 0), toWorld[3]);
    c.worldToView = glm::inverse(rigid);
    c.position = glm::vec3(toWorld[3]);
    c.yfov = cam.yfov;
    c.description = "camera " + std::to_string(cameraIndex) + (cam.name.empty() ? "" : " '" + cam.name + "'");
    if (cam.projection == Projection::Orthographic) {
        c.orthographic = true;
        c.ymag = cam.ymag;
        c.farPlane = orthographicFar(geometry, c);
        c.description += orthographicNote(cam);
    }
    return c;
}

glm::mat4 jitteredClipFromWorld(const CameraSetup& camera, uint32_t width, uint32_t height, glm::vec2 jitter) {
    float aspect = float(width) / float(height);
    glm::mat4 p(0.0f);
    if (camera.orthographic) {
        p[0][0] = 1.0f / (camera.ymag * aspect);
        p[1][1] = -1.0f / camera.ymag;  // Vulkan's framebuffer y points down
        // depth = (far - d) / (far - near), d = -z the distance in front of the camera plane:
        // 1 at the near plane, 0 at the far one.
        const float range = camera.farPlane - camera.nearPlane;
        p[2][2] = 1.0f / range;
        p[3][2] = camera.farPlane / range;
        p[3][3] = 1.0f;
    } else {
        float f = 1.0f / std::tan(0.5f * camera.yfov);
        p[0][0] = f / aspect;
        p[1][1] = -f;  // Vulkan's framebuffer y points down
        p[2][3] = -1.0f;
        p[3][2] = camera.nearPlane;  // depth = near / -z: 1 at the near plane, 0 at infinity
    }
    glm::mat4 shift(1.0f);
    shift[3][0] = 2.0f * jitter.x / float(width);
    shift[3][1] = 2.0f * jitter.y / float(height);
    return shift * p * camera.worldToView;
}

// 10^6 scene radii: far enough that the direction to it is the same from anywhere in the scene
// to 1e-6 rad, near enough that float positions there still resolve 0.1 R (1e6 R * 2^-24).
constexpr float kOrthographicViewerDistance = 1e6f;

glm::vec3 viewerPosition(const CameraSetup& camera, float sceneRadius) {
    if (!camera.orthographic) return camera.position;
    const glm::vec3 back = glm::transpose(glm::mat3(camera.worldToView))[2];  // the camera's +Z in the world
    return camera.position + back * (kOrthographicViewerDistance * sceneRadius);
}

float pixelFootprintPerDistance(const CameraSetup& camera, uint32_t height, float sceneRadius) {
    if (!camera.orthographic) return 2.0f * std::tan(0.5f * camera.yfov) / float(height);
    return 2.0f * camera.ymag / float(height) / (kOrthographicViewerDistance * sceneRadius);
}

bool pathToCamera(const CameraSetup& camera, glm::vec3 point, float aspect, glm::vec3& direction, float& distance) {
    const glm::vec3 view = glm::vec3(camera.worldToView * glm::vec4(point, 1.0f));
    const float depth = -view.z;
    if (!(depth > 0)) return false;
    if (camera.orthographic) {
        if (std::abs(view.x) > camera.ymag * aspect || std::abs(view.y) > camera.ymag) return false;
        direction = glm::transpose(glm::mat3(camera.worldToView))[2];
        distance = depth;
        return true;
    }
    const float tanHalf = std::tan(0.5f * camera.yfov);
    if (std::abs(view.x) > depth * tanHalf * aspect || std::abs(view.y) > depth * tanHalf) return false;
    const glm::vec3 toCamera = camera.position - point;
    distance = glm::length(toCamera);
    if (!(distance > 0)) return false;
    direction = toCamera / distance;
    return true;
}

float distanceToCamera(const CameraSetup& camera, glm::vec3 point) {
    if (camera.orthographic) return -(camera.worldToView * glm::vec4(point, 1.0f)).z;
    return glm::length(camera.position - point);
}

}  // namespace irad
