// Which BRDF a render uses at its receivers (RenderSettings::brdf, ReferenceSettings::brdf),
// decided from the scene the same way by the renderer and the reference, and the material
// parameters of scene/brdf.h at a surface point, as the G-buffer computes them on the GPU.
#pragma once

#include <glm/glm.hpp>

#include "irad/renderer.h"
#include "scene/brdf.h"
#include "scene/scene_geometry.h"

namespace irad {

// A material is purely diffuse when metallic = 0 and roughness = 1 at every point (factor
// times texture channel, clamped to [0, 1], over all of the metallic-roughness texture's
// texels): the roughest dielectric, which the Lambertian model of conventions.md §1 stands for.
bool isPurelyDiffuse(const Scene& scene, const Material& material);

// Auto: true when any material that a drawn primitive uses is not purely diffuse (glTF's
// default material, metallic 1, is not). Diffuse: false. Gltf: true.
bool usesGltfBrdf(const SceneGeometry& geometry, BrdfModel model);

// baseColor, metallic and roughness of a material at a texture coordinate (textures sampled as
// the GPU samples them: sRGB base colour, linear metallic (B) and roughness (G)).
brdf::Surface brdfSurfaceAt(const SceneGeometry& geometry, int material, glm::vec2 uv);

}  // namespace irad
