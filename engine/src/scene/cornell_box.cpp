// The Cornell box as measured by the Cornell Program of Computer Graphics
// (https://www.graphics.cornell.edu/online/box/data.html), converted from millimetres to
// metres. Reflectances and the light's radiance are the usual RGB fit of the measured spectra
// (as in Bitterli's renderer resources): white 0.725/0.71/0.68, red 0.63/0.065/0.05,
// green 0.14/0.45/0.091, light Le = (17, 12, 4).
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "irad/scene.h"
#include "scene/scene_building.h"

namespace irad {
namespace {

// Appends a quad to the primitive, wound counter-clockwise as seen from the side `facing`
// points to, so its front face is the one the box shows.
void addQuad(Primitive& prim, Quad q, glm::vec3 facing) {
    const float mm = 0.001f;
    glm::vec3 n = glm::cross(q[1] - q[0], q[2] - q[0]);
    if (glm::dot(n, facing) < 0) std::swap(q[1], q[3]);
    n = glm::normalize(glm::cross(q[1] - q[0], q[2] - q[0]));
    for (glm::vec3& p : q) p *= mm;
    appendQuad(prim, q, n);
}

// A block's faces point away from its centre.
void addBlock(Primitive& prim, const std::array<Quad, 5>& faces) {
    glm::vec3 centre(0);
    for (const Quad& q : faces)
        for (const glm::vec3& p : q) centre += p;
    centre /= 20.0f;
    for (const Quad& q : faces) addQuad(prim, q, (q[0] + q[1] + q[2] + q[3]) * 0.25f - centre);
}

}  // namespace

Scene emptyCornellBox() {
    Scene scene;
    scene.source = "built-in Cornell box";
    scene.materials = {diffuseMaterial("white", {0.725f, 0.71f, 0.68f}),
                       diffuseMaterial("red", {0.63f, 0.065f, 0.05f}),
                       diffuseMaterial("green", {0.14f, 0.45f, 0.091f}),
                       diffuseMaterial("light", {0.78f, 0.78f, 0.78f})};
    scene.materials[3].emissive = {17.0f, 12.0f, 4.0f};
    enum { White, Red, Green, LightMat };

    const glm::vec3 inside(278.0f, 274.4f, 279.6f);
    Primitive white, red, green, light;
    white.material = White;
    red.material = Red;
    green.material = Green;
    light.material = LightMat;
    auto inward = [&](const Quad& q) { return inside - (q[0] + q[1] + q[2] + q[3]) * 0.25f; };
    Quad floor{{{552.8f, 0, 0}, {0, 0, 0}, {0, 0, 559.2f}, {549.6f, 0, 559.2f}}};
    Quad ceiling{{{556.0f, 548.8f, 0}, {556.0f, 548.8f, 559.2f}, {0, 548.8f, 559.2f}, {0, 548.8f, 0}}};
    Quad back{{{549.6f, 0, 559.2f}, {0, 0, 559.2f}, {0, 548.8f, 559.2f}, {556.0f, 548.8f, 559.2f}}};
    Quad greenWall{{{0, 0, 559.2f}, {0, 0, 0}, {0, 548.8f, 0}, {0, 548.8f, 559.2f}}};
    Quad redWall{{{552.8f, 0, 0}, {549.6f, 0, 559.2f}, {556.0f, 548.8f, 559.2f}, {556.0f, 548.8f, 0}}};
    for (const Quad& q : {floor, ceiling, back}) addQuad(white, q, inward(q));
    addQuad(green, greenWall, inward(greenWall));
    addQuad(red, redWall, inward(redWall));
    // The light hangs half a millimetre below the ceiling so the two never share a depth.
    const float lightY = 548.3f;
    addQuad(light, {{{343.0f, lightY, 227.0f}, {343.0f, lightY, 332.0f}, {213.0f, lightY, 332.0f}, {213.0f, lightY, 227.0f}}},
            {0, -1, 0});
    Mesh mesh;
    mesh.name = "cornell";
    mesh.primitives = {white, red, green, light};
    scene.meshes.push_back(mesh);
    scene.instances.push_back(Instance{0, Mat4{}, "cornell"});

    // The CPG camera: at (278, 273, -800) mm looking down +Z, 35 mm lens on a 25 mm film.
    // glTF cameras look down -Z, so the camera frame is turned half a turn about Y.
    Camera camera;
    camera.name = "cornell camera";
    camera.yfov = 2.0f * std::atan(12.5f / 35.0f);
    glm::mat4 toWorld = glm::translate(glm::mat4(1.0f), glm::vec3(0.278f, 0.273f, -0.8f)) *
                        glm::rotate(glm::mat4(1.0f), glm::pi<float>(), glm::vec3(0, 1, 0));
    std::copy(glm::value_ptr(toWorld), glm::value_ptr(toWorld) + 16, camera.cameraToWorld.m.begin());
    scene.cameras.push_back(camera);
    return scene;
}

Scene cornellBox() {
    Scene scene = emptyCornellBox();
    // The blocks are part of the white primitive, after the floor, ceiling and back wall.
    Primitive& white = scene.meshes[0].primitives[0];
    addBlock(white, {{{{{130, 165, 65}, {82, 165, 225}, {240, 165, 272}, {290, 165, 114}}},
                      {{{290, 0, 114}, {290, 165, 114}, {240, 165, 272}, {240, 0, 272}}},
                      {{{130, 0, 65}, {130, 165, 65}, {290, 165, 114}, {290, 0, 114}}},
                      {{{82, 0, 225}, {82, 165, 225}, {130, 165, 65}, {130, 0, 65}}},
                      {{{240, 0, 272}, {240, 165, 272}, {82, 165, 225}, {82, 0, 225}}}}});
    addBlock(white, {{{{{423, 330, 247}, {265, 330, 296}, {314, 330, 456}, {472, 330, 406}}},
                      {{{423, 0, 247}, {423, 330, 247}, {472, 330, 406}, {472, 0, 406}}},
                      {{{472, 0, 406}, {472, 330, 406}, {314, 330, 456}, {314, 0, 456}}},
                      {{{314, 0, 456}, {314, 330, 456}, {265, 330, 296}, {265, 0, 296}}},
                      {{{265, 0, 296}, {265, 330, 296}, {423, 330, 247}, {423, 0, 247}}}}});

    return scene;
}

}  // namespace irad
