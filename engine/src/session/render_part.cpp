// Sharded rendering (irad/shard.h): a shard's session renders its passes and its part is read
// back as it is; a sum of parts is uploaded again and resolved by the renderer's own resolve.
#include "session/render_part.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "irad_engine_version.h"
#include "render/part_images.h"
#include "session/render_session_impl.h"
#include "util/hex.h"

namespace irad {
namespace {

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

bool allFinite(const Image& image) {
    for (float v : image.rgba)
        if (!std::isfinite(v)) return false;
    return true;
}

}  // namespace

Result<Shard> parseShard(const std::string& text) {
    const std::string what = "--shard expects k/K with 0 <= k < K <= 1000000, got '" + text + "'";
    const size_t slash = text.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) return Status::failure(ErrorCode::InvalidSettings, what);
    auto parse = [](const std::string& digits, uint64_t& out) {
        if (digits.empty() || digits.size() > 7) return false;
        for (char c : digits)
            if (c < '0' || c > '9') return false;
        out = std::strtoull(digits.c_str(), nullptr, 10);
        return true;
    };
    uint64_t k = 0, n = 0;
    if (!parse(text.substr(0, slash), k) || !parse(text.substr(slash + 1), n) || n < 1 || n > 1000000 || k >= n)
        return Status::failure(ErrorCode::InvalidSettings, what);
    return Shard{uint32_t(k), uint32_t(n)};
}

std::string settingsText(const RenderSettings& s) {
    return "width=" + std::to_string(s.width) + " height=" + std::to_string(s.height) +
           " paths=" + std::to_string(s.paths) + " sampler=" + samplerName(s.sampler) +
           " seed=" + std::to_string(s.seed) + " max-bounces=" + std::to_string(s.maxBounces) +
           " max-vpls=" + std::to_string(s.maxVpls) + " clamp=" + number(s.clamp) +
           " clamp-kind=" + clampKindName(s.clampKind) + " shadow-res=" + std::to_string(s.shadowResolution) +
           " camera=" + std::to_string(s.camera) + " batch=" + std::to_string(s.vplsPerBatch) +
           " interleave=" + std::to_string(s.interleave) + " vpl-placement=" + placementName(s.placement) +
           " brdf=" + brdfModelName(s.brdf) + (s.shadowLevelsOfDetail ? "" : " shadow-lod=off") +
           (s.shadowNormals ? "" : " shadow-normals=off");
}

std::string hashText(const std::string& text) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
    return hex64(h);
}

std::string iradVersion() { return std::string(IRAD_VERSION) + "+" + IRAD_ENGINE_CODE_HASH; }

Result<RenderPart> renderPartOn(const VulkanContext& ctx, const Scene& scene, const RenderSettings& settings,
                                Shard shard, RenderStats* stats, const ProgressCallback& progress) {
    if (shard.count < 1 || shard.index >= shard.count)
        return Status::failure(ErrorCode::InvalidSettings, "shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                               " does not exist (0 <= k < K)");
    auto made = RenderSession::Impl::walkAndCreate(ctx, scene, settings, progress, &shard);
    if (!made) return made.status();
    RenderSession::Impl& m = **made;
    if (progress) progress("render", 0.0);
    if (Status s = m.renderPasses(m.passes, progress); !s) return s;

    RenderPart part;
    part.shard = shard;
    part.width = settings.width;
    part.height = settings.height;
    part.interleave = settings.interleave;
    part.passes = m.totalPasses;
    part.firstPass = m.firstPass;
    part.passCount = m.passes;
    part.vplCount = m.vplCount;
    part.totalVplCount = m.totalVplCount;
    part.vplSetHash = m.vplSetHash;
    for (int i = 0; i < 3; ++i) part.cameraPosition[i] = m.camera.position[i];
    part.pixelAngle = 2.0f * std::tan(0.5f * m.camera.yfov) / float(settings.height);
    const bool interleaved = settings.interleave > 1;
    if (m.passes == 0) {  // more shards than passes: nothing was rendered, the part is zero
        part.accumulation = Image(settings.width, settings.height);
        if (interleaved) part.emission = Image(settings.width, settings.height);
    } else {
        auto readback = PartReadback::create(ctx, m.shading->accumulation(), m.shading->emission(),
                                             {m.gbuffer->target(0), m.gbuffer->target(1), m.gbuffer->target(2),
                                              m.gbuffer->target(3)});
        if (!readback) return readback.status();
        auto accumulation = (*readback)->read(PartReadback::Accumulation);
        if (!accumulation) return accumulation.status();
        part.accumulation = std::move(*accumulation);
        if (interleaved) {
            auto emission = (*readback)->read(PartReadback::Emission);
            if (!emission) return emission.status();
            part.emission = std::move(*emission);
            if (m.rendersLastPass)
                for (PartReadback::Source t : {PartReadback::GPosition, PartReadback::GNormal, PartReadback::GAlbedo,
                                               PartReadback::GEmission}) {
                    auto target = (*readback)->read(t);
                    if (!target) return target.status();
                    part.gbuffer.push_back(std::move(*target));
                }
        }
        if (Status s = m.checkValidation(); !s) return s;
        if (!allFinite(part.accumulation) || (interleaved && !allFinite(part.emission)))
            return Status::failure(ErrorCode::Numerical, scene.source + ": the part came out with non-finite values (a numerical fault in "
                                                  "the renderer; please report it)");
    }
    const std::string text = settingsText(settings);
    part.identity["version"] = iradVersion();
    part.identity["settings"] = text;
    part.identity["settings-hash"] = hashText(text);
    part.identity["vpl-set"] = hex64(m.vplSetHash);
    part.identity["total-vpls"] = std::to_string(m.totalVplCount);
    part.identity["passes"] = std::to_string(m.totalPasses);
    part.identity["shards"] = std::to_string(shard.count);
    part.identity["size"] = std::to_string(settings.width) + "x" + std::to_string(settings.height);
    part.info["device"] = ctx.deviceName();
    part.info["scene"] = scene.source;
    if (stats) *stats = m.stats;
    return part;
}

Result<Image> resolvePartOn(const VulkanContext& ctx, const RenderPart& part) {
    const size_t values = size_t(part.width) * part.height * 4;
    if (part.width == 0 || part.height == 0 || part.accumulation.rgba.size() != values ||
        part.accumulation.width != part.width || part.accumulation.height != part.height)
        return Status::failure(ErrorCode::File, "part: its accumulation does not match its size");
    const bool interleaved = part.interleave > 1;
    if (interleaved && part.emission.rgba.size() != values)
        return Status::failure(ErrorCode::File, "part: interleaved, but without its emission image");
    if (interleaved && part.gbuffer.size() != 4)
        return Status::failure(ErrorCode::File, "part: interleaved, but without the G-buffer of the render's last pass; resolve the "
                               "sum of all of a render's parts");
    const VkImageUsageFlags storage = VK_IMAGE_USAGE_STORAGE_BIT;
    const VkImageUsageFlags sampled = VK_IMAGE_USAGE_SAMPLED_BIT;
    auto accumulation = uploadImage(ctx, part.accumulation, storage, VK_IMAGE_LAYOUT_GENERAL);
    if (!accumulation) return accumulation.status();
    // Without interleaving the resolve reads neither the emission nor the G-buffer; its
    // descriptors still need images.
    const Image placeholder(1, 1);
    auto emission = uploadImage(ctx, interleaved ? part.emission : placeholder, storage, VK_IMAGE_LAYOUT_GENERAL);
    if (!emission) return emission.status();
    std::vector<GpuImage> targets;
    for (size_t i = 0; i < 4; ++i) {
        auto t = uploadImage(ctx, interleaved ? part.gbuffer[i] : placeholder, sampled,
                             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
        if (!t) return t.status();
        targets.push_back(std::move(*t));
    }
    auto resolve = ResolvePass::create(ctx, *accumulation, *emission,
                                       {targets[0].view(), targets[1].view(), targets[2].view(), targets[3].view()},
                                       part.interleave);
    if (!resolve) return resolve.status();
    auto cmd = ctx.allocateCommandBuffer();
    if (!cmd) return cmd.status();
    // A complete render's resolve: scale passes / passes done = 1.
    Status s = ctx.recordAndSubmit(*cmd, [&](VkCommandBuffer c) {
        (*resolve)->record(c, 1.0f, glm::vec3(part.cameraPosition[0], part.cameraPosition[1], part.cameraPosition[2]),
                           part.pixelAngle);
    });
    vkFreeCommandBuffers(ctx.device(), ctx.commandPool(), 1, &*cmd);
    if (!s) return s;
    if (ctx.validationErrors() > 0)
        return Status::failure(ErrorCode::Vulkan, "Vulkan validation reported " + std::to_string(ctx.validationErrors()) +
                               " error(s); first: " + ctx.firstValidationError());
    if (uint32_t bad = (*resolve)->nonFiniteCount())
        return Status::failure(ErrorCode::Numerical, "merge: " + std::to_string(bad) + " pixels of the sum came out non-finite");
    return (*resolve)->image();
}

}  // namespace irad
