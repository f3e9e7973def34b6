// The glossy Cornell box the specular and clamp-compensation tests share.
#pragma once

#include "irad/scene.h"

namespace irad::test {

// The Cornell box with glossy white walls (a dielectric of roughness 0.4) and rough metal
// blocks (copper-coloured, roughness 0.3). The blocks' triangles are the white primitive's
// after its first 3 quads (floor, ceiling, back wall).
inline Scene glossyCornellBox() {
    Scene scene = cornellBox();
    scene.source = "glossy Cornell box";
    Material& white = scene.materials[0];
    white.roughness = 0.4f;
    Material metal;
    metal.name = "copper";
    metal.baseColor = {0.95f, 0.64f, 0.54f};
    metal.metallic = 1.0f;
    metal.roughness = 0.3f;
    scene.materials.push_back(metal);
    Primitive& walls = scene.meshes[0].primitives[0];
    Primitive blocks = walls;
    blocks.material = int(scene.materials.size()) - 1;
    blocks.indices.assign(walls.indices.begin() + 18, walls.indices.end());
    walls.indices.resize(18);
    scene.meshes[0].primitives.push_back(blocks);
    return scene;
}

}  // namespace irad::test
