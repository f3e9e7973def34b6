// A glTF file whose camera is orthographic, through render, reference and animate: the camera
// is used (not dropped for the default framing, which showed a black image), and the three
// agree with each other.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "irad/compare.h"
#include "irad/image.h"
#include "test_support.h"

using irad::test::CommandResult;
using irad::test::contains;
using irad::test::dataPath;
using irad::test::outputPath;
using irad::test::readOrFail;
using irad::test::runIrad;

namespace {

// The floor's covered width in the top and the bottom row of the band of wholly covered rows
// around the image's middle (the rows across its far and near edges are only partly covered;
// the lamp's back shows in the top rows, apart from the floor).
std::pair<double, double> floorWidthAtTopAndBottom(const irad::Image& image) {
    auto covered = [&](uint32_t y) { return image.pixel(image.width / 2, y)[3] > 0.999f; };
    auto width = [&](uint32_t y) {
        double w = 0;
        for (uint32_t x = 0; x < image.width; ++x) w += image.pixel(x, y)[3];
        return w;
    };
    uint32_t top = image.height / 2, bottom = image.height / 2;
    if (!covered(top)) return {0, 0};
    while (top > 0 && covered(top - 1)) --top;
    while (bottom + 1 < image.height && covered(bottom + 1)) ++bottom;
    return {width(top), width(bottom)};
}

double coverage(const irad::Image& image) {
    double sum = 0;
    for (size_t i = 3; i < image.rgba.size(); i += 4) sum += image.rgba[i];
    return image.rgba.empty() ? 0 : sum / double(image.rgba.size() / 4);
}

TEST(CliOrthographic, RenderReferenceAndAnimateUseTheCameraAndAgree) {
    const std::string scene = dataPath("gltf/valid/orthographic_camera.gltf");
    const std::string size = " --width 48 --height 48";
    const std::string render = outputPath("ortho_render.exr"), reference = outputPath("ortho_reference.exr");
    const std::string frames = outputPath("ortho_frame_%d.exr"), frame = outputPath("ortho_frame_0.exr");
    for (const std::string* f : {&render, &reference, &frame}) std::remove(f->c_str());

    CommandResult r = runIrad("render " + scene + size + " --paths 1024 --shadow-res 128 --clamp 0 -o " + render +
                              " --png " + outputPath("ortho_render.png"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "camera: camera 0 'side view', orthographic, ymag 1.1")) << r.output;
    EXPECT_FALSE(contains(r.output, "no camera in the scene")) << r.output;
    CommandResult ref = runIrad("reference " + scene + size + " --spp 512 --no-cache -o " + reference);
    ASSERT_EQ(ref.exitCode, 0) << ref.output;
    CommandResult anim = runIrad("animate " + scene + size +
                                 " --frames 1 --paths-per-frame 256 --history 1 --shadow-res 128 --clamp 0 -o " + frames);
    ASSERT_EQ(anim.exitCode, 0) << anim.output;
    EXPECT_TRUE(contains(anim.output, "orthographic")) << anim.output;

    const irad::Image image = readOrFail(render), truth = readOrFail(reference), animated = readOrFail(frame);
    // The view is filled by the floor except above its far edge: most pixels are covered, and
    // coverage (the geometry seen) is the same through the rasteriser and the camera rays.
    EXPECT_GT(coverage(image), 0.5);
    // Parallel projection: the floor's far edge (top) is as wide as its near edge (bottom); the
    // perspective view of a square floor is a trapezoid.
    auto [top, bottom] = floorWidthAtTopAndBottom(image);
    EXPECT_GT(top, 20.0);
    EXPECT_NEAR(top, bottom, 1.0);
    EXPECT_NEAR(coverage(image), coverage(truth), 0.01);
    EXPECT_NEAR(coverage(animated), coverage(truth), 0.01);
    auto m = irad::compareImages(image, truth);
    ASSERT_TRUE(m.ok()) << m.message();
    auto a = irad::compareImages(animated, truth);
    ASSERT_TRUE(a.ok()) << a.message();
    std::printf("render: relRMSE_lit %.4f mean_ratio_lit %.4f; animate: relRMSE_lit %.4f mean_ratio_lit %.4f\n",
                m->relRmseLit, m->meanRatioLit[0], a->relRmseLit, a->meanRatioLit[0]);
    // Unclamped, both estimate the reference's image: the lit means agree to the noise of a
    // few hundred paths, and a misplaced view (the edges of floor and lamp elsewhere) would
    // put the relative error near 1 or above.
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(m->meanRatioLit[c], 1.0, 0.05) << "channel " << c;
        EXPECT_NEAR(a->meanRatioLit[c], 1.0, 0.1) << "channel " << c;
    }
    EXPECT_LT(m->relRmseLit, 0.25);
    EXPECT_LT(a->relRmseLit, 0.4);
}

}  // namespace
