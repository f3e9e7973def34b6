// The scene description irad renders: plain data a host builds in memory, or that the glTF
// loader and the built-in scenes fill in. Conventions follow conventions.md §1 (glTF 2.0 semantics):
// metres are not assumed, colours are linear RGB radiometric values, emission is radiance
// leaving the front (counter-clockwise) face, punctual intensities are W/sr.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "irad/environment.h"
#include "irad/result.h"

namespace irad {

struct Vec2 {
    float x = 0, y = 0;
};
struct Vec3 {
    float x = 0, y = 0, z = 0;
};

// Column-major 4x4 matrix, as glTF stores node matrices.
struct Mat4 {
    std::array<float, 16> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };
enum class Filter { Nearest, Linear };

// 8-bit RGBA texels as stored in the file; whether they are sRGB-encoded is decided by the
// texture slot that uses them (base colour and emission are sRGB, metallic-roughness linear).
struct TextureImage {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba;
    std::string name;
};

struct TextureRef {
    int image = -1;  // index into Scene::images, -1: no texture
    Wrap wrapS = Wrap::Repeat, wrapT = Wrap::Repeat;
    Filter filter = Filter::Linear;
    bool present() const { return image >= 0; }
};

// Material{} is a white diffuse surface (metallic 0), so that a scene built in code shows its
// light without further ado. glTF's default differs (metallicFactor 1: a material must say it is
// dielectric); loadGltf applies the file format's default to what it reads.
struct Material {
    Vec3 baseColor{1, 1, 1};
    TextureRef baseColorTexture;
    float metallic = 0.0f;
    float roughness = 1.0f;  // glTF's default; used by the glTF BRDF (RenderSettings::brdf)
    TextureRef metallicRoughnessTexture;  // metallic in the blue channel, roughness in the green
    Vec3 emissive{0, 0, 0};
    TextureRef emissiveTexture;
    float emissiveStrength = 1.0f;
    bool doubleSided = false;
    std::string name;
};

struct Primitive {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;  // empty: computed from the faces
    std::vector<Vec2> uvs;      // TEXCOORD_0, may be empty
    std::vector<uint32_t> indices;  // triangle list, three per face
    int material = -1;  // -1: Material{} (loadGltf gives glTF's default material an index of its own)
};

struct Mesh {
    std::vector<Primitive> primitives;
    std::string name;
};

// One placement of a mesh; several instances of one mesh share its storage.
struct Instance {
    int mesh = 0;
    Mat4 transform;  // object to world
    std::string name;
};

enum class LightType { Point, Spot, Directional };

struct Light {
    LightType type = LightType::Point;
    Vec3 color{1, 1, 1};
    float intensity = 1.0f;  // W/sr for point and spot, W/m^2 (irradiance) for directional
    Vec3 position{0, 0, 0};
    Vec3 direction{0, 0, -1};  // where the light travels (spot, directional)
    float innerConeAngle = 0.0f;
    float outerConeAngle = 0.78539816f;
    std::string name;
};

enum class Projection { Perspective, Orthographic };

// Either kind sees what lies in front of its plane; glTF's znear and zfar are not used (the
// perspective projection is infinite, the orthographic depth range covers the scene).
struct Camera {
    Mat4 cameraToWorld;  // looks down -Z, +Y up (glTF)
    Projection projection = Projection::Perspective;
    float yfov = 0.78539816f;  // perspective: vertical field of view, radians
    // Orthographic (glTF's ymag, xmag): half the view's height and width in scene units. The
    // image's aspect sets the width, as it does for a perspective camera, so xmag only names
    // the file's intent (the log reports it when it differs from ymag).
    float ymag = 1.0f, xmag = 1.0f;
    std::string name;
};

struct SceneNode;  // irad/animation.h, included at the end of this file
struct Animation;

struct Scene {
    std::vector<Mesh> meshes;
    std::vector<Instance> instances;
    std::vector<Material> materials;
    std::vector<TextureImage> images;
    std::vector<Light> lights;
    std::vector<Camera> cameras;  // empty: frame the bounding box along -Z (conventions.md §1)
    std::string source;  // file name or built-in scene name, used in messages
    // Keyframe animation (irad/animation.h): the node hierarchy that places instances, lights
    // and cameras, and the channels that move the nodes. Both empty for a static scene; the
    // renderers draw the scene as it is (the rest pose), poseScene(scene, t) moves it to time t.
    std::vector<SceneNode> nodes;
    std::vector<Animation> animations;
    // Radiance from infinitely far away (irad/environment.h): lights the scene and is what the
    // camera sees where no geometry is hit. Not present (0 x 0) by default: background 0.
    EnvironmentMap environment;
};

// Reads a glTF 2.0 file (.gltf or .glb) with all nodes of the default scene instanced.
Result<Scene> loadGltf(const std::string& path);

// Checks what the renderer relies on (indices in range, finite data, something emits);
// the message names the scene source and the offending object.
Status validateScene(const Scene& scene);

// Built-in scenes, needing no file.
Scene cornellBox();            // the Cornell Program of Computer Graphics box, in metres
Scene doorScene();             // two rooms, a narrow door, the light in the room the camera does not see
Scene sealedRooms();           // two rooms split by zero-thickness walls; camera 0 in the dark one
Scene furnaceSphere(float albedo, float emission, int segments = 64);  // closed, inward faces
Scene pointLightSphere(float albedo, float intensity, int segments = 64);
// The Cornell box with its blocks replaced by 9 closed spheres of segments^2 - 2 segments
// triangles each, for scenes of real size; cornellSpheresSegments(T) gives about T triangles.
Scene cornellSpheres(int segments);
int cornellSpheresSegments(uint64_t triangles);
// The Cornell box with its short block sliding and turning on the floor and the ceiling light
// swinging toward either wall and back, a 4 s animation (irad/animation.h); at t = 0 and
// t = 4 it is cornellBox().
Scene animatedCornellBox();

}  // namespace irad

// Completes SceneNode and Animation, which Scene holds in vectors (std::vector allows an
// element type that is incomplete where the member is declared).
#include "irad/animation.h"
