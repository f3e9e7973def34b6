// Instant radiosity in dynamic environments (Keller 1997, the paper's last part): the
// fixed-length quasi-random walk, one generation of paths re-traced per frame, and the last H
// frames superposed with weight 1/H.
//
// Each frame (renderFrame(t)):
//   1. the scene is posed at t (irad/animation.h; a scene without animation stays as it is);
//   2. Embree moves only the instances whose transforms changed (the meshes' BVHs are kept,
//      the top-level BVH over the instances is rebuilt) and the GPU scene takes the new
//      transforms (push constants; nothing is uploaded again);
//   3. one generation of M = pathsPerFrame paths is traced in that state, every path making
//      exactly l_max = ceil(-log N / log rho-bar) reflections (N = M H, conventions.md §2), its VPLs
//      normalised by 1/M, so the generation alone estimates the whole image;
//   4. only that generation's VPLs are rendered (shadow maps, shading, resolve) into an RGBA32F
//      frame image of the scene at t;
//   5. the displayed image is the mean of the last H frame images (weight 1/H; 1/k for the
//      first k < H frames), summed on the CPU in double and kept as 32-bit floats.
// The oldest generation leaves as the new one arrives, so no light path is more than H - 1
// frames old; the default H = l_max keeps every path at most l_max frames old.
//
// Why resolved frames are superposed, not the kept generations re-rendered: a frame then
// costs M (l_max + 1) VPL passes instead of all N (l_max + 1) of the history, which is the
// point of the method (on lavapipe the VPL passes are nearly all of the time), and it is
// Keller's accumulation-buffer scheme exactly. The price is that what the camera sees moving
// is blurred over the H frames (motion blur), as the indirect light is.
//
// With a static scene the frames converge, after H frames, to the N = M H path fixed-length
// estimate, which estimates the same image as `irad render` with N paths (both are unbiased
// up to the clamp and the fixed walk's truncation after level l_max, where at most about 1/N
// of the energy is left); tests/test_dynamic.cpp states how close they come.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "irad/image.h"
#include "irad/renderer.h"
#include "irad/result.h"
#include "irad/scene.h"

namespace irad {

struct DynamicSettings {
    // Image size, sampler (halton, scrambled or random: not the Hammersley point set), seed,
    // max bounces, clamp, shadow resolution, camera and VPLs per batch, as for render();
    // `paths` and `maxVpls` are not used (see below).
    RenderSettings render;
    uint32_t pathsPerFrame = 16;   // M: light paths re-traced each frame (one generation)
    uint32_t framesOfHistory = 0;  // H: frames superposed; 0: l_max
};

struct FrameStats {
    uint64_t frame = 0;  // 0 for the first renderFrame() call
    double time = 0;     // the scene time it showed
    uint64_t vplsReplaced = 0;   // VPLs made and rendered this frame (punctual lights included)
    uint64_t vplsDropped = 0;    // VPLs of the generation that left the history this frame
    uint64_t vplsInHistory = 0;  // VPLs behind the displayed image
    uint32_t framesSuperposed = 0;
    uint32_t instancesMoved = 0;  // instances whose transform changed since the last frame
    double poseSeconds = 0;       // posing, scene geometry, Embree and GPU scene updates
    double walkSeconds = 0;       // the generation's walk
    double renderSeconds = 0;     // session set-up, VPL passes and readback
    double shadowSeconds = 0;     // GPU time in shadow passes (part of renderSeconds)
    double shadingSeconds = 0;    // GPU time in G-buffer and shading passes (part of it)
    double superposeSeconds = 0;  // the CPU sum of the kept frames
    double totalSeconds = 0;      // wall time of renderFrame()
};

class DynamicRenderer {
public:
    ~DynamicRenderer();
    DynamicRenderer(const DynamicRenderer&) = delete;
    DynamicRenderer& operator=(const DynamicRenderer&) = delete;

    // Renders the frame at scene time t (seconds); times need not increase, but the history
    // always holds the last H frames rendered, whatever their times.
    Result<Image> renderFrame(double time, FrameStats* stats = nullptr);

    // Empties the history and makes the next renderFrame() frame number `frame` (0 for the
    // first call otherwise): it traces that frame's generation of paths and samples that
    // frame's sub-pixel jitters, as a run from frame 0 does. A frame's image depends only on
    // the last F frames rendered up to it, so to show frame a as a run from frame 0 shows it,
    // restart at max(0, a - F + 1) and render the frames from there (irad animate --frame-range).
    void restartAt(uint64_t frame);

    int maxLevel() const;             // l_max (levels 0 .. l_max; fewer with max bounces)
    uint32_t framesOfHistory() const;  // H
    uint32_t pathsPerFrame() const;    // M
    double meanAlbedo() const;         // rho-bar l_max was chosen with (the first pose's)
    // The weights the last renderFrame() gave the frames it superposed, oldest first.
    const std::vector<double>& frameWeights() const;
    // Derived parameters and what was built, as RenderStats::log for render().
    const RenderLog& log() const;

    struct Impl;
    explicit DynamicRenderer(std::unique_ptr<Impl> impl);

private:
    std::unique_ptr<Impl> impl_;
};

// The file name of one frame: `pattern` with its one printf integer conversion (%d, %4d or
// %04d style; "%%" is a literal percent sign) replaced by the frame number, e.g.
// framePath("out_%04d.exr", 7) = "out_0007.exr". Fails when the pattern has no conversion,
// more than one, or another one (%s, %x, ...).
Result<std::string> framePath(const std::string& pattern, uint64_t frame);

}  // namespace irad
