// renderVisibilityOracle: RenderSession's estimator (shade.frag, gbuffer.frag.glsl) replayed on
// the CPU. Each pass p traces its pixel's primary ray through the pass's jittered sample point
// (what its G-buffer rasterises), then sums the pass's VPLs (VPL i is in pass i mod P) with
// traced visibility; the directly seen emission and the coverage are averaged over the passes
// as the accumulation's emission weight 1/P does. Rows go to the threads through an atomic
// counter; each pixel's sum runs in one fixed order, so the image does not depend on them.
#include "irad/visibility_oracle.h"
#include "util/parallel.h"

#include <algorithm>
#include <atomic>
#include <vector>

#include "irad/session.h"
#include "scene/brdf.h"
#include "scene/brdf_model.h"
#include "scene/camera_rays.h"
#include "scene/environment_background.h"
#include "scene/ray_scene.h"
#include "session/render_session_impl.h"
#include "session/traced_vpl_light.h"

namespace irad {
namespace {

constexpr float kInvPi = 0.318309886183790671538f;

// The receiver of one pass: what the G-buffer holds at the pixel.
struct Sample {
    bool covered = false;
    Receiver receiver;
    glm::vec3 albedo{0}, emission{0};
    brdf::Surface surface;  // the glTF BRDF's parameters (used only with it)
    glm::vec3 toViewer{0};
};

class Oracle {
public:
    Oracle(const RenderSession::Impl& session, const RayScene& rays)
        : s_(session),
          rays_(rays),
          camera_(session.camera, session.settings.width, session.settings.height),
          clamp_(ClampModel::of(session.settings, session.geometry->radius())),
          gltfBrdf_(usesGltfBrdf(*session.geometry, session.settings.brdf)),
          radius_(session.geometry->radius()) {
        // The step at which each pass is rendered decides its jitter (cameraOf: its place in the
        // whole render's order, for a shard).
        jitterOfPass_.resize(s_.passes);
        for (uint32_t step = 0; step < s_.passes; ++step) jitterOfPass_[s_.order[step]] = s_.jitterOfStep(s_.cameraOf[step]);
    }

    void renderPixel(uint32_t px, uint32_t py, float* rgba) const {
        glm::vec3 light(0), emission(0);
        uint32_t covered = 0;
        for (uint32_t pass = 0; pass < s_.passes; ++pass) {
            const glm::vec2 jitter = jitterOfPass_[pass];
            // jitteredClipFromWorld shifts the image by +jitter pixels: the pixel centre then
            // shows the scene point at centre - jitter.
            Sample x = sampleAt(camera_.through(px + 0.5 - jitter.x, py + 0.5 - jitter.y));
            if (!x.covered) continue;
            ++covered;
            emission += x.emission;
            light += passLight(x, pass);
        }
        const float weight = s_.push.emissionWeight;  // 1 / the whole render's passes
        glm::vec3 c = light + weight * emission;
        rgba[0] = c.x;
        rgba[1] = c.y;
        rgba[2] = c.z;
        rgba[3] = weight * float(covered);
    }

private:
    Sample sampleAt(const CameraRay& ray) const {
        Sample out;
        const glm::vec3 direction = ray.direction;
        RayHit hit = rays_.intersect(ray.origin, direction);
        if (!hit.hit) return out;
        const SceneGeometry& g = *s_.geometry;
        SurfacePoint sp = g.surfacePoint(hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
        // Both faces reflect; the side the camera sees carries the normals (gbuffer.frag.glsl).
        const bool front = glm::dot(sp.geometricNormal, direction) < 0;
        const float side = front ? 1.0f : -1.0f;
        out.covered = true;
        out.receiver = {sp.position, side * sp.geometricNormal, side * sp.shadingNormal};
        out.albedo = g.albedo(sp.material, sp.uv);
        out.emission = front || g.materials()[size_t(sp.material)].doubleSided ? g.emission(sp.material, sp.uv)
                                                                              : glm::vec3(0);
        if (gltfBrdf_) out.surface = brdfSurfaceAt(g, sp.material, sp.uv);
        out.toViewer = -direction;
        return out;
    }

    glm::vec3 passLight(const Sample& x, uint32_t pass) const {
        glm::vec3 sum(0);
        for (uint64_t i = pass; i < s_.vpls.size(); i += s_.passes) {
            TracedVplLight l = tracedVplLight(rays_, radius_, clamp_, s_.vpls[i], x.receiver);
            if (!gltfBrdf_) {
                sum += l.irradiance;
                continue;
            }
            if (l.traced && l.irradiance != glm::vec3(0))
                sum += brdf::evaluate(x.surface, x.receiver.shadingNormal, x.toViewer, l.toLight) * l.irradiance;
        }
        return gltfBrdf_ ? sum : x.albedo * kInvPi * sum;
    }

    const RenderSession::Impl& s_;
    const RayScene& rays_;
    CameraRays camera_;
    ClampModel clamp_;
    bool gltfBrdf_;
    float radius_;
    std::vector<glm::vec2> jitterOfPass_;
};

}  // namespace

Result<Image> renderVisibilityOracle(const RenderSession& session, const OracleSettings& settings,
                                     const std::function<void(double fraction)>& progress) {
    const RenderSession::Impl& s = *session.impl();
    auto rays = RayScene::build(*s.geometry);
    if (!rays) return rays.status();
    Oracle oracle(s, **rays);
    const uint32_t width = s.settings.width, height = s.settings.height;
    Image image(width, height);
    ChunkQueue rows(height, 1);
    std::atomic<uint32_t> rowsDone{0};
    runOnThreads(std::min(threadCount(settings.threads), height), [&](unsigned worker) {
        for (uint64_t y, end; rows.take(y, end);) {
            for (uint32_t x = 0; x < width; ++x) oracle.renderPixel(x, uint32_t(y), image.pixel(x, uint32_t(y)));
            uint32_t done = rowsDone.fetch_add(1) + 1;
            if (worker == 0 && progress) progress(double(done) / height);
        }
    });
    // The sky the camera sees, as the render adds it, so that the two differ in visibility only.
    if (const EnvironmentLight* env = s.geometry->environment()) {
        std::vector<glm::vec2> jitters;
        for (uint32_t step = 0; step < s.passes && step < s.cameraOf.size(); ++step)
            jitters.push_back(s.jitterOfStep(s.cameraOf[step]));
        addEnvironmentBackground(image, *env, s.camera, jitters);
    }
    if (progress) progress(1.0);
    return image;
}

}  // namespace irad
