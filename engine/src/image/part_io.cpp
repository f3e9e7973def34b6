// A shard's part as an OpenEXR file (irad/shard.h), and the checks and the sum of a merge.
// OpenEXR reports errors by throwing; every call into it sits inside a try block.
#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfVersion.h>

#include "irad/shard.h"
#include "util/hex.h"

namespace irad {
namespace {

constexpr const char* kFormat = "1";  // irad.part-format: what this file layout is
constexpr const char* kGBufferNames[4] = {"position", "normal", "albedo", "emission"};
constexpr const char* kRgba[4] = {"R", "G", "B", "A"};

std::string oneLine(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

std::string floatText(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", double(v));
    return buf;
}

// The layers of a part, in file and hash order: "" (the accumulation), "emission.", "gbuffer.<t>.".
struct Layer {
    std::string prefix;
    Image* image;
};

std::vector<Layer> layersOf(RenderPart& part) {
    std::vector<Layer> layers{{"", &part.accumulation}};
    if (!part.emission.rgba.empty()) layers.push_back({"emission.", &part.emission});
    for (size_t i = 0; i < part.gbuffer.size() && i < 4; ++i)
        layers.push_back({std::string("gbuffer.") + kGBufferNames[i] + ".", &part.gbuffer[i]});
    return layers;
}

// 64-bit words mixed FNV-style, then finalised: equal for equal float bits in the same layers.
uint64_t dataHash(RenderPart& part) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (const Layer& l : layersOf(part)) {
        const std::vector<float>& v = l.image->rgba;
        for (char c : l.prefix) h = (h ^ uint8_t(c)) * 0x100000001b3ULL;
        size_t i = 0;
        for (; i + 1 < v.size(); i += 2) {
            uint64_t w;
            std::memcpy(&w, &v[i], 8);
            h = (h ^ w) * 0x100000001b3ULL;
            h ^= h >> 29;
        }
        if (i < v.size()) {
            uint32_t w;
            std::memcpy(&w, &v[i], 4);
            h = (h ^ w) * 0x100000001b3ULL;
        }
        h = (h ^ v.size()) * 0x100000001b3ULL;
    }
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    return h;
}

Imf::FrameBuffer frameBufferFor(const std::vector<Layer>& layers, const Imath::Box2i& window, uint32_t width) {
    Imf::FrameBuffer fb;
    const size_t xStride = 4 * sizeof(float), yStride = xStride * width;
    for (const Layer& l : layers)
        for (int c = 0; c < 4; ++c)
            fb.insert(l.prefix + kRgba[c],
                      Imf::Slice::Make(Imf::FLOAT, l.image->rgba.data() + c, window, xStride, yStride, 1, 1, 0.0));
    return fb;
}

Status failure(const std::string& path, const std::string& what) { return Status::failure(ErrorCode::File, path + ": " + what); }

bool parseU64(const std::string& text, uint64_t& out) {
    if (text.empty() || text.size() > 20) return false;
    for (char c : text)
        if (c < '0' || c > '9') return false;
    errno = 0;
    out = std::strtoull(text.c_str(), nullptr, 10);
    return errno == 0;
}

bool parseFloatText(const std::string& text, float& out) {
    if (text.empty()) return false;
    char* end = nullptr;
    errno = 0;
    out = std::strtof(text.c_str(), &end);
    return errno == 0 && *end == '\0' && std::isfinite(out);
}

// "paths=512" against "paths=256": the first setting that differs, for the message.
std::string firstDifference(const std::string& here, const std::string& there) {
    std::istringstream a(here), b(there);
    std::string x, y;
    while (true) {
        bool ha = bool(a >> x), hb = bool(b >> y);
        if (!ha && !hb) return {};
        if (!ha || !hb || x != y) return (ha ? x : "(nothing)") + " here, " + (hb ? y : "(nothing)") + " there";
    }
}

}  // namespace

Status writePart(const RenderPart& constPart, const std::string& path) {
    RenderPart& part = const_cast<RenderPart&>(constPart);  // OpenEXR's frame buffer takes non-const pointers
    const size_t values = size_t(part.width) * part.height * 4;
    for (const Layer& l : layersOf(part))
        if (l.image->rgba.size() != values || l.image->width != part.width || l.image->height != part.height)
            return failure(path, "part image '" + l.prefix + "' does not match the part's size");
    if (values == 0) return failure(path, "part has no pixels");
    const std::string temporary = path + ".tmp-" + std::to_string(getpid());
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) return failure(path, std::string("cannot create file: ") + std::strerror(errno));
    try {
        Imf::Header header(int(part.width), int(part.height));
        header.compression() = Imf::ZIP_COMPRESSION;
        const std::vector<Layer> layers = layersOf(part);
        for (const Layer& l : layers)
            for (const char* c : kRgba) header.channels().insert(l.prefix + c, Imf::Channel(Imf::FLOAT));
        auto put = [&header](const std::string& name, const std::string& value) {
            header.insert("irad." + name, Imf::StringAttribute(value));
        };
        put("part-format", kFormat);
        put("shard", std::to_string(part.shard.index) + "/" + std::to_string(part.shard.count));
        put("vpls", std::to_string(part.vplCount));
        put("render-vpls", std::to_string(part.totalVplCount));
        put("render-passes", std::to_string(part.passes));
        put("first-pass", std::to_string(part.firstPass));
        put("pass-count", std::to_string(part.passCount));
        put("interleave", std::to_string(part.interleave));
        put("vpl-set-hash", hex64(part.vplSetHash));
        put("camera", floatText(part.cameraPosition[0]) + " " + floatText(part.cameraPosition[1]) + " " +
                          floatText(part.cameraPosition[2]));
        put("pixel-angle", floatText(part.pixelAngle));
        put("data-hash", hex64(dataHash(part)));
        for (const auto& [k, v] : part.identity) put("id." + k, v);
        for (const auto& [k, v] : part.info) put("info." + k, v);
        Imf::StdOFStream exrStream(stream, path.c_str());
        Imf::OutputFile file(exrStream, header);
        file.setFrameBuffer(frameBufferFor(layers, header.dataWindow(), part.width));
        file.writePixels(int(part.height));
    } catch (const std::exception& e) {
        stream.close();
        std::remove(temporary.c_str());
        return failure(path, oneLine(e.what()));
    }
    stream.close();
    if (!stream) {
        std::remove(temporary.c_str());
        return failure(path, "cannot write file");
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        std::remove(temporary.c_str());
        return failure(path, "cannot replace file: " + why);
    }
    return {};
}

namespace {

Result<RenderPart> readPartFile(const std::string& path, bool pixels) {
    std::ifstream stream(path, std::ios::binary);
    if (!stream) {
        if (errno == ENOENT) return failure(path, "no such file");
        return failure(path, std::string("cannot open file: ") + std::strerror(errno));
    }
    char magic[4] = {};
    if (!stream.read(magic, sizeof magic) || !Imf::isImfMagic(magic)) return failure(path, "not an OpenEXR file");
    stream.seekg(0);
    RenderPart part;
    try {
        Imf::StdIFStream exrStream(stream, path.c_str());
        Imf::InputFile file(exrStream);
        const Imf::Header& header = file.header();
        std::map<std::string, std::string> attrs;
        for (auto it = header.begin(); it != header.end(); ++it) {
            const std::string name = it.name();
            if (name.rfind("irad.", 0) != 0) continue;
            const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute());
            if (!s) return failure(path, "header attribute " + name + " is not a string");
            attrs[name.substr(5)] = s->value();
        }
        if (!attrs.count("part-format"))
            return failure(path, "not a part of a sharded render (no irad.part-format attribute; render parts with "
                                 "'irad render --shard k/K')");
        if (attrs["part-format"] != kFormat)
            return failure(path, "part format " + attrs["part-format"] + ", this irad reads format " + kFormat);
        auto need = [&](const char* key) -> Result<std::string> {
            auto it = attrs.find(key);
            if (it == attrs.end()) return failure(path, std::string("part header lacks irad.") + key);
            return it->second;
        };
        uint64_t n = 0;
        auto number = [&](const char* key, uint64_t max) -> Status {
            auto v = need(key);
            if (!v) return v.status();
            if (!parseU64(*v, n) || n > max) return failure(path, std::string("irad.") + key + " '" + *v + "' is not a count");
            return {};
        };
        auto shardText = need("shard");
        if (!shardText) return shardText.status();
        auto shard = parseShard(*shardText);
        if (!shard) return failure(path, "irad.shard '" + *shardText + "' is not k/K");
        part.shard = *shard;
        if (Status s = number("vpls", UINT64_MAX); !s) return s;
        part.vplCount = n;
        if (Status s = number("render-vpls", UINT64_MAX); !s) return s;
        part.totalVplCount = n;
        if (Status s = number("render-passes", UINT32_MAX); !s) return s;
        part.passes = uint32_t(n);
        if (Status s = number("first-pass", UINT32_MAX); !s) return s;
        part.firstPass = uint32_t(n);
        if (Status s = number("pass-count", UINT32_MAX); !s) return s;
        part.passCount = uint32_t(n);
        if (Status s = number("interleave", 4); !s) return s;
        part.interleave = uint32_t(std::max<uint64_t>(1, n));
        auto vplSet = need("vpl-set-hash");
        if (!vplSet) return vplSet.status();
        part.vplSetHash = std::strtoull(vplSet->c_str(), nullptr, 16);
        auto camera = need("camera");
        if (!camera) return camera.status();
        {
            std::istringstream in(*camera);
            std::string c[3];
            in >> c[0] >> c[1] >> c[2];
            for (int i = 0; i < 3; ++i)
                if (!parseFloatText(c[i], part.cameraPosition[i])) return failure(path, "irad.camera '" + *camera + "' is not a position");
        }
        auto angle = need("pixel-angle");
        if (!angle) return angle.status();
        if (!parseFloatText(*angle, part.pixelAngle)) return failure(path, "irad.pixel-angle '" + *angle + "' is not a number");
        auto hash = need("data-hash");
        if (!hash) return hash.status();
        for (const auto& [k, v] : attrs) {
            if (k.rfind("id.", 0) == 0) part.identity[k.substr(3)] = v;
            if (k.rfind("info.", 0) == 0) part.info[k.substr(5)] = v;
        }

        const Imath::Box2i window = header.dataWindow();
        const int64_t width = int64_t(window.max.x) - window.min.x + 1;
        const int64_t height = int64_t(window.max.y) - window.min.y + 1;
        if (window.min.x != 0 || window.min.y != 0 || width > 65536 || height > 65536)
            return failure(path, "data window is not an irad part's");
        part.width = uint32_t(width);
        part.height = uint32_t(height);
        const Imf::ChannelList& channels = header.channels();
        auto hasLayer = [&](const std::string& prefix) {
            for (const char* c : kRgba)
                if (!channels.findChannel(prefix + c)) return false;
            return true;
        };
        if (!hasLayer("")) return failure(path, "part lacks its accumulation channels R, G, B, A");
        part.accumulation = Image(part.width, part.height);
        if (hasLayer("emission.")) part.emission = Image(part.width, part.height);
        if (part.interleave > 1 && part.emission.rgba.empty())
            return failure(path, "interleaved part lacks its emission channels");
        for (const char* t : kGBufferNames)
            if (hasLayer(std::string("gbuffer.") + t + ".")) part.gbuffer.emplace_back(part.width, part.height);
        if (!part.gbuffer.empty() && part.gbuffer.size() != 4)
            return failure(path, "part has only " + std::to_string(part.gbuffer.size()) + " of the 4 G-buffer targets");
        if (!pixels) {
            part.accumulation = Image();
            part.emission = Image();
            for (Image& g : part.gbuffer) g = Image();
            return part;
        }
        const std::vector<Layer> layers = layersOf(part);
        file.setFrameBuffer(frameBufferFor(layers, window, part.width));
        file.readPixels(window.min.y, window.max.y);
        if (hex64(dataHash(part)) != *hash)
            return failure(path, "pixel data do not match the part's data hash (the file is corrupt)");
    } catch (const std::exception& e) {  // Iex::BaseExc: truncated or damaged files; std::bad_alloc
        return failure(path, oneLine(e.what()));
    }
    return part;
}

}  // namespace

Result<RenderPart> readPart(const std::string& path) { return readPartFile(path, true); }
Result<RenderPart> readPartHeader(const std::string& path) { return readPartFile(path, false); }

namespace {

// Everything of a part but its images.
RenderPart headerOf(const RenderPart& p) {
    RenderPart h;
    h.shard = p.shard;
    h.width = p.width;
    h.height = p.height;
    h.interleave = p.interleave;
    h.passes = p.passes;
    h.firstPass = p.firstPass;
    h.passCount = p.passCount;
    h.vplCount = p.vplCount;
    h.totalVplCount = p.totalVplCount;
    h.vplSetHash = p.vplSetHash;
    std::copy(p.cameraPosition, p.cameraPosition + 3, h.cameraPosition);
    h.pixelAngle = p.pixelAngle;
    h.identity = p.identity;
    h.info = p.info;
    return h;
}

}  // namespace

struct PartSum::State {
    bool started = false;
    RenderPart first;  // the first part's numbers and identity; its images are not kept
    std::string firstPath;
    std::vector<int> seen;  // per shard: the index of the part that brought it, -1 none yet
    std::vector<std::string> paths;
    uint64_t vpls = 0, passes = 0;
    int gbufferPart = -1;
    std::vector<Image> gbuffer;
    std::vector<double> accumulation, emission;
};

PartSum::PartSum() : state_(std::make_unique<State>()) {}
PartSum::~PartSum() = default;
size_t PartSum::partsAdded() const { return state_->paths.size(); }

Status PartSum::add(const RenderPart& p, const std::string& path) {
    State& st = *state_;
    const size_t values = size_t(p.width) * p.height * 4;
    if (values == 0 || p.accumulation.rgba.size() != values || (p.interleave > 1 && p.emission.rgba.size() != values) ||
        (!p.gbuffer.empty() && p.gbuffer.size() != 4))
        return Status::failure(ErrorCode::File, path + ": its images do not match its size");
    for (const Image& g : p.gbuffer)
        if (g.rgba.size() != values) return Status::failure(ErrorCode::File, path + ": its images do not match its size");
    if (!st.started) {
        st.started = true;
        st.first = headerOf(p);
        st.firstPath = path;
        st.seen.assign(p.shard.count, -1);
        st.accumulation.assign(values, 0.0);
        if (p.interleave > 1) st.emission.assign(values, 0.0);
    }
    const RenderPart& first = st.first;
    const uint32_t shards = first.shard.count;
    // Another render: any identity entry that differs (or is missing on one side), the causes
    // before what follows from them (another scene also has other VPLs and passes).
    std::vector<std::string> keys{"version", "scene-hash", "settings", "settings-hash", "shards", "size", "vpl-set"};
    for (const auto* m : {&first.identity, &p.identity})
        for (const auto& entry : *m)
            if (std::find(keys.begin(), keys.end(), entry.first) == keys.end()) keys.push_back(entry.first);
    for (const std::string& key : keys) {
        auto here = p.identity.find(key), there = first.identity.find(key);
        const std::string a = here == p.identity.end() ? "(none)" : here->second;
        const std::string b = there == first.identity.end() ? "(none)" : there->second;
        if (a == b) continue;
        std::string why = key == "settings"     ? "other settings (" + firstDifference(a, b) + ")"
                          : key == "scene-hash" ? "another scene (content hash " + a + ", not " + b + ")"
                          : key == "vpl-set"    ? "another walk (VPL set hash " + a + ", not " + b +
                                                   "): the same settings gave other VPLs (another build or machine?)"
                          : key == "version"    ? "another irad build (" + a + ", not " + b + ")"
                                                : key + " " + a + ", not " + b;
        return Status::failure(ErrorCode::InvalidSettings, path + ": not a part of the render " + st.firstPath + " belongs to: " + why);
    }
    if (p.shard.count != shards)
        return Status::failure(ErrorCode::InvalidSettings, path + ": shard " + std::to_string(p.shard.index) + "/" + std::to_string(p.shard.count) +
                               ", but " + st.firstPath + " is one of " + std::to_string(shards));
    if (st.seen[p.shard.index] >= 0)
        return Status::failure(ErrorCode::InvalidSettings, path + ": shard " + std::to_string(p.shard.index) + "/" + std::to_string(shards) +
                               " again (also " + st.paths[size_t(st.seen[p.shard.index])] + ")");
    const uint64_t f = uint64_t(p.passes) * p.shard.index / shards;
    const uint64_t e = uint64_t(p.passes) * (p.shard.index + 1) / shards;
    if (p.passes != first.passes || p.firstPass != f || p.passCount != e - f || p.width != first.width ||
        p.height != first.height || p.interleave != first.interleave || p.totalVplCount != first.totalVplCount ||
        p.vplSetHash != first.vplSetHash)
        return Status::failure(ErrorCode::InvalidSettings, path + ": its passes, size or counts do not fit shard " + std::to_string(p.shard.index) +
                               "/" + std::to_string(shards) + " of " + st.firstPath + "'s render");
    if (!p.gbuffer.empty()) {
        if (st.gbufferPart >= 0)
            return Status::failure(ErrorCode::InvalidSettings, path + ": carries the G-buffer of the render's last pass, as " +
                                   st.paths[size_t(st.gbufferPart)] + " does (only one part can)");
        st.gbufferPart = int(st.paths.size());
        st.gbuffer = p.gbuffer;
    }
    st.seen[p.shard.index] = int(st.paths.size());
    st.paths.push_back(path);
    st.vpls += p.vplCount;
    st.passes += p.passCount;
    for (size_t j = 0; j < values; ++j) st.accumulation[j] += double(p.accumulation.rgba[j]);
    if (p.interleave > 1)
        for (size_t j = 0; j < values; ++j) st.emission[j] += double(p.emission.rgba[j]);
    return {};
}

Result<RenderPart> PartSum::result() const {
    const State& st = *state_;
    if (!st.started) return Status::failure(ErrorCode::InvalidSettings, "merge: no parts given");
    const RenderPart& first = st.first;
    const uint32_t shards = first.shard.count;
    std::vector<uint32_t> missing;
    for (uint32_t k = 0; k < shards; ++k)
        if (st.seen[k] < 0) missing.push_back(k);
    if (!missing.empty()) {
        std::string list;
        for (size_t j = 0; j < missing.size() && j < 8; ++j) list += (j ? ", " : "") + std::to_string(missing[j]);
        if (missing.size() > 8) list += ", ...";
        return Status::failure(ErrorCode::InvalidSettings, st.firstPath + ": its render has " + std::to_string(shards) + " shards and " +
                               std::to_string(missing.size()) + " of them " + (missing.size() == 1 ? "is" : "are") +
                               " missing (shard " + list + "); " + std::to_string(st.paths.size()) + " parts given");
    }
    if (st.vpls != first.totalVplCount || st.passes != first.passes)
        return Status::failure(ErrorCode::InvalidSettings, st.firstPath + ": the parts hold " + std::to_string(st.vpls) + " VPLs in " +
                               std::to_string(st.passes) + " passes, their render " +
                               std::to_string(first.totalVplCount) + " in " + std::to_string(first.passes));
    if (first.interleave > 1 && st.gbufferPart < 0)
        return Status::failure(ErrorCode::InvalidSettings, st.firstPath + ": interleaved render, but no part carries the G-buffer its resolve reads");
    RenderPart sum = first;
    sum.shard = Shard{0, 1};
    sum.firstPass = 0;
    sum.passCount = first.passes;
    sum.vplCount = st.vpls;
    auto toImage = [&](const std::vector<double>& v) {
        Image out(first.width, first.height);
        for (size_t j = 0; j < v.size(); ++j) out.rgba[j] = float(v[j]);
        return out;
    };
    sum.accumulation = toImage(st.accumulation);
    if (first.interleave > 1) {
        sum.emission = toImage(st.emission);
        sum.gbuffer = st.gbuffer;
    }
    return sum;
}

}  // namespace irad
