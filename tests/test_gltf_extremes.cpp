// Issue 4: malformed glTF at the numeric extremes (non-finite data from the binary buffer,
// JSON numbers past float's range), each with the message it must produce. tests/test_gltf.cpp
// holds the main corpus; these files are written by tests/gltf/make_corpus.py too. Inputs the
// libFuzzer target (tests/fuzz/run_fuzz.sh) makes crash belong here, as fuzz_<what>.gltf with
// their message; its first ~2 h (5e5 executions) found none.
#include <gtest/gtest.h>

#include <cctype>
#include <string>

#include "irad/scene.h"
#include "test_support.h"

using namespace irad;

namespace {

enum class FailsIn { Load, Validate };

struct Case {
    const char* file;
    FailsIn stage;
    const char* phrase;
};

std::ostream& operator<<(std::ostream& out, const Case& c) { return out << c.file; }

class GltfExtreme : public ::testing::TestWithParam<Case> {};

TEST_P(GltfExtreme, FailsWithAMessageNamingFileAndDefect) {
    const Case& c = GetParam();
    const std::string path = test::dataPath(std::string("gltf/malformed/") + c.file);
    auto scene = loadGltf(path);
    std::string message;
    if (c.stage == FailsIn::Load) {
        ASSERT_FALSE(scene.ok()) << "loaded without complaint";
        message = scene.message();
    } else {
        ASSERT_TRUE(scene.ok()) << "expected the loader to accept it, got: " << scene.message();
        Status valid = validateScene(*scene);
        ASSERT_FALSE(valid.ok()) << "validated without complaint";
        message = valid.message();
    }
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.phrase), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
}

const Case kCases[] = {
    {"inf_normal.gltf", FailsIn::Validate, "mesh 'floor' primitive 0 vertex 1 has a non-finite normal"},
    {"nan_texcoord.gltf", FailsIn::Validate, "mesh 'floor' primitive 0 vertex 1 has a non-finite texture coordinate"},
    {"huge_scale.gltf", FailsIn::Validate, "instance 0 ('floor') has a non-finite transform"},
    {"huge_emission.gltf", FailsIn::Validate, "material 1 ('lamp') has a non-finite factor"},
    {"huge_intensity.gltf", FailsIn::Validate, "light 0 has a non-finite value"},
};

std::string testName(const ::testing::TestParamInfo<Case>& info) {
    std::string name = info.param.file;
    for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, GltfExtreme, ::testing::ValuesIn(kCases), testName);

}  // namespace
