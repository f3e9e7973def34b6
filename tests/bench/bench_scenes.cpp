#include "bench_scenes.h"

#include <cmath>

#include "lights/light_sampler.h"
#include "scene/ray_scene.h"
#include "walk/quasi_random_walk.h"

namespace irad::bench {

Scene cornellWithSphere(uint64_t triangles) {
    Scene scene = cornellBox();
    if (triangles == 0) return scene;
    // 2 s (r - 1) triangles for s segments and r = s / 2 rings: poles as fans, no degenerates.
    uint32_t s = std::max<uint32_t>(8, uint32_t(std::lround(std::sqrt(double(triangles)))));
    uint32_t r = std::max<uint32_t>(3, s / 2);
    const glm::vec3 centre(0.28f, 0.36f, 0.28f);
    const float radius = 0.1f;
    Primitive prim;
    prim.material = 0;  // the box's white
    auto vertex = [&](glm::vec3 n) {
        glm::vec3 p = centre + radius * n;
        prim.positions.push_back({p.x, p.y, p.z});
        prim.normals.push_back({n.x, n.y, n.z});
    };
    vertex({0, 1, 0});  // 0: north pole
    for (uint32_t i = 1; i < r; ++i) {
        float theta = float(M_PI) * float(i) / float(r);
        for (uint32_t j = 0; j < s; ++j) {
            float phi = 2.0f * float(M_PI) * float(j) / float(s);
            vertex({std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)});
        }
    }
    vertex({0, -1, 0});
    const uint32_t south = uint32_t(prim.positions.size() - 1);
    auto ring = [&](uint32_t i, uint32_t j) { return 1 + (i - 1) * s + (j % s); };
    auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
        prim.indices.push_back(a);
        prim.indices.push_back(b);
        prim.indices.push_back(c);
    };
    // Counter-clockwise seen from outside.
    for (uint32_t j = 0; j < s; ++j) tri(0, ring(1, j + 1), ring(1, j));
    for (uint32_t i = 1; i + 1 < r; ++i)
        for (uint32_t j = 0; j < s; ++j) {
            tri(ring(i, j), ring(i, j + 1), ring(i + 1, j + 1));
            tri(ring(i, j), ring(i + 1, j + 1), ring(i + 1, j));
        }
    for (uint32_t j = 0; j < s; ++j) tri(south, ring(r - 1, j), ring(r - 1, j + 1));
    Mesh mesh;
    mesh.name = "sphere";
    mesh.primitives.push_back(std::move(prim));
    scene.meshes.push_back(std::move(mesh));
    Instance inst;
    inst.mesh = int(scene.meshes.size() - 1);
    inst.name = "sphere";
    scene.instances.push_back(inst);
    scene.source = "Cornell box + sphere";
    return scene;
}

TriangleSoup soupOf(const SceneGeometry& geometry) {
    TriangleSoup soup;
    for (const PreparedInstance& inst : geometry.instances()) {
        for (const PreparedPrimitive& p : geometry.meshes()[inst.mesh].primitives) {
            uint32_t base = uint32_t(soup.positions.size());
            glm::vec3 rho = geometry.meanAlbedoOf(p.material);
            for (size_t v = 0; v < p.positions.size(); ++v) {
                soup.positions.push_back(glm::vec3(inst.toWorld * glm::vec4(p.positions[v], 1.0f)));
                soup.normals.push_back(glm::normalize(inst.normalToWorld * p.normals[v]));
                soup.albedo.push_back(rho);
            }
            for (size_t i = 0; i < 3 * p.triangleCount(); ++i) soup.indices.push_back(base + p.indices[i]);
        }
    }
    return soup;
}

std::vector<Vpl> walkVpls(const SceneGeometry& geometry, uint64_t paths, uint32_t count) {
    auto rays = RayScene::build(geometry);
    if (!rays) return {};
    LightSampler lights(geometry);
    WalkSettings ws;
    ws.paths = paths;
    WalkResult walk = quasiRandomWalk(geometry, **rays, lights, ws);
    std::vector<Vpl> surface;
    for (const Vpl& v : walk.vpls)
        if (v.kind == VplKind::Surface) surface.push_back(v);
    std::vector<Vpl> out;
    if (surface.empty()) return out;
    for (uint32_t i = 0; i < count; ++i) out.push_back(surface[(uint64_t(i) * surface.size()) / count]);
    return out;
}

}  // namespace irad::bench
