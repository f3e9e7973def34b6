// Malformed glTF at the numeric extremes (non-finite data from the binary buffer,
// JSON numbers past float's range), each with the message it must produce. tests/test_gltf.cpp
// holds the main corpus; these files are written by tests/gltf/make_corpus.py too. Inputs the
// libFuzzer target (tests/fuzz/run_fuzz.sh) makes crash belong here, as fuzz_<what>.gltf with
// their message; its first ~2 h (5e5 executions) found none.
#include <gtest/gtest.h>

#include <string>

#include "irad/scene.h"
#include "malformed_gltf.h"

using namespace irad;

namespace {

using test::FailsIn;
using test::MalformedCase;

class GltfExtreme : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(GltfExtreme, FailsWithAMessageNamingFileAndDefect) { test::expectMalformed(GetParam()); }

const MalformedCase kCases[] = {
    {"inf_normal.gltf", FailsIn::Validate, "mesh 'floor' primitive 0 vertex 1 has a non-finite normal"},
    {"nan_texcoord.gltf", FailsIn::Validate, "mesh 'floor' primitive 0 vertex 1 has a non-finite texture coordinate"},
    {"huge_scale.gltf", FailsIn::Validate, "instance 0 ('floor') has a non-finite transform"},
    {"huge_emission.gltf", FailsIn::Validate, "material 1 ('lamp') has a non-finite factor"},
    {"huge_intensity.gltf", FailsIn::Validate, "light 0 has a non-finite value"},
};

INSTANTIATE_TEST_SUITE_P(Corpus, GltfExtreme, ::testing::ValuesIn(kCases), test::malformedTestName);

}  // namespace
