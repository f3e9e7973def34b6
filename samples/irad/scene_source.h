// Where `irad` gets its scenes from, and the content hash that names a scene in the cache.
#pragma once

#include <cstdint>
#include <string>

#include "irad/result.h"
#include "irad/scene.h"

namespace irad::cli {

// "" or builtin:cornell-box, builtin:furnace, builtin:point-light-sphere,
// builtin:animated-cornell-box (animatedCornellBox(), a 4 s animation), or a .gltf/.glb file.
Result<Scene> loadScene(const std::string& name);

// The name a scene goes by in logs, CSV files and cache file names: "builtin:cornell-box" for "".
std::string sceneDisplayName(const std::string& name);

// 64-bit hash of everything in the scene that the image depends on: meshes (positions, normals,
// UVs, indices, material indices), instances, materials, texture images, lights, cameras and
// the environment map.
// Names and Scene::source are left out, so a renamed file hashes the same.
uint64_t sceneContentHash(const Scene& scene);

// Incremental FNV-1a over bytes with a SplitMix finaliser; shared by the cache keys.
class Hasher {
public:
    Hasher& bytes(const void* data, size_t size);
    Hasher& u64(uint64_t v) { return bytes(&v, sizeof v); }
    Hasher& i64(int64_t v) { return bytes(&v, sizeof v); }
    Hasher& f32(float v) { return bytes(&v, sizeof v); }
    Hasher& text(const std::string& s) { return u64(s.size()).bytes(s.data(), s.size()); }
    uint64_t digest() const;

private:
    uint64_t state_ = 0xcbf29ce484222325ULL;
};

std::string hex64(uint64_t v);

}  // namespace irad::cli
