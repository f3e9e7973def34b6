// Sharded renders on the command line (docs/cluster.md): `irad render ... --shard k/K -o PART.exr`
// writes one part, `irad merge PART... -o OUT.exr` checks and sums a complete set of them and
// resolves the image the unsharded render gives.
#pragma once

#include <string>
#include <vector>

#include "cli_args.h"
#include "irad/renderer.h"
#include "irad/scene.h"

namespace irad::cli {

// The shard branch of `irad render` (opt.shard set), after the scene is loaded: 0 on success,
// 1 with a one-line error.
int renderShard(Renderer& renderer, const Scene& scene, const RenderOptions& opt, double loadSeconds);

struct MergeOptions {
    std::vector<std::string> parts;
    std::string output, png;
    float exposure = 0;
    bool validation = false;
};

// Declares `irad merge`'s options, bound to `out`.
CLI::App* addMergeCommand(CLI::App& app, MergeOptions& out);

// `irad merge`, after parsing: 0 on success, 1 for a refused part or a failed resolve (one line
// naming the file); nothing is written unless the whole set merges.
int runMerge(const MergeOptions& options);

}  // namespace irad::cli
