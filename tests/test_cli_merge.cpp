// `irad render --shard k/K` and `irad merge` (docs/cluster.md): parts rendered by separate
// processes merge to the unsharded render; a missing, duplicated, foreign or corrupt part is
// refused with one line naming the file, exit 1 and no output; a part is written whole or not
// at all.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>
#include <sys/stat.h>

#include "irad/compare.h"
#include "irad/image.h"
#include "test_support.h"

using irad::test::CommandResult;
using irad::test::contains;
using irad::test::fileExists;
using irad::test::filesIn;
using irad::test::freshDirectory;
using irad::test::lastLine;
using irad::test::outputPath;
using irad::test::runIrad;

namespace {

const std::string kArgs = "builtin:cornell-box --width 40 --height 32 --paths 64 --shadow-res 16 --batch 8";

void renderParts(const std::string& args, const std::string& dir, int shards, const std::string& stem = "part") {
    for (int k = 0; k < shards; ++k) {
        CommandResult r = runIrad("render " + args + " --shard " + std::to_string(k) + "/" + std::to_string(shards) +
                                  " -o " + dir + "/" + stem + "_" + std::to_string(k) + ".exr");
        ASSERT_EQ(r.exitCode, 0) << r.output;
        EXPECT_TRUE(contains(r.output, "wrote part")) << r.output;
    }
}

double relRmse(const std::string& image, const std::string& reference) {
    auto a = irad::readExr(image);
    auto b = irad::readExr(reference);
    EXPECT_TRUE(a.ok()) << a.message();
    EXPECT_TRUE(b.ok()) << b.message();
    if (!a || !b) return 1e9;
    auto m = irad::compareImages(*a, *b);
    EXPECT_TRUE(m.ok()) << m.message();
    return m.ok() ? m->relRmse : 1e9;
}

// Separate processes, each walking the scene itself: the parts merge to the unsharded render up
// to the order of float additions (the walk is deterministic from process to process).
TEST(CliMerge, MergedPartsEqualTheUnshardedRender) {
    const std::string dir = freshDirectory("merge_plain");
    CommandResult whole = runIrad("render " + kArgs + " -o " + dir + "/whole.exr");
    ASSERT_EQ(whole.exitCode, 0) << whole.output;
    renderParts(kArgs, dir, 3);
    // Any order.
    CommandResult m = runIrad("merge " + dir + "/part_2.exr " + dir + "/part_0.exr " + dir + "/part_1.exr -o " + dir +
                              "/merged.exr --png " + dir + "/merged.png");
    ASSERT_EQ(m.exitCode, 0) << m.output;
    EXPECT_TRUE(contains(m.output, "merged 3 parts")) << m.output;
    EXPECT_LE(relRmse(dir + "/merged.exr", dir + "/whole.exr"), 1e-5);
    EXPECT_TRUE(fileExists(dir + "/merged.png"));
}

// Interleaved sampling: the resolve's filter reads the last pass's G-buffer, which one part carries.
TEST(CliMerge, InterleavedPartsEqualTheUnshardedRender) {
    const std::string dir = freshDirectory("merge_interleaved");
    const std::string args = kArgs + " --interleave 4";
    CommandResult whole = runIrad("render " + args + " -o " + dir + "/whole.exr");
    ASSERT_EQ(whole.exitCode, 0) << whole.output;
    renderParts(args, dir, 2);
    CommandResult m = runIrad("merge " + dir + "/part_0.exr " + dir + "/part_1.exr -o " + dir + "/merged.exr");
    ASSERT_EQ(m.exitCode, 0) << m.output;
    EXPECT_LE(relRmse(dir + "/merged.exr", dir + "/whole.exr"), 1e-5);
}

// Exit 1, one line "irad: <file>: ..." with the fragments, and no output written. One test for
// every refusal, so that the parts are rendered once (CTest runs each test in its own process).
void expectRefused(const std::string& dir, const std::string& parts, const std::string& file,
                   std::initializer_list<const char*> what) {
    const std::string merged = dir + "/merged.exr", png = dir + "/merged.png";
    std::remove(merged.c_str());
    std::remove(png.c_str());
    CommandResult r = runIrad("merge " + parts + " -o " + merged + " --png " + png);
    EXPECT_EQ(r.exitCode, 1) << parts << "\n" << r.output;
    std::string text = r.output;
    while (!text.empty() && text.back() == '\n') text.pop_back();
    EXPECT_EQ(text.find('\n'), std::string::npos) << "more than one line:\n" << r.output;
    EXPECT_EQ(text.rfind("irad: " + file + ": ", 0), 0u) << r.output;
    for (const char* w : what) EXPECT_TRUE(contains(text, w)) << "'" << w << "' not in: " << text;
    EXPECT_FALSE(fileExists(merged)) << parts;
    EXPECT_FALSE(fileExists(png)) << parts;
}

TEST(CliMerge, RefusesMissingDuplicatedForeignAndCorruptPartsAndWritesNothing) {
    const std::string dir = freshDirectory("merge_refusals");
    auto p = [&](const std::string& name) { return dir + "/" + name; };
    renderParts(kArgs, dir, 3);
    // Parts of other renders: other settings, another scene; and an image that is no part.
    CommandResult r = runIrad("render " + kArgs + " --paths 65 --shard 1/3 -o " + p("paths65_1.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    r = runIrad("render builtin:furnace --width 40 --height 32 --paths 64 --shadow-res 16 --batch 8 --shard 1/3 -o " +
                p("furnace_1.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    r = runIrad("render " + kArgs + " -o " + p("image.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    // A part cut short, as a copy interrupted half way leaves it.
    std::FILE* in = std::fopen(p("part_1.exr").c_str(), "rb");
    ASSERT_TRUE(in);
    std::string bytes(1 << 20, '\0');
    bytes.resize(std::fread(&bytes[0], 1, bytes.size(), in));
    std::fclose(in);
    std::FILE* out = std::fopen(p("cut_1.exr").c_str(), "wb");
    ASSERT_TRUE(out);
    std::fwrite(bytes.data(), 1, bytes.size() / 2, out);
    std::fclose(out);

    expectRefused(dir, p("part_0.exr") + " " + p("part_2.exr"), p("part_0.exr"),
                  {"3 shards", "1 of them is missing (shard 1)", "2 parts given"});
    expectRefused(dir, p("part_0.exr") + " " + p("part_1.exr") + " " + p("part_1.exr") + " " + p("part_2.exr"),
                  p("part_1.exr"), {"shard 1/3 again"});
    // The odd one is named, whichever position it has.
    expectRefused(dir, p("paths65_1.exr") + " " + p("part_0.exr") + " " + p("part_2.exr") + " " + p("part_1.exr"),
                  p("paths65_1.exr"), {"not a part of the render", "other settings", "paths=65 here, paths=64 there"});
    expectRefused(dir, p("part_0.exr") + " " + p("furnace_1.exr") + " " + p("part_2.exr"), p("furnace_1.exr"),
                  {"another scene", "content hash"});
    expectRefused(dir, p("part_0.exr") + " " + p("cut_1.exr") + " " + p("part_2.exr"), p("cut_1.exr"), {});
    expectRefused(dir, p("part_0.exr") + " " + p("image.exr") + " " + p("part_2.exr"), p("image.exr"),
                  {"not a part of a sharded render"});
    expectRefused(dir, p("part_0.exr") + " " + p("part_9.exr"), p("part_9.exr"), {"no such file"});
    // The output among the parts: refused before anything is read, the part left as it was.
    r = runIrad("merge " + p("part_0.exr") + " " + p("part_1.exr") + " -o " + p("part_1.exr"));
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_TRUE(contains(r.output, "is one of the parts")) << r.output;
    EXPECT_TRUE(fileExists(p("part_1.exr")));
    // And the complete set still merges.
    r = runIrad("merge " + p("part_0.exr") + " " + p("part_1.exr") + " " + p("part_2.exr") + " -o " + p("merged.exr"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
}

TEST(CliMerge, UsageErrors) {
    const std::string dir = freshDirectory("merge_usage");
    struct Case {
        std::string args, what;
    } cases[] = {
        {"render --shard 3/3 -o " + dir + "/x.exr", "--shard expects k/K"},
        {"render --shard 1 -o " + dir + "/x.exr", "--shard expects k/K"},
        {"render --shard 0/2", "--shard needs -o"},
        {"render --shard 0/2 -o " + dir + "/x.exr --png " + dir + "/x.png", "give --png to 'irad merge'"},
        {"render --shard 0/2 -o " + dir + "/x.exr --compensate 4", "--compensate"},
        {"merge -o " + dir + "/x.exr", "PART is required"},
        {"merge " + dir + "/a.exr", "--output is required"},
        {"merge " + dir + "/a.exr -o " + dir + "/x.exr --bogus", "not expected: --bogus"},
    };
    for (const Case& c : cases) {
        CommandResult r = runIrad(c.args);
        EXPECT_EQ(r.exitCode, 2) << c.args << "\n" << r.output;
        EXPECT_EQ(r.output.rfind("irad: ", 0), 0u) << r.output;
        EXPECT_TRUE(contains(r.output.substr(0, r.output.find('\n')), c.what)) << c.args << "\n" << r.output;
    }
    EXPECT_TRUE(filesIn(dir).empty());
    CommandResult help = runIrad("merge --help");
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_TRUE(contains(help.output, "usage: irad merge")) << help.output;
    CommandResult main = runIrad("--help");
    EXPECT_TRUE(contains(main.output, "merge")) << main.output;
}

// A part goes to a temporary name first and is renamed: a failed write leaves nothing that looks
// like a part, and a re-run shard replaces its file whole.
TEST(CliMerge, APartIsWrittenWholeOrNotAtAll) {
    const std::string dir = freshDirectory("merge_atomic");
    const std::string target = dir + "/part_0.exr";
    ASSERT_EQ(mkdir(target.c_str(), 0755), 0);  // something in the way that cannot be replaced
    CommandResult r = runIrad("render " + kArgs + " --shard 0/2 -o " + target);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    // Refused before any work, since outputs are checked first.
    EXPECT_EQ(lastLine(r.output).rfind("irad: " + target + ": cannot be written: it is a directory", 0), 0u)
        << r.output;
    EXPECT_EQ(filesIn(dir), std::set<std::string>{"part_0.exr"});  // the directory alone, no temporary
    ASSERT_EQ(rmdir(target.c_str()), 0);
    // Re-run: the part appears, and a second run over it replaces it.
    for (int run = 0; run < 2; ++run) {
        r = runIrad("render " + kArgs + " --shard 0/2 -o " + target);
        ASSERT_EQ(r.exitCode, 0) << r.output;
        EXPECT_EQ(filesIn(dir), std::set<std::string>{"part_0.exr"});
    }
}

}  // namespace
