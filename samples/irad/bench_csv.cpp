#include "bench_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "irad/renderer.h"

namespace irad::cli {

const char* kBenchCsvHeader =
    "kind,factor,scene,scene_hash,sampler,paths,spp,width,height,shadow_res,clamp,max_bounces,seed,vpls,levels,"
    "walk_s,shadow_s,shading_s,resolve_s,total_s,relRMSE,relRMSE_lit,relMSE,mean_ratio_r,mean_ratio_g,mean_ratio_b,"
    "mean_ratio_lit_r,mean_ratio_lit_g,mean_ratio_lit_b,relRMSE_lit_vs_base,ref_spp,interleave,batch,"
    "visibility_relRMSE_lit";

namespace {

std::string quoted(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string num(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

std::vector<std::string> splitCsv(const std::string& line) {
    std::vector<std::string> fields(1);
    bool inQuotes = false;
    for (size_t i = 0; i < line.size(); ++i) {
        char c = line[i];
        if (inQuotes) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
            else if (c == '"') inQuotes = false;
            else fields.back() += c;
        } else if (c == '"') {
            inQuotes = true;
        } else if (c == ',') {
            fields.emplace_back();
        } else if (c != '\r') {
            fields.back() += c;
        }
    }
    return fields;
}

}  // namespace

std::string csvLine(const BenchRow& r) {
    std::string s = r.kind + "," + r.factor + "," + quoted(r.scene) + "," + r.sceneHash + "," + r.sampler + "," +
                    std::to_string(r.paths) + "," + std::to_string(r.spp) + "," + std::to_string(r.width) + "," +
                    std::to_string(r.height) + "," + std::to_string(r.shadowRes) + "," + num(r.clamp) + "," +
                    std::to_string(r.maxBounces) + "," + std::to_string(r.seed) + "," + std::to_string(r.vpls) + "," +
                    std::to_string(r.levels);
    for (double v : {r.walkS, r.shadowS, r.shadingS, r.resolveS, r.totalS, r.relRmse, r.relRmseLit, r.relMse,
                     r.meanRatio[0], r.meanRatio[1], r.meanRatio[2], r.meanRatioLit[0], r.meanRatioLit[1],
                     r.meanRatioLit[2]})
        s += "," + num(v);
    s += "," + (r.relRmseLitVsBase ? num(*r.relRmseLitVsBase) : std::string());
    s += "," + std::to_string(r.refSpp);
    s += "," + std::to_string(r.interleave);
    s += "," + std::to_string(r.batch);
    s += "," + (r.visibilityRelRmseLit ? num(*r.visibilityRelRmseLit) : std::string());
    return s;
}

Status writeBenchCsv(const std::vector<BenchRow>& rows, const std::string& path) {
    std::string temporary = path + ".tmp";
    {
        std::ofstream out(temporary);
        if (!out) return Status::failure(path + ": cannot create file: " + std::strerror(errno));
        out << kBenchCsvHeader << "\n";
        for (const BenchRow& r : rows) out << csvLine(r) << "\n";
        out.flush();
        if (!out) {
            std::remove(temporary.c_str());
            return Status::failure(path + ": cannot write file");
        }
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        std::remove(temporary.c_str());
        return Status::failure(path + ": cannot replace file: " + std::strerror(errno));
    }
    return {};
}

Result<std::vector<BenchRow>> readBenchCsv(const std::string& path) {
    std::ifstream in(path);
    if (!in) return Status::failure(path + ": cannot open file: " + std::strerror(errno));
    std::string line;
    if (!std::getline(in, line)) return Status::failure(path + ": empty file, expected the bench CSV header");
    std::vector<std::string> header = splitCsv(line);
    std::map<std::string, size_t> column;
    for (size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
    const char* required[] = {"kind", "sampler", "paths", "width", "height", "total_s", "relRMSE_lit"};
    for (const char* name : required)
        if (!column.count(name)) return Status::failure(path + ": the header has no '" + name + "' column");

    std::vector<BenchRow> rows;
    for (int lineNo = 2; std::getline(in, line); ++lineNo) {
        if (line.empty() || line == "\r") continue;
        std::vector<std::string> f = splitCsv(line);
        std::string problem;
        auto text = [&](const char* name, std::string& out) {
            auto c = column.find(name);
            if (c != column.end() && c->second < f.size()) out = f[c->second];
        };
        auto number = [&](const char* name, double& out, bool required) {
            auto c = column.find(name);
            if (c == column.end() || c->second >= f.size() || f[c->second].empty()) {
                if (required && problem.empty()) problem = std::string("no value in column '") + name + "'";
                return;
            }
            char* end = nullptr;
            errno = 0;
            double v = std::strtod(f[c->second].c_str(), &end);
            if (errno || *end != '\0' || !std::isfinite(v)) {
                if (problem.empty()) problem = std::string("column '") + name + "': '" + f[c->second] + "' is not a finite number";
                return;
            }
            out = v;
        };
        BenchRow r;
        double paths = 0, spp = 0, width = 0, height = 0, shadowRes = 0, maxBounces = -1, seed = 0, vpls = 0,
               levels = 0, refSpp = 0, vsBase = NAN, visibility = NAN, interleave = 1,
               batch = RenderSettings{}.vplsPerBatch;
        text("kind", r.kind);
        text("factor", r.factor);
        text("scene", r.scene);
        text("scene_hash", r.sceneHash);
        text("sampler", r.sampler);
        number("paths", paths, true);
        number("spp", spp, false);
        number("width", width, true);
        number("height", height, true);
        number("shadow_res", shadowRes, false);
        number("clamp", r.clamp, false);
        number("max_bounces", maxBounces, false);
        number("seed", seed, false);
        number("vpls", vpls, false);
        number("levels", levels, false);
        number("walk_s", r.walkS, false);
        number("shadow_s", r.shadowS, false);
        number("shading_s", r.shadingS, false);
        number("resolve_s", r.resolveS, false);
        number("total_s", r.totalS, true);
        number("relRMSE", r.relRmse, false);
        number("relRMSE_lit", r.relRmseLit, true);
        number("relMSE", r.relMse, false);
        const char* ratio[] = {"mean_ratio_r", "mean_ratio_g", "mean_ratio_b"};
        const char* ratioLit[] = {"mean_ratio_lit_r", "mean_ratio_lit_g", "mean_ratio_lit_b"};
        for (int c = 0; c < 3; ++c) {
            number(ratio[c], r.meanRatio[c], false);
            number(ratioLit[c], r.meanRatioLit[c], false);
        }
        number("relRMSE_lit_vs_base", vsBase, false);
        number("ref_spp", refSpp, false);
        number("interleave", interleave, false);
        number("batch", batch, false);
        number("visibility_relRMSE_lit", visibility, false);
        if (problem.empty() && (paths < 0 || width < 1 || height < 1 || shadowRes < 0))
            problem = "negative count or empty image size";
        if (problem.empty() && !(interleave >= 1 && interleave <= 4 && interleave == std::floor(interleave)))
            problem = "column 'interleave': expected 1 .. 4";
        if (problem.empty() && !(batch >= 1 && batch <= 4096 && batch == std::floor(batch)))
            problem = "column 'batch': expected 1 .. 4096";
        if (!problem.empty()) return Status::failure(path + ":" + std::to_string(lineNo) + ": " + problem);
        r.paths = uint64_t(paths);
        r.spp = uint64_t(spp);
        r.width = uint32_t(width);
        r.height = uint32_t(height);
        r.shadowRes = uint32_t(shadowRes);
        r.maxBounces = int(maxBounces);
        r.seed = uint64_t(seed);
        r.vpls = uint64_t(vpls);
        r.levels = int(levels);
        r.refSpp = uint64_t(refSpp);
        r.interleave = uint32_t(interleave);
        r.batch = uint32_t(batch);
        if (!std::isnan(vsBase)) r.relRmseLitVsBase = vsBase;
        if (!std::isnan(visibility)) r.visibilityRelRmseLit = visibility;
        rows.push_back(r);
    }
    return rows;
}

TargetChoice cheapestMeeting(const std::vector<BenchRow>& rows, double target, uint32_t width, uint32_t height,
                             const std::string& scene) {
    TargetChoice choice;
    for (size_t i = 0; i < rows.size(); ++i) {
        const BenchRow& r = rows[i];
        if (r.kind != "irad" || r.width != width || r.height != height) continue;
        if (!scene.empty() && r.scene != scene) continue;
        ++choice.candidates;
        if (!choice.best || r.relRmseLit < rows[*choice.best].relRmseLit) choice.best = i;
        if (!(r.relRmseLit <= target)) continue;
        if (!choice.found) {
            choice.found = true;
            choice.index = i;
            continue;
        }
        const BenchRow& c = rows[choice.index];
        if (r.totalS < c.totalS || (r.totalS == c.totalS && r.relRmseLit < c.relRmseLit)) choice.index = i;
    }
    return choice;
}

void largestSize(const std::vector<BenchRow>& rows, uint32_t& width, uint32_t& height) {
    width = height = 0;
    for (const BenchRow& r : rows)
        if (r.kind == "irad" && uint64_t(r.width) * r.height > uint64_t(width) * height) width = r.width, height = r.height;
}

std::string describeSettings(const BenchRow& r) {
    std::ostringstream s;
    s << r.sampler << " N=" << r.paths << " shadow-res " << r.shadowRes << " clamp " << num(r.clamp);
    if (r.maxBounces >= 0) s << " max-bounces " << r.maxBounces;
    if (r.seed != 0) s << " seed " << r.seed;
    if (r.interleave > 1) s << " interleave " << r.interleave;
    if (r.batch != RenderSettings{}.vplsPerBatch) s << " batch " << r.batch;
    s << " at " << r.width << "x" << r.height;
    return s.str();
}

std::string renderOptions(const BenchRow& r) {
    std::ostringstream s;
    s << "--width " << r.width << " --height " << r.height << " --paths " << r.paths << " --sampler " << r.sampler
      << " --shadow-res " << r.shadowRes << " --clamp " << num(r.clamp);
    if (r.maxBounces >= 0) s << " --max-bounces " << r.maxBounces;
    if (r.seed != 0) s << " --seed " << r.seed;
    if (r.interleave > 1) s << " --interleave " << r.interleave;
    if (r.batch != RenderSettings{}.vplsPerBatch) s << " --batch " << r.batch;
    return s.str();
}

}  // namespace irad::cli
