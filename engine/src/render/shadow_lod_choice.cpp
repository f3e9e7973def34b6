#include "render/shadow_lod_choice.h"

#include <algorithm>

namespace irad {
namespace {

// The largest factor by which `model` stretches a length (its columns' largest norm bounds it
// for the rotations and scales glTF nodes give; a shear would be approximated).
float stretchOf(const glm::mat4& model) {
    return std::max({glm::length(glm::vec3(model[0])), glm::length(glm::vec3(model[1])),
                     glm::length(glm::vec3(model[2]))});
}

float allowedWorldError(const ShadowView& view, float distance) {
    return kShadowErrorTexels * (view.orthographic ? view.orthographicTexel : distance * view.texelAngle);
}

bool behindHemisphere(const ShadowView& view, glm::vec3 center, float radius) {
    return view.hemisphere && glm::dot(center - view.position, view.normal) < -radius;
}

// Levels are ordered by growing error: the last one within `allowed` (object units).
size_t coarsestWithin(const ShadowCluster& c, float allowed) {
    size_t best = 0;
    for (size_t i = 1; i < c.levels.size(); ++i)
        if (c.levels[i].error <= allowed) best = i;
    return best;
}

void append(std::vector<ShadowRange>& out, const ShadowLevel& level) {
    if (!out.empty() && out.back().firstIndex + out.back().indexCount == level.firstIndex)
        out.back().indexCount += level.indexCount;
    else
        out.push_back({level.firstIndex, level.indexCount});
}

// The level of cluster c (object space) that `view` draws, or none when c is behind it.
const ShadowLevel* levelFor(const ShadowCluster& c, const glm::mat4& model, float stretch, const ShadowView& view) {
    const glm::vec3 center = glm::vec3(model * glm::vec4(c.center, 1.0f));
    const float radius = c.radius * stretch;
    if (behindHemisphere(view, center, radius)) return nullptr;
    const float distance = std::max(0.0f, glm::length(center - view.position) - radius);
    return &c.levels[coarsestWithin(c, allowedWorldError(view, distance) / stretch)];
}

}  // namespace

ShadowView shadowViewOf(const Vpl& vpl, uint32_t resolution, float mapRadius) {
    ShadowView view;
    view.position = vpl.position;
    view.normal = vpl.normal;
    view.hemisphere = vpl.kind == VplKind::Surface && !vpl.doubleSided;
    view.orthographic = vpl.kind == VplKind::Directional;
    view.texelAngle = 2.0f / (float(resolution) - 2.0f);
    view.orthographicTexel = 2.0f * mapRadius / float(resolution);
    return view;
}

void chooseShadowRanges(const ShadowMesh& mesh, const glm::mat4& model, const ShadowView& view,
                        std::vector<ShadowRange>& out) {
    const float stretch = stretchOf(model);
    const ShadowLevel* whole = levelFor(mesh.whole, model, stretch, view);
    if (!whole) return;
    // The whole mesh simplified is one draw; only where it must be exact do its chunks, each by
    // its own distance, do better.
    if (whole != &mesh.whole.levels.front() || mesh.chunks.empty()) {
        append(out, *whole);
        return;
    }
    for (const ShadowCluster& chunk : mesh.chunks)
        if (const ShadowLevel* level = levelFor(chunk, model, stretch, view)) append(out, *level);
}

}  // namespace irad
