// The instant radiosity renderer: a quasi-random walk on the CPU (Embree) leaves virtual point
// lights; Vulkan renders one shadowed pass per light into an RGBA32F accumulation image.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "irad/image.h"
#include "irad/result.h"
#include "irad/scene.h"

namespace irad {

enum class SamplerKind { Halton, Hammersley, Scrambled, Random };

// The BRDF at the receivers, the surfaces the camera sees (the walk is always diffuse: VPLs
// are diffuse emitters). Diffuse: the Lambertian rho/pi of conventions.md §1. Gltf: glTF 2.0's
// metallic-roughness BRDF (Lambert + GGX specular, Smith masking, Schlick Fresnel; see
// scene/brdf.h). Auto: Gltf when any material the scene draws is not purely diffuse, i.e.
// has metallic > 0 or roughness < 1 somewhere (factor times texture, at any texel); otherwise
// Diffuse, and then no specular pipeline or G-buffer target is built.
enum class BrdfModel { Auto, Diffuse, Gltf };

// How RenderSettings::clamp bounds a surface VPL's contribution (see there).
enum class ClampKind { GeometryTerm, Distance };

const char* clampKindName(ClampKind kind);  // "geometry", "distance"
Result<ClampKind> parseClampKind(const std::string& name);

const char* brdfModelName(BrdfModel model);
Result<BrdfModel> parseBrdfModel(const std::string& name);  // "auto", "diffuse", "gltf"

const char* samplerName(SamplerKind kind);
Result<SamplerKind> parseSampler(const std::string& name);

// Where the VPLs go (walk/vpl_placement.h): as the light walk leaves them; resampled from light
// and camera sub-path candidates by their estimated image contribution (bidirectional instant
// radiosity); the walk's VPLs without those no camera-visible point receives (each kept with
// a compensating weight); or light/view as a pre-pass decides. All keep the estimator unbiased.
enum class VplPlacement { Light, View, Auto, Prune };

const char* placementName(VplPlacement placement);  // "light", "view", "auto", "prune"
Result<VplPlacement> parsePlacement(const std::string& name);

// The largest RenderSettings::clamp: a clamp distance clamp * R beyond the scene's diameter 2 R
// leaves no pair of points farther apart than it, so every pair would be clamped and the clamp
// would no longer single out the near pairs it exists for.
inline constexpr float kMaxClamp = 2.0f;

struct RenderSettings {
    uint32_t width = 512, height = 512;
    uint32_t paths = 256;  // N, light paths started on the emitters
    SamplerKind sampler = SamplerKind::Halton;
    uint64_t seed = 0;  // scrambled and random samplers only
    int maxBounces = -1;  // B: VPL levels 0..B-1 are made; -1 = no limit
    uint64_t maxVpls = 0;  // 0: 10 N + (point lights), which does not bind for rho-bar <= 0.9
    // Relative distance clamp: the geometry term cos*cos/d^2 of a surface VPL is bounded by
    // 1 / (clamp * R)^2, R the scene's bounding-box half-diagonal, so scaling the scene leaves the
    // image unchanged. 0 disables clamping; at most kMaxClamp. The default 0.1 (d >= 4.8 cm in the Cornell box)
    // took the default render's relRMSE_lit from 0.41 to 0.17 for 0.7 % of the lit energy.
    float clamp = 0.1f;
    // What the clamp bounds, with d_min = clamp * R (both scale-free): GeometryTerm (above),
    // G <= 1 / d_min^2; Distance (Mitsuba's vpl integrator's kind), G = cos cos / max(d, d_min)^2,
    // which also dims grazing pairs closer than d_min. irad::renderClampCompensation
    // (irad/reference.h) recovers what either removes.
    ClampKind clampKind = ClampKind::GeometryTerm;
    uint32_t shadowResolution = 256;  // cube face texels per side
    // Large meshes' shadows drawn simplified and in chunks, each VPL the levels its texels can
    // show (docs/large-scenes.md); false draws every triangle into every map (to measure it).
    bool shadowLevelsOfDetail = true;
    // Shadow maps that also hold the normal of the surface each texel sees, which the shadow
    // test needs to tell a wall across a concave edge from an occluder (docs/visibility.md): on
    // the Cornell box at 256 texels the maps' error is 0.016 instead of 0.033, for about 1.6x
    // the render's time on lavapipe. false: depth-only maps, which darken a band about a texel
    // footprint wide along concave edges.
    bool shadowNormals = true;
    int camera = 0;  // index into Scene::cameras
    uint32_t vplsPerBatch = 32;  // VPLs shaded per full-screen pass
    // Interleaved sampling (Keller & Heidrich 2001), T = 1 .. 4: each pixel of a T x T tile shades
    // a different 1/T^2 of every pass's VPLs (weighted T^2), and the resolve filters the tile's
    // classes back together where neighbours show the same surface, so shading costs ~1/T^2 per
    // VPL. 1: off (every pixel shades every VPL).
    uint32_t interleave = 1;
    VplPlacement placement = VplPlacement::Light;  // --vpl-placement
    BrdfModel brdf = BrdfModel::Auto;  // the receivers' BRDF (see BrdfModel)
};

// Why every parameter has the value it has, and what was built; printed by `irad render`.
struct RenderLog {
    std::vector<std::string> lines;
};

struct RenderStats {
    double walkSeconds = 0;
    double shadowSeconds = 0;    // GPU time in cube shadow map passes
    double shadingSeconds = 0;   // GPU time in G-buffer and shading passes
    double resolveSeconds = 0;   // GPU resolve plus readback
    double totalSeconds = 0;     // wall time of render()
    uint64_t vplCount = 0;
    uint64_t pathCount = 0;
    // The shadow maps' work, which bounds their time however fast the device: triangles given
    // to the VPLs' cube maps, summed over VPLs (each drawn into a cube's up to 6 faces), the
    // most one VPL's cube was given, and the draws recorded. Large meshes are given simplified
    // and in chunks (docs/large-scenes.md).
    uint64_t shadowTriangles = 0;
    uint64_t shadowTrianglesMaxVpl = 0;
    uint64_t shadowDraws = 0;
    int levels = 0;  // highest VPL level made + 1
    double energyLeftOut = 0;  // estimated fraction lost to the VPL budget or the bounce limit
    RenderLog log;
};

// Progress in [0, 1] with a short phase name; called from the rendering thread.
using ProgressCallback = std::function<void(const char* phase, double fraction)>;

struct DeviceOptions {
    bool validation = false;  // enable VK_LAYER_KHRONOS_validation; any error fails the render
    std::string preferredDevice;  // substring of the device name; empty: first device
};

struct HostDevice;  // irad/host_device.h
struct DynamicSettings;  // irad/dynamic.h
struct Shard;  // irad/shard.h
struct RenderPart;
class DynamicRenderer;
class ReplicatedRender;

// Standalone, owns a Vulkan instance and device (and everything created on them) for its
// lifetime; on a host device, owns only what it creates on it (see irad/host_device.h). Not
// copyable. Every call returns only when its GPU work has completed.
class Renderer {
public:
    static Result<std::unique_ptr<Renderer>> create(const DeviceOptions& options = {});
    static Result<std::unique_ptr<Renderer>> createOnHostDevice(const HostDevice& host);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    const std::string& deviceName() const;

    // Renders the scene; the image is the resolved accumulation (radiance, coverage alpha).
    Result<Image> render(const Scene& scene, const RenderSettings& settings,
                         RenderStats* stats = nullptr, const ProgressCallback& progress = {});

    // Renders shard `shard` of the render `settings` describes (irad/shard.h): the whole walk,
    // then only this shard's passes; the part is the unnormalised accumulation with what the
    // resolve needs. The shards' parts, summed, resolve to the image render() gives.
    Result<RenderPart> renderPart(const Scene& scene, const RenderSettings& settings, Shard shard,
                                  RenderStats* stats = nullptr, const ProgressCallback& progress = {});
    // The renderer's resolve (the same compute shader render() ends with) applied to a part, or
    // to a sum of all of a render's parts (sumParts): the image.
    Result<Image> resolvePart(const RenderPart& part);

    // Walks the scene and prepares its passes without rendering any (irad/session.h).
    Result<std::unique_ptr<class RenderSession>> beginSession(const Scene& scene, const RenderSettings& settings,
                                                              const ProgressCallback& progress = {});

    // Begins a render made of independently scrambled replicates of `settings` (one RenderSession
    // each), whose spread estimates the error of their mean (irad/replicated_render.h). Renders
    // nothing yet; must be destroyed before the Renderer.
    Result<std::unique_ptr<ReplicatedRender>> beginReplicated(const Scene& scene, const RenderSettings& settings);

    // Begins rendering an animated (or static) scene frame by frame with Keller's fixed-length
    // walk and temporal superposition (irad/dynamic.h). Must be destroyed before the Renderer.
    Result<std::unique_ptr<DynamicRenderer>> beginDynamic(const Scene& scene, const DynamicSettings& settings);

    // Number of validation-layer errors reported so far (always 0 without validation).
    uint64_t validationErrors() const;

    struct Impl;

private:
    explicit Renderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace irad
