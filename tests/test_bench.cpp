// The measuring tools of the CLI: `irad compare` on synthetic images with known figures, the
// reference cache, `irad bench` on a tiny sweep (a well-formed CSV, plot and summary), and
// `--target-error` choosing from a hand-written CSV. Benchmarks themselves are not tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "irad/image.h"
#include "test_support.h"

using irad::test::CommandResult;
using irad::test::iradBinary;
using irad::test::outputPath;
using irad::test::fileExists;
using irad::test::runCommand;

namespace {

// Each test gets its own cache directory, emptied first, so no test reads another's entries
// or the user's cache.
std::string freshCache(const std::string& name) {
    std::string dir = outputPath(name);
    runCommand("rm -rf '" + dir + "'");
    return dir;
}

CommandResult irad(const std::string& args, const std::string& cacheDir = outputPath("bench_cache_unused")) {
    return runCommand("IRAD_CACHE_DIR='" + cacheDir + "' " + iradBinary() + " " + args);
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> splitLines(const std::string& text) {
    std::vector<std::string> lines;
    std::stringstream s(text);
    for (std::string line; std::getline(s, line);)
        if (!line.empty()) lines.push_back(line);
    return lines;
}

std::vector<std::string> splitCommas(const std::string& line) {
    std::vector<std::string> f(1);
    for (char c : line) {
        if (c == ',') f.emplace_back();
        else f.back() += c;
    }
    return f;
}

// "name value..." lines of `irad compare`.
std::map<std::string, std::vector<double>> parseCompare(const std::string& out) {
    std::map<std::string, std::vector<double>> m;
    for (const std::string& line : splitLines(out)) {
        std::stringstream s(line);
        std::string name, word;
        s >> name;
        while (s >> word) {
            if (word == "at") continue;
            m[name].push_back(std::strtod(word.c_str(), nullptr));
        }
    }
    return m;
}

// A PNG file: the signature, then IHDR with the expected size, and IEND at the end.
void expectPng(const std::string& path, uint32_t width, uint32_t height) {
    std::string png = readFile(path);
    ASSERT_GT(png.size(), 8u + 25u + 12u) << path;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
    EXPECT_EQ(png.substr(12, 4), "IHDR") << path;
    auto be32 = [&](size_t at) {
        return uint32_t(uint8_t(png[at])) << 24 | uint32_t(uint8_t(png[at + 1])) << 16 |
               uint32_t(uint8_t(png[at + 2])) << 8 | uint32_t(uint8_t(png[at + 3]));
    };
    EXPECT_EQ(be32(16), width) << path;
    EXPECT_EQ(be32(20), height) << path;
    EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND") << path;
}

irad::Image constantImage(uint32_t w, uint32_t h, float v) {
    irad::Image image(w, h);
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        for (int c = 0; c < 3; ++c) image.rgba[p * 4 + c] = v;
        image.rgba[p * 4 + 3] = 1.0f;
    }
    return image;
}

TEST(CompareCli, KnownFiguresOnSyntheticImages) {
    // Reference 2 everywhere; the image is 2.2 everywhere but pixel (3, 5), which is 3.
    irad::Image reference = constantImage(8, 8, 2.0f), image = constantImage(8, 8, 2.2f);
    for (int c = 0; c < 3; ++c) image.pixel(3, 5)[c] = 3.0f;
    std::string ref = outputPath("compare_ref.exr"), img = outputPath("compare_img.exr"),
                err = outputPath("compare_err.png");
    ASSERT_TRUE(irad::writeExr(reference, ref).ok());
    ASSERT_TRUE(irad::writeExr(image, img).ok());
    std::remove(err.c_str());
    CommandResult r = irad("compare " + img + " " + ref + " --error-image " + err);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    ASSERT_EQ(r.output.rfind("relRMSE ", 0), 0u) << r.output;  // conventions.md §4: the first line
    auto m = parseCompare(r.output);
    // 63 pixels off by 0.2, one by 1.0, in every channel.
    double mse = (63 * 0.04 + 1.0) / 64;
    double rel = std::sqrt(mse) / 2.0;
    EXPECT_NEAR(m["relRMSE"].at(0), rel, 1e-5);
    EXPECT_NEAR(m["relRMSE_lit"].at(0), rel, 1e-5);  // nothing is brighter than 4x the 95th percentile
    double relMse = (63 * 0.04 / (4 + 0.04) + 1.0 / (4 + 0.04)) / 64;
    EXPECT_NEAR(m["relMSE"].at(0), relMse, 1e-5);
    double ratio = (63 * 2.2 + 3.0) / 64 / 2.0;
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(m["mean_ratio"].at(c), ratio, 1e-5);
        EXPECT_NEAR(m["mean_ratio_lit"].at(c), ratio, 1e-5);
    }
    ASSERT_EQ(m["max_abs_error"].size(), 3u);
    EXPECT_NEAR(m["max_abs_error"][0], 1.0, 1e-6);
    EXPECT_EQ(m["max_abs_error"][1], 3);
    EXPECT_EQ(m["max_abs_error"][2], 5);
    expectPng(err, 8, 8);
}

TEST(CompareCli, SizeMismatchIsAOneLineError) {
    std::string a = outputPath("compare_a.exr"), b = outputPath("compare_b.exr");
    ASSERT_TRUE(irad::writeExr(constantImage(4, 4, 1.0f), a).ok());
    ASSERT_TRUE(irad::writeExr(constantImage(4, 5, 1.0f), b).ok());
    CommandResult r = irad("compare " + a + " " + b);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_EQ(r.output.rfind("irad: ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find("4x4"), std::string::npos) << r.output;
}

TEST(ReferenceCache, SecondIdenticalRequestIsACacheHit) {
    std::string cache = freshCache("refcache_cache");
    std::string a = outputPath("refcache_a.exr"), b = outputPath("refcache_b.exr");
    const std::string args = "reference --width 12 --height 10 --spp 4 -o ";
    CommandResult first = irad(args + a, cache);
    ASSERT_EQ(first.exitCode, 0) << first.output;
    EXPECT_NE(first.output.find("reference: cached " + cache + "/reference-cornell-box-12x10-4spp-"), std::string::npos)
        << first.output;
    CommandResult second = irad(args + b, cache);
    ASSERT_EQ(second.exitCode, 0) << second.output;
    EXPECT_NE(second.output.find("reference: cache hit " + cache + "/reference-cornell-box-12x10-4spp-"),
              std::string::npos)
        << second.output;
    EXPECT_EQ(readFile(a).size(), readFile(b).size());
    auto ia = irad::readExr(a), ib = irad::readExr(b);
    ASSERT_TRUE(ia.ok() && ib.ok());
    EXPECT_EQ(ia->rgba, ib->rgba);
    // Another spp, seed or size is another key.
    CommandResult other = irad("reference --width 12 --height 10 --spp 4 --seed 3 -o " + b, cache);
    ASSERT_EQ(other.exitCode, 0) << other.output;
    EXPECT_EQ(other.output.find("cache hit"), std::string::npos) << other.output;
    // --no-cache neither reads nor writes.
    CommandResult none = irad(args + b + " --no-cache", cache);
    ASSERT_EQ(none.exitCode, 0) << none.output;
    EXPECT_EQ(none.output.find("reference: cache"), std::string::npos) << none.output;
}

const char* kExpectedHeader =
    "kind,factor,scene,scene_hash,sampler,paths,spp,width,height,shadow_res,clamp,max_bounces,seed,vpls,levels,"
    "walk_s,shadow_s,shading_s,resolve_s,total_s,relRMSE,relRMSE_lit,relMSE,mean_ratio_r,mean_ratio_g,mean_ratio_b,"
    "mean_ratio_lit_r,mean_ratio_lit_g,mean_ratio_lit_b,relRMSE_lit_vs_base,ref_spp,interleave,batch,"
    "visibility_relRMSE_lit";

TEST(Bench, TinySweepWritesWellFormedCsvPlotAndSummary) {
    std::string cache = freshCache("bench_tiny_cache"), dir = outputPath("bench_tiny");
    runCommand("rm -rf '" + dir + "'");
    const std::string args = "bench -o " + dir +
                             " --width 16 --height 16 --samplers halton --min-paths 4 --max-paths 16 --ref-spp 16"
                             " --pt-max-spp 2 --max-seconds 1000 --base-paths 8 --floor-paths 0"
                             " --shadow-res-values 32 --clamp-values none --sizes 2 --interleave-values 2";
    CommandResult r = irad(args, cache);
    ASSERT_EQ(r.exitCode, 0) << r.output;

    std::vector<std::string> lines = splitLines(readFile(dir + "/bench.csv"));
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines[0], kExpectedHeader);
    std::vector<std::string> header = splitCommas(lines[0]);
    std::map<std::string, size_t> col;
    for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
    // 2 path-tracer rows (1, 2 spp), the halton series N = 4, 8, 16 (N = 8 is also the base of the
    // one-factor sweep), one shadow-res row, one size row and one interleave row.
    ASSERT_EQ(lines.size(), 1u + 2 + 3 + 3) << readFile(dir + "/bench.csv");
    const std::vector<std::string> textColumns{"kind", "factor", "scene", "scene_hash", "sampler"};
    std::vector<double> seriesN;
    std::map<std::string, int> factors;
    for (size_t i = 1; i < lines.size(); ++i) {
        std::vector<std::string> f = splitCommas(lines[i]);
        ASSERT_EQ(f.size(), header.size()) << lines[i];
        for (size_t c = 0; c < f.size(); ++c) {
            bool isText = std::find(textColumns.begin(), textColumns.end(), header[c]) != textColumns.end();
            if (isText) continue;
            if (header[c] == "relRMSE_lit_vs_base" && f[c].empty()) continue;  // one-factor rows only
            if (header[c] == "visibility_relRMSE_lit" && f[c].empty()) continue;  // base, shadow-res rows
            char* end = nullptr;
            double v = std::strtod(f[c].c_str(), &end);
            EXPECT_TRUE(!f[c].empty() && *end == '\0' && std::isfinite(v)) << header[c] << " = '" << f[c] << "'";
        }
        ++factors[f[col["factor"]]];
        if (f[col["kind"]] == "irad") {
            EXPECT_GT(std::stod(f[col["vpls"]]), 0) << lines[i];
            EXPECT_GT(std::stod(f[col["total_s"]]), 0) << lines[i];
            EXPECT_GT(std::stod(f[col["relRMSE_lit"]]), 0) << lines[i];
        }
        if (f[col["factor"]] == "paths") seriesN.push_back(std::stod(f[col["paths"]]));
        if (f[col["factor"]] == "shadow-res" || f[col["factor"]] == "size" || f[col["factor"]] == "interleave") {
            EXPECT_FALSE(f[col["relRMSE_lit_vs_base"]].empty()) << lines[i];
        }
        // The shadow maps' error against the oracle, measured where the shadow resolution is the
        // factor: a relative error, so above 0 (the Cornell box's blocks cast shadows) and far
        // below 1 (the maps see the same scene).
        if (f[col["factor"]] == "shadow-res") {
            ASSERT_FALSE(f[col["visibility_relRMSE_lit"]].empty()) << lines[i];
            const double v = std::stod(f[col["visibility_relRMSE_lit"]]);
            EXPECT_TRUE(v > 0 && v < 0.5) << lines[i];
        }
        if (f[col["factor"]] == "size") {
            EXPECT_EQ(f[col["width"]], "8");
        }
        EXPECT_EQ(f[col["interleave"]], f[col["factor"]] == "interleave" ? "2" : "1") << lines[i];
        EXPECT_EQ(f[col["batch"]], "32") << lines[i];  // the default
        EXPECT_EQ(f[col["scene"]], "builtin:cornell-box");
        EXPECT_EQ(f[col["ref_spp"]], "16");
    }
    EXPECT_EQ(factors["pathtracer"], 2);
    EXPECT_EQ(factors["paths"], 3);
    EXPECT_EQ(factors["shadow-res"], 1);
    EXPECT_EQ(factors["size"], 1);
    EXPECT_EQ(factors["interleave"], 1);
    EXPECT_EQ(seriesN, (std::vector<double>{4, 8, 16}));  // monotone, doubling

    expectPng(dir + "/bench.png", 1000, 680);
    std::string summary = readFile(dir + "/summary.txt");
    EXPECT_NE(summary.find("slope halton"), std::string::npos) << summary;
    EXPECT_NE(summary.find("slope pathtracer"), std::string::npos) << summary;
    EXPECT_NE(r.output.find("reference: cached "), std::string::npos) << r.output;

    // The second run reuses the reference.
    CommandResult again = irad("bench -o " + dir + "/again --width 16 --height 16 --samplers halton --min-paths 4"
                               " --max-paths 4 --ref-spp 16 --pt-max-spp 0 --floor-paths 0 --shadow-res-values none"
                               " --clamp-values none --sizes none --interleave-values none",
                               cache);
    ASSERT_EQ(again.exitCode, 0) << again.output;
    EXPECT_NE(again.output.find("reference: cache hit " + cache + "/reference-cornell-box-16x16-16spp-"),
              std::string::npos)
        << again.output;
    EXPECT_EQ(splitLines(readFile(dir + "/again/bench.csv")).size(), 2u);
}

// --shadow-res, --clamp, --interleave and --batch set the base that every irad row starts from,
// and --target-error hands them on to the render options it prints.
TEST(Bench, BaseSettingsApplyToEveryRowAndReachTheRenderOptions) {
    std::string cache = freshCache("bench_base_cache"), dir = outputPath("bench_base");
    runCommand("rm -rf '" + dir + "'");
    CommandResult r = irad("bench -o " + dir +
                               " --width 16 --height 16 --samplers halton --min-paths 64 --max-paths 128 --ref-spp 16"
                               " --pt-max-spp 0 --floor-paths 0 --base-paths 64 --shadow-res-values none"
                               " --clamp-values none --sizes none --interleave-values none"
                               " --shadow-res 32 --clamp 0.2 --interleave 2 --batch 4 --target-error 10",
                           cache);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    std::vector<std::string> lines = splitLines(readFile(dir + "/bench.csv"));
    ASSERT_EQ(lines.size(), 3u) << readFile(dir + "/bench.csv");  // N = 64, 128
    std::vector<std::string> header = splitCommas(lines[0]);
    std::map<std::string, size_t> col;
    for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
    for (size_t i = 1; i < lines.size(); ++i) {
        std::vector<std::string> f = splitCommas(lines[i]);
        EXPECT_EQ(f[col["shadow_res"]], "32") << lines[i];
        EXPECT_EQ(f[col["clamp"]], "0.2") << lines[i];
        EXPECT_EQ(f[col["interleave"]], "2") << lines[i];
        EXPECT_EQ(f[col["batch"]], "4") << lines[i];
    }
    EXPECT_NE(r.output.find("--shadow-res 32 --clamp 0.2 --interleave 2 --batch 4"), std::string::npos) << r.output;
    // render --target-error takes the batch from the row: passes of at most 4 VPLs.
    std::string out = outputPath("bench_base.exr");
    CommandResult render = irad("render --width 16 --height 16 --target-error 10 --bench-csv " + dir +
                                    "/bench.csv -o " + out,
                                cache);
    ASSERT_EQ(render.exitCode, 0) << render.output;
    EXPECT_NE(render.output.find("interleave 2 batch 4"), std::string::npos) << render.output;
    EXPECT_NE(render.output.find("of up to 4 VPLs"), std::string::npos) << render.output;
}

// Hand-written: the cheapest row meeting the bound is row 4; cheaper rows are a path-tracer row,
// a row at another size and rows above the bound.
const char* kHandCsv =
    "kind,factor,scene,sampler,paths,width,height,shadow_res,clamp,total_s,relRMSE_lit\n"
    "irad,paths,builtin:cornell-box,halton,16,24,24,16,0,0.5,0.30\n"            // 1: too inaccurate
    "irad,paths,builtin:cornell-box,halton,64,24,24,16,0,2.0,0.08\n"            // 2: meets, slower
    "pathtracer,pathtracer,builtin:cornell-box,pathtracer,0,24,24,0,0,0.1,0.01\n"  // 3: not irad
    "irad,clamp,builtin:cornell-box,scrambled,32,24,24,64,0.01,1.5,0.099\n"     // 4: the answer
    "irad,size,builtin:cornell-box,halton,32,12,12,16,0,0.2,0.05\n"             // 5: other size
    "irad,paths,builtin:cornell-box,random,32,24,24,16,0,1.0,0.1001\n"          // 6: just above
    "irad,paths,builtin:cornell-box,hammersley,128,24,24,16,0,1.6,0.02\n";      // 7: meets, slower

TEST(Bench, TargetErrorPicksTheCheapestRowMeetingTheBound) {
    std::string csv = outputPath("target_hand.csv");
    std::ofstream(csv) << kHandCsv;
    CommandResult r = irad("bench --target-error 0.1 --from " + csv);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("row 4 of " + csv + ": scrambled N=32 shadow-res 64 clamp 0.01 at 24x24"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("irad render --width 24 --height 24 --paths 32 --sampler scrambled --shadow-res 64 --clamp 0.01"),
              std::string::npos)
        << r.output;
    // A tighter bound: only row 7 meets it at this size.
    CommandResult tight = irad("bench --target-error 0.05 --from " + csv);
    ASSERT_EQ(tight.exitCode, 0) << tight.output;
    EXPECT_NE(tight.output.find("row 7 of"), std::string::npos) << tight.output;
    // At the other size, row 5 is the only candidate.
    CommandResult small = irad("bench --target-error 0.06 --width 12 --height 12 --from " + csv);
    ASSERT_EQ(small.exitCode, 0) << small.output;
    EXPECT_NE(small.output.find("row 5 of"), std::string::npos) << small.output;
    // Nothing reaches 1 %: exit 1 with the best there is.
    CommandResult none = irad("bench --target-error 0.01 --from " + csv);
    EXPECT_EQ(none.exitCode, 1) << none.output;
    EXPECT_EQ(none.output.rfind("irad: ", 0), 0u) << none.output;
    EXPECT_NE(none.output.find("no measured setting reaches relRMSE_lit <= 0.01"), std::string::npos) << none.output;
    EXPECT_NE(none.output.find("best 0.02"), std::string::npos) << none.output;
}

TEST(Bench, RenderTargetErrorUsesTheChosenSetting) {
    std::string csv = outputPath("target_render.csv"), out = outputPath("target_render.exr");
    std::ofstream(csv) << kHandCsv;
    std::remove(out.c_str());
    CommandResult r = irad("render --width 24 --height 24 --target-error 0.1 --bench-csv " + csv + " -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(fileExists(out));
    EXPECT_NE(r.output.find("target-error 0.1: scrambled N=32 shadow-res 64 clamp 0.01"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("walk: scrambled sampler, N = 32"), std::string::npos) << r.output;
    // --target-error picks N itself; giving both is a usage error.
    CommandResult both = irad("render --target-error 0.1 --bench-csv " + csv + " --paths 8 -o " + out);
    EXPECT_EQ(both.exitCode, 2) << both.output;
    EXPECT_NE(both.output.find("--paths"), std::string::npos) << both.output;
    // A bench CSV that is not there is a one-line error naming it (without --bench-csv,
    // --target-error is the progressive render's stopping rule instead: test_cli_progressive).
    CommandResult missing = irad("render --target-error 0.1 --bench-csv /nonexistent/bench.csv -o " + out);
    EXPECT_EQ(missing.exitCode, 1) << missing.output;
    EXPECT_NE(missing.output.find("/nonexistent/bench.csv"), std::string::npos) << missing.output;
}

TEST(Bench, AnswersHelpAndRejectsBadOptions) {
    CommandResult help = irad("bench --help");
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.output.find("usage: irad bench"), std::string::npos);
    EXPECT_EQ(irad("bench --samplers sobol").exitCode, 2);
    EXPECT_EQ(irad("bench --max-seconds 0").exitCode, 2);
    EXPECT_EQ(irad("bench --batch 0").exitCode, 2);
    EXPECT_EQ(irad("bench --interleave 5").exitCode, 2);
    EXPECT_EQ(irad("bench --clamp -1").exitCode, 2);
    EXPECT_EQ(irad("bench --from x.csv").exitCode, 2);  // --from needs --target-error
    CommandResult missing = irad("bench --target-error 0.1 --from /nonexistent/bench.csv");
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_NE(missing.output.find("/nonexistent/bench.csv"), std::string::npos) << missing.output;
}

}  // namespace
