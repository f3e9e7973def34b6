// Incremental rendering for a host's frame loop: a session holds one walk's VPLs and renders
// them a few passes at a time into its accumulation image. The VPLs are spread over the passes
// evenly (VPL i in pass i mod P), so after k of P passes the accumulation times P/k is already
// an estimate of the whole image; readback() returns exactly that running estimate, and after
// all P passes the same image render() gives.
//
// Lifetime: a session keeps its own copy of the scene; it must be destroyed before the
// Renderer that made it. Every call except recordPasses returns only when its GPU work has
// completed; none of it is in flight between calls.
#pragma once

#include <cstdint>
#include <memory>

#include "irad/host_device.h"
#include "irad/renderer.h"

namespace irad {

class RenderSession {
public:
    ~RenderSession();
    RenderSession(const RenderSession&) = delete;
    RenderSession& operator=(const RenderSession&) = delete;

    uint32_t passCount() const;   // P
    uint32_t passesDone() const;  // k
    bool complete() const { return passesDone() == passCount(); }
    uint64_t vplCount() const;

    // Renders up to `passes` more passes (fewer when the session completes).
    Status renderPasses(uint32_t passes, const ProgressCallback& progress = {});
    // Renders whole passes until at least `vpls` more VPLs are in, or the session completes.
    Status renderVpls(uint64_t vpls);

    // The running estimate: the accumulation scaled by P / k (an error before any pass).
    Result<Image> readback();

    // Starts the accumulation over, optionally from another camera: the VPLs are view
    // independent and are kept; use a new session when the scene changes.
    Status restart(const Camera* camera = nullptr);

    const RenderStats& stats() const;

    // For hosts that keep the result on the GPU (irad/host_device.h): the accumulation image.
    GpuAccumulation accumulation() const;
    // Records up to `passes` more passes into the host's command buffer (begun, outside a render
    // pass) instead of submitting them; returns how many. The host submits it on irad's queue
    // family and must let it complete before the next call on this session; the accumulation
    // is then in VK_IMAGE_LAYOUT_GENERAL, written by colour-attachment output.
    uint32_t recordPasses(VkCommandBuffer commandBuffer, uint32_t passes);

    struct Impl;
    explicit RenderSession(std::unique_ptr<Impl> impl);
    const Impl* impl() const { return impl_.get(); }  // for the engine's own CPU passes

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace irad
