// glTF loading (loadGltf) and scene validation (validateScene) on the corpus that
// tests/gltf/make_corpus.py writes: exact contents of the valid scenes, and for each malformed
// file a one-line message naming the file and the defect. No input may crash the loader.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "irad/scene.h"
#include "malformed_gltf.h"
#include "test_support.h"

namespace irad {
namespace {

std::string corpus(const std::string& name) { return test::dataPath("gltf/" + name); }

Scene loadValid(const std::string& name) {
    auto scene = loadGltf(corpus("valid/" + name));
    EXPECT_TRUE(scene.ok()) << scene.message();
    if (!scene) return Scene{};
    Status valid = validateScene(*scene);
    EXPECT_TRUE(valid.ok()) << valid.message();
    return std::move(*scene);
}

size_t triangleCount(const Mesh& mesh) {
    size_t triangles = 0;
    for (const Primitive& primitive : mesh.primitives) triangles += primitive.indices.size() / 3;
    return triangles;
}

Vec3 transformPoint(const Mat4& t, const Vec3& p) {
    const auto& m = t.m;
    return {m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13],
            m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14]};
}

void expectNear(const Vec3& actual, const Vec3& expected, const char* what) {
    const float tolerance = 1e-5f;
    EXPECT_NEAR(actual.x, expected.x, tolerance) << what;
    EXPECT_NEAR(actual.y, expected.y, tolerance) << what;
    EXPECT_NEAR(actual.z, expected.z, tolerance) << what;
}

void expectMat4Near(const Mat4& actual, const std::vector<float>& expected, const char* what) {
    for (size_t i = 0; i < 16; ++i) EXPECT_NEAR(actual.m[i], expected[i], 1e-5f) << what << " element " << i;
}

// ---------------------------------------------------------------------------------------------
// Valid scenes.

TEST(GltfValid, EmissiveQuadFloorWithCameras) {
    Scene scene = loadValid("emissive_quad_floor.gltf");
    EXPECT_EQ(scene.source, corpus("valid/emissive_quad_floor.gltf"));
    ASSERT_EQ(scene.meshes.size(), 2u);
    ASSERT_EQ(scene.instances.size(), 2u);
    EXPECT_EQ(scene.meshes[0].name, "floor");
    ASSERT_EQ(scene.meshes[0].primitives.size(), 1u);
    ASSERT_EQ(scene.meshes[1].primitives.size(), 1u);
    EXPECT_EQ(triangleCount(scene.meshes[0]), 2u);
    EXPECT_EQ(triangleCount(scene.meshes[1]), 2u);
    const Primitive& floor = scene.meshes[0].primitives[0];
    EXPECT_EQ(floor.positions.size(), 4u);
    EXPECT_EQ(floor.normals.size(), 4u);
    EXPECT_TRUE(floor.uvs.empty());
    EXPECT_EQ(floor.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    EXPECT_EQ(floor.material, 0);
    expectNear(floor.positions[1], {-1, 0, 1}, "floor vertex 1");
    expectNear(floor.normals[2], {0, 1, 0}, "floor normal 2");

    ASSERT_EQ(scene.materials.size(), 2u);
    const Material& white = scene.materials[0];
    EXPECT_EQ(white.name, "white");
    expectNear(white.baseColor, {0.8f, 0.8f, 0.8f}, "white base colour");
    EXPECT_EQ(white.metallic, 0.0f);
    expectNear(white.emissive, {0, 0, 0}, "white emission");
    EXPECT_EQ(white.emissiveStrength, 1.0f);
    EXPECT_FALSE(white.baseColorTexture.present());
    const Material& lamp = scene.materials[1];
    expectNear(lamp.emissive, {1, 0.9f, 0.8f}, "lamp emission");
    EXPECT_EQ(lamp.emissiveStrength, 4.0f);
    EXPECT_FALSE(lamp.doubleSided);
    EXPECT_TRUE(scene.lights.empty());

    // The cameras come in node order although the scene lists them in reverse.
    ASSERT_EQ(scene.cameras.size(), 3u);
    EXPECT_EQ(scene.cameras[0].name, "main");
    EXPECT_FLOAT_EQ(scene.cameras[0].yfov, 0.6f);
    expectMat4Near(scene.cameras[0].cameraToWorld, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1, 4, 1}, "main camera");
    EXPECT_EQ(scene.cameras[1].name, "second");
    EXPECT_FLOAT_EQ(scene.cameras[1].yfov, 0.9f);
    // Its node scales by (2, 3, 4): the camera frame keeps only the rotation and position.
    expectMat4Near(scene.cameras[1].cameraToWorld, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 2, 0, 0, 1},
                   "scaled camera");
    EXPECT_EQ(scene.cameras[0].projection, Projection::Perspective);
    EXPECT_EQ(scene.cameras[2].name, "plan");
    EXPECT_EQ(scene.cameras[2].projection, Projection::Orthographic);
    EXPECT_FLOAT_EQ(scene.cameras[2].xmag, 1.0f);
    EXPECT_FLOAT_EQ(scene.cameras[2].ymag, 1.0f);
}

TEST(GltfValid, MeshInstancedByTwoNodesIsStoredOnce) {
    Scene scene = loadValid("instanced.gltf");
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(triangleCount(scene.meshes[0]), 1u);
    ASSERT_EQ(scene.instances.size(), 2u);
    EXPECT_EQ(scene.instances[0].mesh, 0);
    EXPECT_EQ(scene.instances[1].mesh, 0);
    EXPECT_EQ(scene.instances[0].name, "trs");
    EXPECT_EQ(scene.instances[1].name, "matrix");
    // trs: scale 2, a quarter turn about +Y (x -> -z), then translate (1, 2, 3).
    expectNear(transformPoint(scene.instances[0].transform, {1, 0, 0}), {1, 2, 1}, "trs (1,0,0)");
    expectNear(transformPoint(scene.instances[0].transform, {0, 1, 0}), {1, 4, 3}, "trs (0,1,0)");
    // matrix: x scaled by 3 and lifted by 5, under a parent translated by (10, 0, 0).
    expectNear(transformPoint(scene.instances[1].transform, {1, 0, 0}), {13, 5, 0}, "matrix (1,0,0)");
    expectNear(transformPoint(scene.instances[1].transform, {0, 1, 0}), {10, 6, 0}, "matrix (0,1,0)");
    EXPECT_TRUE(scene.cameras.empty());
}

TEST(GltfValid, TexturedQuadReadsImageSamplerAndFactors) {
    Scene scene = loadValid("textured_quad.gltf");
    ASSERT_EQ(scene.images.size(), 1u);
    const TextureImage& image = scene.images[0];
    EXPECT_EQ(image.width, 2u);
    EXPECT_EQ(image.height, 2u);
    // An RGB PNG, expanded to opaque RGBA: red, green / blue, white.
    EXPECT_EQ(image.rgba, (std::vector<uint8_t>{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255}));

    ASSERT_EQ(scene.materials.size(), 1u);
    const Material& material = scene.materials[0];
    expectNear(material.baseColor, {1, 0.5f, 0.25f}, "base colour");
    EXPECT_EQ(material.metallic, 0.5f);
    EXPECT_TRUE(material.doubleSided);
    EXPECT_EQ(material.baseColorTexture.image, 0);
    EXPECT_EQ(material.baseColorTexture.wrapS, Wrap::ClampToEdge);
    EXPECT_EQ(material.baseColorTexture.wrapT, Wrap::MirroredRepeat);
    EXPECT_EQ(material.baseColorTexture.filter, Filter::Nearest);
    // A texture without a sampler: glTF's defaults.
    EXPECT_EQ(material.metallicRoughnessTexture.image, 0);
    EXPECT_EQ(material.metallicRoughnessTexture.wrapS, Wrap::Repeat);
    EXPECT_EQ(material.metallicRoughnessTexture.wrapT, Wrap::Repeat);
    EXPECT_EQ(material.metallicRoughnessTexture.filter, Filter::Linear);
    // Read through TEXCOORD_1, which irad does not interpolate: left out.
    EXPECT_FALSE(material.emissiveTexture.present());

    const Primitive& quad = scene.meshes.at(0).primitives.at(0);
    ASSERT_EQ(quad.uvs.size(), 4u);
    EXPECT_EQ(quad.uvs[1].x, 1.0f);
    EXPECT_EQ(quad.uvs[1].y, 1.0f);
    EXPECT_EQ(quad.uvs[3].x, 0.0f);
    EXPECT_EQ(quad.uvs[3].y, 0.0f);
}

TEST(GltfValid, BinaryWithInterleavedDataByteIndicesAndEmbeddedSixteenBitImage) {
    Scene scene = loadValid("ubyte_indices_no_normals.glb");
    ASSERT_EQ(scene.meshes.size(), 1u);
    const Primitive& primitive = scene.meshes[0].primitives.at(0);
    EXPECT_EQ(primitive.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    EXPECT_TRUE(primitive.normals.empty());
    ASSERT_EQ(primitive.positions.size(), 4u);
    expectNear(primitive.positions[2], {1, 1, 0}, "interleaved position 2");
    ASSERT_EQ(primitive.uvs.size(), 4u);
    EXPECT_EQ(primitive.uvs[1].x, 1.0f);
    EXPECT_EQ(primitive.uvs[1].y, 0.0f);
    EXPECT_FLOAT_EQ(primitive.uvs[2].y, 32768.0f / 65535.0f);
    EXPECT_EQ(primitive.uvs[3].y, 1.0f);

    ASSERT_EQ(scene.images.size(), 1u);
    EXPECT_EQ(scene.images[0].name, "grey16");
    EXPECT_EQ(scene.images[0].width, 2u);
    EXPECT_EQ(scene.images[0].height, 1u);
    // 16-bit grey + alpha: grey spread over RGB, both rounded to 8 bits.
    EXPECT_EQ(scene.images[0].rgba, (std::vector<uint8_t>{255, 255, 255, 128, 0, 0, 0, 255}));
    EXPECT_EQ(scene.materials.at(0).emissiveTexture.image, 0);
}

TEST(GltfValid, PunctualLightsArePlacedByTheirNodes) {
    Scene scene = loadValid("punctual_lights.gltf");
    ASSERT_EQ(scene.lights.size(), 3u);
    const Light& bulb = scene.lights[0];
    EXPECT_EQ(bulb.type, LightType::Point);
    EXPECT_EQ(bulb.name, "bulb");
    expectNear(bulb.color, {1, 0.5f, 0.25f}, "bulb colour");
    EXPECT_EQ(bulb.intensity, 10.0f);
    expectNear(bulb.position, {0, 3, 0}, "bulb position");

    const Light& spot = scene.lights[1];
    EXPECT_EQ(spot.type, LightType::Spot);
    expectNear(spot.color, {1, 1, 1}, "spot colour (the default)");
    EXPECT_EQ(spot.intensity, 50.0f);
    EXPECT_FLOAT_EQ(spot.innerConeAngle, 0.2f);
    EXPECT_FLOAT_EQ(spot.outerConeAngle, 0.6f);
    expectNear(spot.position, {1, 2, 0}, "spot position");
    expectNear(spot.direction, {0, -1, 0}, "spot direction");

    const Light& sun = scene.lights[2];
    EXPECT_EQ(sun.type, LightType::Directional);
    EXPECT_EQ(sun.intensity, 3.0f);
    expectNear(sun.position, {0, 5, 0}, "sun position (from its parent)");
    expectNear(sun.direction, {0, -1, 0}, "sun direction");
}

TEST(GltfValid, NonIndexedMeshGetsSequentialIndices) {
    Scene scene = loadValid("non_indexed.gltf");
    const Primitive& primitive = scene.meshes.at(0).primitives.at(0);
    EXPECT_EQ(primitive.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
    // No material: glTF's default, fully metallic, as a material of its own after the file's.
    ASSERT_EQ(primitive.material, int(scene.materials.size()) - 1);
    EXPECT_EQ(scene.materials.back().metallic, 1.0f);
    EXPECT_EQ(scene.materials.back().roughness, 1.0f);
    EXPECT_EQ(scene.lights.size(), 1u);
}

TEST(GltfValid, StripsAndFansBecomeListsAndLinesAreSkipped) {
    Scene scene = loadValid("strip_fan.gltf");
    ASSERT_EQ(scene.meshes.size(), 1u);
    ASSERT_EQ(scene.meshes[0].primitives.size(), 2u);
    EXPECT_EQ(scene.meshes[0].primitives[0].indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
    EXPECT_EQ(scene.meshes[0].primitives[1].indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
}

TEST(GltfValid, SparseAccessorsSubstituteElements) {
    Scene scene = loadValid("sparse.gltf");
    const Primitive& primitive = scene.meshes.at(0).primitives.at(0);
    ASSERT_EQ(primitive.positions.size(), 4u);
    expectNear(primitive.positions[1], {-1, 0, 1}, "untouched position");
    expectNear(primitive.positions[2], {5, 5, 5}, "substituted position");
    ASSERT_EQ(primitive.normals.size(), 4u);
    expectNear(primitive.normals[0], {0, 1, 0}, "sparse normal 0");
    expectNear(primitive.normals[1], {0, 0, 0}, "zero normal 1 (no bufferView)");
    expectNear(primitive.normals[3], {0, 1, 0}, "sparse normal 3");
}

// ---------------------------------------------------------------------------------------------
// Malformed inputs: the loader refuses what it can see in the file, validateScene the rest.

using test::FailsIn;
using test::MalformedCase;

class GltfMalformed : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(GltfMalformed, FailsWithAMessageNamingFileAndDefect) { test::expectMalformed(GetParam()); }

const MalformedCase kMalformed[] = {
    {"does_not_exist.gltf", FailsIn::Load, "no such file"},
    {"empty.glb", FailsIn::Load, "the file is empty"},
    {"bad_magic.glb", FailsIn::Load, "does not start with 'glTF'"},
    {"truncated_file.glb", FailsIn::Load, "truncated GLB: the header declares"},
    {"truncated_bin_chunk.glb", FailsIn::Load, "BIN Chunk data length exceeds the GLB size"},
    {"invalid_json.gltf", FailsIn::Load, "parse error"},
    {"required_extension.gltf", FailsIn::Load, "requires extension KHR_draco_mesh_compression"},
    {"accessor_past_buffer.gltf", FailsIn::Load,
     "accessor 0 (mesh 'floor' primitive 0 POSITION) reads past the end of bufferView 0 of buffer 0"},
    {"huge_count.gltf", FailsIn::Load, "accessor 0 (mesh 'floor' primitive 0 POSITION) reads past the end"},
    {"bufferview_past_buffer.gltf", FailsIn::Load, "bufferView 0 (read by accessor 0 (mesh 'floor' primitive 0 "
                                                   "POSITION)) reads past the end of buffer 0"},
    {"image_view_past_buffer.glb", FailsIn::Load, "(read by image 0) reads past the end of buffer 0"},
    {"stride_too_small.gltf", FailsIn::Load, "byteStride 8, less than the 12-byte elements of accessor 0"},
    {"missing_accessor.gltf", FailsIn::Load, "NORMAL refers to accessor 42, which does not exist"},
    {"position_wrong_type.gltf", FailsIn::Load, "POSITION) is VEC2 of UNSIGNED_BYTE; expected VEC3 of FLOAT"},
    {"normal_wrong_type.gltf", FailsIn::Load, "NORMAL) is VEC4 of FLOAT; expected VEC3 of FLOAT"},
    {"indices_wrong_type.gltf", FailsIn::Load, "indices) is SCALAR of FLOAT; expected SCALAR of UNSIGNED_BYTE"},
    {"uv_not_normalized.gltf", FailsIn::Load, "TEXCOORD_0) is VEC2 of UNSIGNED_BYTE; expected VEC2 of FLOAT"},
    {"sparse_index_out_of_range.gltf", FailsIn::Load, "has sparse index 9, out of range (count 4)"},
    {"missing_image.gltf", FailsIn::Load, "image 0 ('missing.png') could not be loaded: File not found"},
    {"texture_out_of_range.gltf", FailsIn::Load, "baseColorTexture uses texture 5, which does not exist"},
    {"node_cycle.gltf", FailsIn::Load, "node hierarchy has a cycle through node 0"},
    {"self_parent.gltf", FailsIn::Load, "node hierarchy has a cycle through node 1"},
    {"two_parents.gltf", FailsIn::Load, "node 1 is reached twice"},
    {"child_out_of_range.gltf", FailsIn::Load, "node 0 has child index 9, out of range (nodes: 2)"},
    {"scene_node_out_of_range.gltf", FailsIn::Load, "the scene lists node 7, out of range"},
    {"default_scene_out_of_range.gltf", FailsIn::Load, "the default scene 3 does not exist"},
    {"mesh_out_of_range.gltf", FailsIn::Load, "node 1 ('lamp') uses mesh 4, which does not exist"},
    {"light_out_of_range.gltf", FailsIn::Load, "refers to a KHR_lights_punctual light that does not exist"},
    {"unknown_light_type.gltf", FailsIn::Load, "light 0 has type 'area'"},
    {"index_out_of_range.gltf", FailsIn::Validate, "mesh 'floor' primitive 0: index 7 out of range (positions: 4)"},
    {"indices_not_triangles.gltf", FailsIn::Validate, "5 indices, not a multiple of 3"},
    {"nan_position.gltf", FailsIn::Validate, "mesh 'floor' primitive 0 vertex 0 has a non-finite position"},
    {"material_out_of_range.gltf", FailsIn::Validate, "mesh 'lamp' primitive 0: material 3 out of range"},
    {"negative_intensity.gltf", FailsIn::Validate, "light 0 has a negative intensity"},
    {"spot_cone_inverted.gltf", FailsIn::Validate, "light 0 has cone angles inner 0.7"},
    {"no_light.gltf", FailsIn::Validate,
     "the scene has no light (no punctual light and no emissive surface with non-zero area)"},
    {"zero_area_emitter.gltf", FailsIn::Validate, "every emissive surface has zero area"},
};

INSTANTIATE_TEST_SUITE_P(Corpus, GltfMalformed, ::testing::ValuesIn(kMalformed), test::malformedTestName);

// ---------------------------------------------------------------------------------------------
// Robustness: every prefix of a valid GLB, and the GLB with each byte replaced, loads or fails
// with a message; none crashes (the test runs under the sanitizers in CI builds).

std::vector<char> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void loadBytes(const std::vector<char>& bytes, size_t size, const std::string& path) {
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), std::streamsize(size));
    }
    auto scene = loadGltf(path);
    if (scene) {
        Status valid = validateScene(*scene);
        EXPECT_TRUE(valid.ok() || valid.message().rfind(path, 0) == 0) << valid.message();
    } else {
        EXPECT_EQ(scene.message().rfind(path + ": ", 0), 0u) << scene.message();
    }
}

TEST(GltfRobustness, TruncatedAndCorruptedGlbNeverCrash) {
    const std::vector<char> original = readBytes(corpus("valid/ubyte_indices_no_normals.glb"));
    ASSERT_GT(original.size(), 100u);
    const std::string path = test::outputPath("gltf_robustness.glb");
    for (size_t size = 0; size < original.size(); ++size) loadBytes(original, size, path);
    for (size_t at = 0; at < original.size(); ++at) {
        std::vector<char> corrupted = original;
        corrupted[at] = char(corrupted[at] ^ 0xA5);
        loadBytes(corrupted, corrupted.size(), path);
    }
}

// Every number in a glTF file, replaced in turn by values at the edges of the integer types
// JSON readers map them to: counts, offsets, strides and indices all pass through the
// loader's range checks.
TEST(GltfRobustness, ExtremeNumbersNeverCrash) {
    const char* extremes[] = {"0", "-1", "255", "65535", "2147483647", "2147483648", "4294967295",
                              "18446744073709551615", "1e308"};
    const std::string path = test::outputPath("gltf_robustness.gltf");
    for (const char* file : {"valid/sparse.gltf", "valid/punctual_lights.gltf"}) {
        const std::vector<char> bytes = readBytes(corpus(file));
        const std::string original(bytes.begin(), bytes.end());
        // Numbers outside the base64 buffer: the data URI is the file's one long line.
        const size_t dataUri = original.find("data:");
        for (size_t at = 0; at < original.size(); ++at) {
            bool startsNumber = std::isdigit(static_cast<unsigned char>(original[at])) &&
                                (at == 0 || !std::isalnum(static_cast<unsigned char>(original[at - 1])));
            if (!startsNumber || (dataUri != std::string::npos && at > dataUri && original.find('\n', dataUri) > at))
                continue;
            size_t end = original.find_first_not_of("0123456789.", at);
            for (const char* extreme : extremes) {
                std::string mutated = original.substr(0, at) + extreme + original.substr(end);
                loadBytes(std::vector<char>(mutated.begin(), mutated.end()), mutated.size(), path);
            }
        }
    }
}

}  // namespace
}  // namespace irad
