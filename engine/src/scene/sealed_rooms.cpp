// Two sealed rooms built the way modelling tools export walls, to prove that no light crosses
// an occluder of zero (or almost zero) thickness: the only light is in room B, the camera looks
// from room A at the dividing wall, so every pixel must be exactly black.
//
// Layout, in metres, y up: the house spans x 0..2, y 0..1, z 0..1. The floor, the ceiling and
// the walls z = 0 and z = 1 are single quads spanning both rooms, so the divider meets each of
// them along a line through its interior (a T-junction). The divider, from z = 0 to z = 1:
//   - a zero-thickness, double-sided quad on x = 0.9 (z 0..0.4),
//   - a zero-thickness jog on z = 0.4 (x 0.9..1.1) that touches the quads beside it only
//     along their corner lines,
//   - a slab 1 mm thick, x 1.1..1.101 (z 0.4..1).
// Room A is x < 0.9 (x < 1.1 beyond the jog), room B the rest. The light (0.3 x 0.3 m,
// Le 20 W/(m^2 sr), facing down) hangs 1 mm below room B's ceiling.
//
// Camera 0 stands in room A looking at the divider and its junctions (the image must be black);
// camera 1 stands in room B looking at the other side of the same divider (lit, with contact
// shadows along every junction: the scene for measuring visibility error).
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "irad/scene.h"
#include "scene/scene_building.h"

namespace irad {
namespace {

Camera lookingAt(const char* name, glm::vec3 eye, glm::vec3 target) {
    Camera camera;
    camera.name = name;
    camera.yfov = glm::radians(70.0f);
    glm::mat4 toWorld = glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0)));
    std::copy(glm::value_ptr(toWorld), glm::value_ptr(toWorld) + 16, camera.cameraToWorld.m.begin());
    return camera;
}

}  // namespace

Scene sealedRooms() {
    Scene scene;
    scene.source = "built-in sealed rooms";
    scene.materials = {diffuseMaterial("wall", {0.75f, 0.73f, 0.70f}),
                       diffuseMaterial("floor", {0.55f, 0.45f, 0.35f}),
                       diffuseMaterial("divider", {0.70f, 0.72f, 0.75f}),
                       diffuseMaterial("light", {0.78f, 0.78f, 0.78f})};
    scene.materials[2].doubleSided = true;
    scene.materials[3].emissive = {20.0f, 18.0f, 15.0f};
    enum { Wall, Floor, Divider, LightMat };
    constexpr int X = 0, Y = 1, Z = 2;
    const float wallA = 0.9f, wallB = 1.1f, jog = 0.4f, slab = 0.001f;

    Primitive walls, floor, divider, light;
    walls.material = Wall;
    floor.material = Floor;
    divider.material = Divider;
    light.material = LightMat;
    // The shell, each face one quad across both rooms, looking inward.
    addRect(floor, Y, 0.0f, {0, 0}, {2, 1}, +1);
    addRect(walls, Y, 1.0f, {0, 0}, {2, 1}, -1);
    addRect(walls, X, 0.0f, {0, 0}, {1, 1}, +1);
    addRect(walls, X, 2.0f, {0, 0}, {1, 1}, -1);
    addRect(walls, Z, 0.0f, {0, 0}, {2, 1}, +1);
    addRect(walls, Z, 1.0f, {0, 0}, {2, 1}, -1);
    // The divider: two single quads (the material is double-sided) and a slab, closed by the
    // floor, the ceiling and the wall z = 1 it stands against.
    addRect(divider, X, wallA, {0, 0}, {1, jog}, -1);
    addRect(divider, Z, jog, {wallA, 0}, {wallB, 1}, +1);
    addRect(divider, X, wallB, {0, jog}, {1, 1}, -1);
    addRect(divider, X, wallB + slab, {0, jog}, {1, 1}, +1);
    addRect(divider, Z, jog, {wallB, 0}, {wallB + slab, 1}, -1);
    addRect(light, Y, 0.999f, {1.4f, 0.35f}, {1.7f, 0.65f}, -1);

    Mesh mesh;
    mesh.name = "sealed rooms";
    mesh.primitives = {walls, floor, divider, light};
    scene.meshes.push_back(mesh);
    scene.instances.push_back(Instance{0, Mat4{}, "sealed rooms"});
    scene.cameras.push_back(lookingAt("dark room, facing the divider", {0.15f, 0.6f, 0.5f}, {1.0f, 0.35f, 0.5f}));
    scene.cameras.push_back(lookingAt("lit room, facing the divider", {1.9f, 0.6f, 0.5f}, {1.0f, 0.35f, 0.5f}));
    return scene;
}

}  // namespace irad
