// Every valid glTF of the corpus renders end to end on lavapipe without a validation error:
// the texture path, point, spot and directional lights, instancing, flat-shaded meshes.
#include <gtest/gtest.h>

#include "irad/scene.h"
#include "render_helpers.h"
#include "test_support.h"

using namespace irad;

namespace {

class ValidScene : public ::testing::TestWithParam<const char*> {};

TEST_P(ValidScene, RendersFiniteLitImage) {
    auto scene = loadGltf(test::dataPath(std::string("gltf/valid/") + GetParam()));
    ASSERT_TRUE(scene.ok()) << scene.message();
    RenderSettings s;
    s.width = s.height = 32;
    s.paths = 32;
    s.shadowResolution = 32;
    RenderStats stats;
    Image image = test::renderOrFail(*scene, s, &stats);
    ASSERT_FALSE(image.rgba.empty());
    EXPECT_TRUE(test::allFinite(image));
    // A black image is only right when every material is metallic (glTF's default material is),
    // and then the log says so (emitters seen directly may still show).
    bool warned = false;
    for (const std::string& line : stats.log.lines) warned |= line.find("diffuse albedo 0") != std::string::npos;
    if (!warned) {
        EXPECT_GT(test::meanRadiance(image), 0.0) << "a lit scene rendered black";
    }
    double coverage = 0;
    for (size_t i = 3; i < image.rgba.size(); i += 4) coverage += image.rgba[i];
    EXPECT_GT(coverage, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Corpus, ValidScene,
                         ::testing::Values("emissive_quad_floor.gltf", "orthographic_camera.gltf", "instanced.gltf", "textured_quad.gltf",
                                           "punctual_lights.gltf", "non_indexed.gltf", "strip_fan.gltf",
                                           "sparse.gltf", "ubyte_indices_no_normals.glb"),
                         [](const auto& info) {
                             std::string n = info.param;
                             for (char& c : n)
                                 if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

}  // namespace
