// Two rooms joined by a narrow door (Veach's "ajar door" setting): the camera stands
// in room A, the only light hangs from the ceiling of room B, and every ray of light that
// reaches room A passes through an opening 8 cm wide. The light walk leaves almost all of its
// VPLs in room B, which the camera does not see; the built-in scene lets view-driven VPL
// placement (walk/vpl_placement.h) be seen and tested without a file.
//
// Layout, in metres, y up: the house spans x 0..2, y 0..1, z 0..1, closed on every side.
// Room A is x 0..0.975, room B x 1.025..2; the dividing wall (5 cm thick, so that no shadow-map
// bias can leak light through it) has a door from the floor to y 0.8 at z 0.6..0.68. The light
// (0.3 x 0.3 m, Le 40 W/(m^2 sr), facing down) is centred on room B's ceiling. The camera stands
// beside the door in room A (x 0.9, z 0.08), looking away from it toward room A's far corner:
// the door is out of the picture, so every lit pixel is lit through it.
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "irad/scene.h"
#include "scene/scene_building.h"

namespace irad {

Scene doorScene() {
    Scene scene;
    scene.source = "built-in door scene";
    scene.materials = {diffuseMaterial("wall", {0.75f, 0.73f, 0.70f}),
                       diffuseMaterial("floor", {0.55f, 0.45f, 0.35f}),
                       diffuseMaterial("divider", {0.70f, 0.72f, 0.75f}),
                       diffuseMaterial("light", {0.78f, 0.78f, 0.78f})};
    scene.materials[3].emissive = {40.0f, 36.0f, 30.0f};
    enum { Wall, Floor, Divider, LightMat };
    constexpr int X = 0, Y = 1, Z = 2;
    const float x0 = 0.975f, x1 = 1.025f;          // the dividing wall's faces
    const float d0 = 0.6f, d1 = 0.68f, dTop = 0.8f;  // the door: z d0..d1, y 0..dTop

    Primitive walls, floor, divider, light;
    walls.material = Wall;
    floor.material = Floor;
    divider.material = Divider;
    light.material = LightMat;
    // The closed shell, every face looking inward. Planes are given as (axis, at, lo, hi) with
    // lo/hi in the order of the two remaining axes (x < y < z).
    addRect(floor, Y, 0.0f, {0, 0}, {2, 1}, +1);
    addRect(walls, Y, 1.0f, {0, 0}, {2, 1}, -1);
    addRect(walls, X, 0.0f, {0, 0}, {1, 1}, +1);
    addRect(walls, X, 2.0f, {0, 0}, {1, 1}, -1);
    addRect(walls, Z, 0.0f, {0, 0}, {2, 1}, +1);
    addRect(walls, Z, 1.0f, {0, 0}, {2, 1}, -1);
    // The dividing wall, both sides, around the door (y, z spans).
    for (auto [at, facing] : {std::pair{x0, -1.0f}, std::pair{x1, +1.0f}}) {
        addRect(divider, X, at, {0, 0}, {1, d0}, facing);
        addRect(divider, X, at, {0, d1}, {1, 1}, facing);
        addRect(divider, X, at, {dTop, d0}, {1, d1}, facing);
    }
    // The door's jambs and lintel, facing into the opening (x, y and x, z spans).
    addRect(divider, Z, d0, {x0, 0}, {x1, dTop}, +1);
    addRect(divider, Z, d1, {x0, 0}, {x1, dTop}, -1);
    addRect(divider, Y, dTop, {x0, d0}, {x1, d1}, -1);
    // The light, 1 mm below room B's ceiling so the two never share a depth.
    addRect(light, Y, 0.999f, {1.35f, 0.35f}, {1.65f, 0.65f}, -1);

    Mesh mesh;
    mesh.name = "door";
    mesh.primitives = {walls, floor, divider, light};
    scene.meshes.push_back(mesh);
    scene.instances.push_back(Instance{0, Mat4{}, "door"});

    // From beside the door, looking away from it across room A: the door itself is out of the
    // picture, and all the camera sees is lit through it.
    Camera camera;
    camera.name = "door camera";
    camera.yfov = glm::radians(60.0f);
    glm::mat4 toWorld = glm::inverse(glm::lookAt(glm::vec3(0.9f, 0.55f, 0.08f), glm::vec3(0.15f, 0.35f, 0.75f),
                                                 glm::vec3(0, 1, 0)));
    std::copy(glm::value_ptr(toWorld), glm::value_ptr(toWorld) + 16, camera.cameraToWorld.m.begin());
    scene.cameras.push_back(camera);
    // Camera 1 looks at the dividing wall from room A, the door in the picture: the wall's edges,
    // the light fanning through the opening onto room A's floor, the contact lines at its foot.
    Camera wall;
    wall.name = "door wall camera";
    wall.yfov = glm::radians(60.0f);
    toWorld = glm::inverse(glm::lookAt(glm::vec3(0.1f, 0.6f, 0.5f), glm::vec3(0.975f, 0.4f, 0.55f), glm::vec3(0, 1, 0)));
    std::copy(glm::value_ptr(toWorld), glm::value_ptr(toWorld) + 16, wall.cameraToWorld.m.begin());
    scene.cameras.push_back(wall);
    return scene;
}

}  // namespace irad
