// `irad animate`: renders the frames of an animated (or static) scene with Keller's dynamic
// instant radiosity (irad/dynamic.h): frame k shows the scene at time start + k / fps, one
// generation of M light paths is re-traced per frame and the last H frames are superposed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "environment_option.h"
#include "irad/dynamic.h"

namespace irad::cli {

struct AnimateOptions {
    std::string scene;   // as for render: empty is the built-in Cornell box
    std::string output;  // EXR file pattern with one %d conversion, e.g. out_%04d.exr
    std::string png;     // PNG preview pattern; empty: none
    float exposure = 0;
    uint32_t frames = 48;
    float fps = 24;
    float start = 0;  // scene time of frame 0, seconds
    // --frame-range a:b: write frames a .. b - 1 only (b <= frames), each as a run of all the
    // frames shows it: rendering starts F - 1 frames before a, to fill the history.
    uint32_t firstFrame = 0, endFrame = 0;  // endFrame 0: all frames
    bool validation = false;
    EnvironmentOption environment;  // as for render
    DynamicSettings settings;  // render.*, pathsPerFrame (M, default 16), framesOfHistory (H, 0: l_max)
};

// Declares the subcommand's options, bound to `out`. The options shared with `irad render`
// (size, sampler, seed, max bounces, clamp, shadow resolution, camera, batch, environment) are
// declared by the same addSharedRenderOptions, so both commands take and check them alike.
CLI::App* addAnimateCommand(CLI::App& app, AnimateOptions& out);

// The subcommand, after parsing: 0 on success, 2 for a usage error, 1 for any other failure
// (one line).
int runAnimate(const CLI::App& command, AnimateOptions& options);

}  // namespace irad::cli
