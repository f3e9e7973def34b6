// Image files (EXR, PNG), the sRGB transfer function and the error figures of conventions.md §3.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <gtest/gtest.h>

#include "image/srgb.h"
#include "irad/compare.h"
#include "irad/image.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace irad {

using test::contains;

namespace {

// A value unique to each pixel and channel, so that swapped axes or channels show.
float distinctValue(uint32_t x, uint32_t y, int c) { return float(x) + 10.0f * y + 0.25f * c; }

Image distinctImage(uint32_t width, uint32_t height) {
    Image image(width, height);
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x)
            for (int c = 0; c < 4; ++c) image.pixel(x, y)[c] = distinctValue(x, y, c);
    return image;
}

Image constantImage(uint32_t width, uint32_t height, float value) {
    Image image(width, height);
    for (size_t p = 0; p < size_t(width) * height; ++p) {
        for (int c = 0; c < 3; ++c) image.rgba[p * 4 + c] = value;
        image.rgba[p * 4 + 3] = 1.0f;
    }
    return image;
}

void setRgb(Image& image, uint32_t x, uint32_t y, float r, float g, float b) {
    float* p = image.pixel(x, y);
    p[0] = r;
    p[1] = g;
    p[2] = b;
}

// Applies f to every colour channel value.
template <class F>
Image mapColour(const Image& image, F f) {
    Image out = image;
    for (size_t p = 0; p < size_t(out.width) * out.height; ++p)
        for (int c = 0; c < 3; ++c) out.rgba[p * 4 + c] = f(out.rgba[p * 4 + c], c);
    return out;
}

std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}


// Whether a temporary file of a write to `path` is still around.
bool temporaryLeftBehind(const std::string& path) {
    const fs::path target(path);
    const std::string prefix = target.filename().string() + ".tmp-";
    for (const auto& entry : fs::directory_iterator(target.parent_path()))
        if (entry.path().filename().string().rfind(prefix, 0) == 0) return true;
    return false;
}

// ---------------------------------------------------------------------------------------------
// sRGB

TEST(Srgb, EncodesWithThePiecewiseCurve) {
    EXPECT_EQ(linearToSrgb8(0.5f), 188);  // gamma 2.2 would give 186
    EXPECT_EQ(linearToSrgb8(1.0f), 255);
    EXPECT_EQ(linearToSrgb8(0.0f), 0);
    EXPECT_EQ(linearToSrgb8(0.18f), 118);
    // Both branches meet at the breakpoint: 12.92 * 0.0031308 = 0.040450.
    EXPECT_NEAR(linearToSrgb(0.0031308f), 0.0404500f, 1e-6f);
    EXPECT_NEAR(linearToSrgb(0.0031309f), 0.0404500f, 2e-5f);
    EXPECT_EQ(linearToSrgb8(0.0031308f), 10);
    EXPECT_NEAR(linearToSrgb(0.001f), 0.01292f, 1e-7f);
}

TEST(Srgb, ClampsOutOfRangeAndNan) {
    EXPECT_EQ(linearToSrgb8(1.5f), 255);
    EXPECT_EQ(linearToSrgb8(1e30f), 255);
    EXPECT_EQ(linearToSrgb8(std::numeric_limits<float>::infinity()), 255);
    EXPECT_EQ(linearToSrgb8(-0.5f), 0);
    EXPECT_EQ(linearToSrgb8(std::numeric_limits<float>::quiet_NaN()), 0);
}

TEST(Srgb, DecodeInvertsEncode) {
    EXPECT_NEAR(srgbToLinear(0.5f), 0.2140411f, 1e-6f);
    EXPECT_NEAR(srgbToLinear(0.04045f), 0.0031308f, 1e-7f);
    const float* table = srgbDecodeTable();
    EXPECT_EQ(table[0], 0.0f);
    EXPECT_FLOAT_EQ(table[255], 1.0f);
    for (int i = 0; i < 256; ++i) {
        EXPECT_FLOAT_EQ(table[i], srgbToLinear(float(i) / 255.0f)) << i;
        EXPECT_EQ(linearToSrgb8(table[i]), i) << i;
    }
}

// ---------------------------------------------------------------------------------------------
// OpenEXR

TEST(Exr, RoundTripIsBitExact) {
    Image image = distinctImage(7, 3);  // not square: an x/y swap changes the size
    setRgb(image, 0, 0, 1e-30f, 1e30f, 1e-40f);  // tiny, huge, denormal
    setRgb(image, 6, 2, -2.5f, -0.0f, std::numeric_limits<float>::max());
    image.pixel(1, 0)[3] = 0.0f;
    image.pixel(2, 1)[3] = 0.25f;
    image.pixel(3, 2)[3] = 1.0f / 3.0f;
    const std::string path = irad::test::outputPath("roundtrip.exr");
    ASSERT_TRUE(writeExr(image, path)) << writeExr(image, path).message();

    const Result<Image> read = readExr(path);
    ASSERT_TRUE(read) << read.message();
    EXPECT_EQ(read->width, 7u);
    EXPECT_EQ(read->height, 3u);
    ASSERT_EQ(read->rgba.size(), image.rgba.size());
    const size_t bytes = image.rgba.size() * sizeof(float);
    EXPECT_EQ(std::memcmp(read->rgba.data(), image.rgba.data(), bytes), 0);
    EXPECT_FALSE(temporaryLeftBehind(path));
}

TEST(Exr, WriteReplacesAnExistingFile) {
    const std::string path = irad::test::outputPath("replaced.exr");
    ASSERT_TRUE(writeExr(constantImage(3, 2, 1.0f), path));
    ASSERT_TRUE(writeExr(constantImage(2, 5, 4.0f), path));
    const Result<Image> read = readExr(path);
    ASSERT_TRUE(read) << read.message();
    EXPECT_EQ(read->width, 2u);
    EXPECT_EQ(read->height, 5u);
    EXPECT_EQ(read->pixel(1, 4)[2], 4.0f);
}

TEST(Exr, WriteIntoMissingDirectoryFails) {
    const std::string path = irad::test::outputPath("no_such_directory/out.exr");
    const Status status = writeExr(constantImage(2, 2, 1.0f), path);
    ASSERT_FALSE(status);
    EXPECT_EQ(status.message().rfind(path + ": ", 0), 0u) << status.message();
    EXPECT_FALSE(fs::exists(path));
}

TEST(Exr, FailedWriteLeavesNoTemporaryFile) {
    // The temporary file is written, then the rename over a directory fails.
    const std::string path = irad::test::outputPath("exr_target_is_a_directory.exr");
    fs::create_directories(path);
    const Status status = writeExr(constantImage(2, 2, 1.0f), path);
    ASSERT_FALSE(status);
    EXPECT_EQ(status.message().rfind(path + ": ", 0), 0u) << status.message();
    EXPECT_FALSE(temporaryLeftBehind(path));
    EXPECT_TRUE(fs::is_directory(path));
}

TEST(Exr, WriteOfEmptyImageFails) {
    const std::string path = irad::test::outputPath("empty.exr");
    fs::remove(path);
    const Status status = writeExr(Image(), path);
    ASSERT_FALSE(status);
    EXPECT_TRUE(contains(status.message(), path)) << status.message();
    EXPECT_FALSE(fs::exists(path));
}

TEST(Exr, ReadOfMissingFileFails) {
    const std::string path = irad::test::outputPath("does_not_exist.exr");
    const Result<Image> read = readExr(path);
    ASSERT_FALSE(read);
    EXPECT_EQ(read.message(), path + ": no such file");
}

TEST(Exr, ReadOfTextFileFails) {
    const std::string path = irad::test::outputPath("not_an_image.exr");
    std::ofstream(path) << "this is not an OpenEXR file\n";
    const Result<Image> read = readExr(path);
    ASSERT_FALSE(read);
    EXPECT_EQ(read.message(), path + ": not an OpenEXR file");
}

TEST(Exr, ReadOfTruncatedFileFails) {
    const std::string path = irad::test::outputPath("truncated.exr");
    ASSERT_TRUE(writeExr(distinctImage(64, 64), path));
    fs::resize_file(path, fs::file_size(path) / 2);
    const Result<Image> read = readExr(path);  // OpenEXR throws inside; nothing may escape
    ASSERT_FALSE(read);
    EXPECT_EQ(read.message().rfind(path + ": ", 0), 0u) << read.message();
}

// A HALF RGB file without alpha whose data window does not start at the origin, as other
// tools write them.
void writeHalfRgbWithDataWindow(const std::string& path, const Imath::Box2i& dataWindow,
                                std::vector<half>& pixels) {
    Imf::Header header(Imath::Box2i({0, 0}, {9, 9}), dataWindow);
    const int width = dataWindow.max.x - dataWindow.min.x + 1;
    Imf::FrameBuffer frameBuffer;
    const char* names[] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
        header.channels().insert(names[c], Imf::Channel(Imf::HALF));
        frameBuffer.insert(names[c], Imf::Slice::Make(Imf::HALF, &pixels[c], dataWindow,
                                                      3 * sizeof(half), 3 * sizeof(half) * width));
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frameBuffer);
    file.writePixels(dataWindow.max.y - dataWindow.min.y + 1);
}

TEST(Exr, ReadsHalfChannelsInTheDataWindowWithOpaqueAlpha) {
    const Imath::Box2i dataWindow({2, 3}, {5, 4});  // 4 x 2 pixels
    std::vector<half> pixels;
    for (uint32_t y = 0; y < 2; ++y)
        for (uint32_t x = 0; x < 4; ++x)
            for (int c = 0; c < 3; ++c) pixels.push_back(half(distinctValue(x, y, c)));
    const std::string path = irad::test::outputPath("half_data_window.exr");
    writeHalfRgbWithDataWindow(path, dataWindow, pixels);

    const Result<Image> read = readExr(path);
    ASSERT_TRUE(read) << read.message();
    EXPECT_EQ(read->width, 4u);
    EXPECT_EQ(read->height, 2u);
    for (uint32_t y = 0; y < 2; ++y)
        for (uint32_t x = 0; x < 4; ++x) {
            for (int c = 0; c < 3; ++c) EXPECT_EQ(read->pixel(x, y)[c], distinctValue(x, y, c));
            EXPECT_EQ(read->pixel(x, y)[3], 1.0f);
        }
}

// ---------------------------------------------------------------------------------------------
// PNG

uint32_t bigEndian32(const std::string& bytes, size_t offset) {
    uint32_t v = 0;
    for (size_t i = 0; i < 4; ++i) v = (v << 8) | uint8_t(bytes[offset + i]);
    return v;
}

TEST(Png, WritesAnRgbPngOfTheImageSize) {
    const std::string path = irad::test::outputPath("preview.png");
    ASSERT_TRUE(writePng(distinctImage(5, 3), path));
    const std::string bytes = readBytes(path);
    ASSERT_GE(bytes.size(), 33u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    // The IHDR chunk comes first, uncompressed: width, height, bit depth, colour type 2 (RGB).
    EXPECT_EQ(bytes.substr(12, 4), "IHDR");
    EXPECT_EQ(bigEndian32(bytes, 16), 5u);
    EXPECT_EQ(bigEndian32(bytes, 20), 3u);
    EXPECT_EQ(uint8_t(bytes[24]), 8);
    EXPECT_EQ(uint8_t(bytes[25]), 2);
    EXPECT_FALSE(temporaryLeftBehind(path));
}

// The PNG encoding is deterministic, so equal pixels give equal files.
std::string pngBytes(const Image& image, const std::string& name, float exposure = 0.0f) {
    const std::string path = irad::test::outputPath(name);
    const Status status = writePng(image, path, exposure);
    EXPECT_TRUE(status) << status.message();
    return readBytes(path);
}

TEST(Png, ExposureScalesByPowersOfTwo) {
    const Image quarter = mapColour(distinctImage(4, 4), [](float v, int) { return v / 64.0f; });
    const Image doubled = mapColour(quarter, [](float v, int) { return 2.0f * v; });
    const std::string exposed = pngBytes(quarter, "exposure_plus_one.png", 1.0f);
    EXPECT_EQ(exposed, pngBytes(doubled, "exposure_zero.png"));
    EXPECT_NE(exposed, pngBytes(quarter, "exposure_none.png"));
}

TEST(Png, ClampsAndTurnsNanToBlack) {
    Image broken = constantImage(3, 2, 0.0f);
    setRgb(broken, 1, 1, std::numeric_limits<float>::quiet_NaN(), -3.0f, 0.0f);
    EXPECT_EQ(pngBytes(broken, "nan.png"), pngBytes(constantImage(3, 2, 0.0f), "black.png"));
    const std::string white = pngBytes(constantImage(3, 2, 1.0f), "white.png");
    EXPECT_EQ(pngBytes(constantImage(3, 2, 40.0f), "overexposed.png"), white);
    EXPECT_NE(pngBytes(constantImage(3, 2, 0.9f), "nearly_white.png"), white);
}

TEST(Png, WriteIntoMissingDirectoryFails) {
    const std::string path = irad::test::outputPath("no_such_directory/out.png");
    const Status status = writePng(constantImage(2, 2, 1.0f), path);
    ASSERT_FALSE(status);
    EXPECT_EQ(status.message().rfind(path + ": ", 0), 0u) << status.message();
    EXPECT_FALSE(fs::exists(path));
}

// ---------------------------------------------------------------------------------------------
// compareImages

ErrorMetrics compareOk(const Image& image, const Image& reference) {
    const Result<ErrorMetrics> result = compareImages(image, reference);
    EXPECT_TRUE(result) << result.message();
    return result ? result.value() : ErrorMetrics{};
}

// Left half `left`, right half `right`: a reference whose pixels differ but are all lit.
Image twoLevelImage(uint32_t width, uint32_t height, float left, float right) {
    Image image = constantImage(width, height, left);
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = width / 2; x < width; ++x) setRgb(image, x, y, right, right, right);
    return image;
}

TEST(Compare, IdenticalImagesHaveNoError) {
    const Image reference = mapColour(distinctImage(6, 4), [](float v, int) { return v + 1; });
    const ErrorMetrics m = compareOk(reference, reference);
    EXPECT_EQ(m.relRmse, 0.0);
    EXPECT_EQ(m.relRmseLit, 0.0);
    EXPECT_EQ(m.relMse, 0.0);
    EXPECT_EQ(m.maxAbsError, 0.0);
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(m.meanRatio[c], 1.0);
        EXPECT_EQ(m.meanRatioLit[c], 1.0);
    }
}

TEST(Compare, UniformRelativeErrorOnConstantReferenceIsThatError) {
    const Image reference = constantImage(8, 5, 0.5f);
    const Image image = mapColour(reference, [](float v, int) { return v * 1.1f; });
    const ErrorMetrics m = compareOk(image, reference);
    EXPECT_NEAR(m.relRmse, 0.1, 1e-6);
    EXPECT_NEAR(m.relRmseLit, 0.1, 1e-6);
    EXPECT_EQ(m.litFraction, 1.0);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.meanRatio[c], 1.1, 1e-6);
}

TEST(Compare, UniformRelativeErrorOnTwoLevelReference) {
    // r = 1 and 3 on equal areas: relRMSE = e sqrt(mean r^2) / mean r = e sqrt(5) / 2.
    const Image reference = twoLevelImage(8, 4, 1.0f, 3.0f);
    const Image image = mapColour(reference, [](float v, int) { return v * 1.25f; });
    const ErrorMetrics m = compareOk(image, reference);
    EXPECT_NEAR(m.relRmse, 0.25 * std::sqrt(5.0) / 2.0, 1e-6);
    EXPECT_NEAR(m.relRmseLit, m.relRmse, 1e-12);
}

TEST(Compare, ConstantOffset) {
    // r = 1 and 3, x = r + d: relRMSE = d / 2, relMSE = (d^2 / (1 + 0.04) + d^2 / (9 + 0.04)) / 2
    // with (0.1 rbar)^2 = 0.04: the bias uses the image mean, the main term each pixel's r.
    const float d = 0.5f;
    const Image reference = twoLevelImage(6, 3, 1.0f, 3.0f);
    const Image image = mapColour(reference, [&](float v, int) { return v + d; });
    const ErrorMetrics m = compareOk(image, reference);
    EXPECT_NEAR(m.relRmse, d / 2.0, 1e-7);
    EXPECT_NEAR(m.relMse, (d * d / 1.04 + d * d / 9.04) / 2.0, 1e-7);
    EXPECT_NEAR(m.maxAbsError, d, 1e-6);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.meanRatio[c], 2.5 / 2.0, 1e-7);
}

TEST(Compare, MeanRatiosArePerChannel) {
    const Image reference = twoLevelImage(4, 4, 0.2f, 0.6f);
    const float gains[3] = {1.0f, 2.0f, 0.5f};
    const Image image = mapColour(reference, [&](float v, int c) { return v * gains[c]; });
    const ErrorMetrics m = compareOk(image, reference);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(m.meanRatio[c], gains[c], 1e-6);
        EXPECT_NEAR(m.meanRatioLit[c], gains[c], 1e-6);
    }
}

// A 10x10 grey reference with `emitters` pixels of radiance 100 in the first row.
Image referenceWithEmitters(uint32_t emitters) {
    Image reference = constantImage(10, 10, 0.5f);
    for (uint32_t x = 0; x < emitters; ++x) setRgb(reference, x, 0, 100.0f, 100.0f, 100.0f);
    return reference;
}

TEST(Compare, LitSetLeavesOutSeenEmitters) {
    // 5 of 100 pixels are emitters: the 95th percentile is 0.5, the threshold 2. The render gets
    // the grey 10% too bright and misses the emitters entirely.
    const Image reference = referenceWithEmitters(5);
    const Image image = mapColour(reference, [](float v, int) { return v > 1 ? 0.0f : v * 1.1f; });
    const ErrorMetrics m = compareOk(image, reference);
    EXPECT_EQ(m.litFraction, 0.95);
    EXPECT_NEAR(m.relRmseLit, 0.1, 1e-6);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.meanRatioLit[c], 1.1, 1e-6);

    const double meanR = (95 * 0.5 + 5 * 100.0) / 100;
    const double meanSquaredError = (95 * 0.05 * 0.05 + 5 * 100.0 * 100.0) / 100;
    EXPECT_NEAR(m.relRmse, std::sqrt(meanSquaredError) / meanR, 1e-6);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.meanRatio[c], 95 * 0.55 / (meanR * 100), 1e-6);
    EXPECT_EQ(m.maxAbsError, 100.0);
    EXPECT_EQ(m.maxX, 0u);
    EXPECT_EQ(m.maxY, 0u);
}

TEST(Compare, PercentileIsNearestRank) {
    // With 6 emitters the 95th of 100 sorted values is an emitter: everything is lit.
    const Image reference = referenceWithEmitters(6);
    EXPECT_EQ(compareOk(reference, reference).litFraction, 1.0);
}

TEST(Compare, LitThresholdIsInclusiveOnTheLargestChannel) {
    Image reference = constantImage(10, 10, 0.5f);
    setRgb(reference, 3, 3, 2.0f, 2.0f, 2.0f);  // exactly 4 x p95: lit
    setRgb(reference, 4, 4, 3.0f, 0.0f, 0.0f);  // channel mean 1, but largest channel 3: not lit
    EXPECT_EQ(compareOk(reference, reference).litFraction, 0.99);
}

TEST(Compare, FindsTheLargestErrorAndItsPixel) {
    const Image reference = constantImage(7, 4, 1.0f);
    Image image = reference;
    image.pixel(5, 2)[1] += 0.75f;
    image.pixel(1, 3)[2] -= 0.5f;
    const ErrorMetrics m = compareOk(image, reference);
    EXPECT_EQ(m.maxAbsError, 0.75);
    EXPECT_EQ(m.maxX, 5u);
    EXPECT_EQ(m.maxY, 2u);
}

TEST(Compare, SizeMismatchFails) {
    const Result<ErrorMetrics> result =
        compareImages(constantImage(4, 3, 1), constantImage(3, 4, 1));
    ASSERT_FALSE(result);
    EXPECT_EQ(result.message(), "image is 4x3 but reference is 3x4");
}

TEST(Compare, ReferenceWithoutEnergyFails) {
    const Result<ErrorMetrics> result =
        compareImages(constantImage(4, 3, 1), constantImage(4, 3, 0));
    ASSERT_FALSE(result);
    EXPECT_EQ(result.message(), "reference has no energy");
}

TEST(Compare, NonFiniteValuesFailNamingImageAndPixel) {
    const Image good = constantImage(4, 3, 1);
    Image withNan = good;
    withNan.pixel(2, 1)[1] = std::numeric_limits<float>::quiet_NaN();
    Image withInf = good;
    withInf.pixel(0, 2)[2] = std::numeric_limits<float>::infinity();

    const Result<ErrorMetrics> badImage = compareImages(withNan, good);
    ASSERT_FALSE(badImage);
    EXPECT_EQ(badImage.message(), "image has a non-finite value at pixel (2, 1)");
    const Result<ErrorMetrics> badReference = compareImages(good, withInf);
    ASSERT_FALSE(badReference);
    EXPECT_EQ(badReference.message(), "reference has a non-finite value at pixel (0, 2)");
}

// ---------------------------------------------------------------------------------------------
// errorImage

float luminance(const float* rgb) { return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2]; }

// One row against a constant reference `r`, where r + 0.1 rbar = 1.1 r: pixel i has error
// e_i, all of it in the channels listed in `channels` (the error is their mean).
Image imageWithErrors(const std::vector<double>& errors, float r = 1.0f,
                      const std::vector<int>& channels = {0, 1, 2}) {
    Image image = constantImage(uint32_t(errors.size()), 1, r);
    const double perChannel = 3.0 / double(channels.size());
    for (uint32_t x = 0; x < errors.size(); ++x)
        for (int c : channels)
            image.pixel(x, 0)[c] = float(r * (1.0 + 1.1 * perChannel * errors[x]));
    return image;
}

TEST(ErrorImage, ZeroErrorIsOpaqueBlack) {
    const Image reference = mapColour(distinctImage(5, 3), [](float v, int) { return v + 1; });
    const Image map = errorImage(reference, reference);
    ASSERT_EQ(map.width, 5u);
    ASSERT_EQ(map.height, 3u);
    for (uint32_t y = 0; y < 3; ++y)
        for (uint32_t x = 0; x < 5; ++x) {
            const float* p = map.pixel(x, y);
            EXPECT_EQ(p[0], 0.0f);
            EXPECT_EQ(p[1], 0.0f);
            EXPECT_EQ(p[2], 0.0f);
            EXPECT_EQ(p[3], 1.0f);
        }
}

TEST(ErrorImage, SaturatesToWhiteAtOne) {
    const std::vector<double> errors = {0.5, 1.001, 5.0, 0.0};
    const Image map = errorImage(imageWithErrors(errors), constantImage(4, 1, 1.0f));
    ASSERT_EQ(map.width, 4u);
    for (uint32_t x : {1u, 2u})
        for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(map.pixel(x, 0)[c], 1.0f) << x;
    const float middle = luminance(map.pixel(0, 0));
    EXPECT_GT(middle, 0.05f);
    EXPECT_LT(middle, 0.95f);
    EXPECT_EQ(luminance(map.pixel(3, 0)), 0.0f);
}

TEST(ErrorImage, BrightnessGrowsWithTheError) {
    std::vector<double> errors;
    for (int i = 0; i <= 100; ++i) errors.push_back(i / 100.0);
    const Image map = errorImage(imageWithErrors(errors), constantImage(101, 1, 1.0f));
    for (uint32_t x = 1; x < map.width; ++x)
        EXPECT_GT(luminance(map.pixel(x, 0)), luminance(map.pixel(x - 1, 0))) << x;
}

TEST(ErrorImage, ErrorIsRelativeAndAveragedOverChannels) {
    const std::vector<double> errors = {0.1, 0.3, 0.6, 0.9};
    const Image map = errorImage(imageWithErrors(errors), constantImage(4, 1, 1.0f));
    // The same relative errors on a brighter reference, and all in the red channel.
    const Image brighter = errorImage(imageWithErrors(errors, 8.0f), constantImage(4, 1, 8.0f));
    const Image redOnly = errorImage(imageWithErrors(errors, 1.0f, {0}), constantImage(4, 1, 1.0f));
    for (uint32_t x = 0; x < 4; ++x)
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(brighter.pixel(x, 0)[c], map.pixel(x, 0)[c], 1e-5f) << x;
            EXPECT_NEAR(redOnly.pixel(x, 0)[c], map.pixel(x, 0)[c], 1e-5f) << x;
        }
}

TEST(ErrorImage, MismatchedSizesGiveAnEmptyImage) {
    const Image map = errorImage(constantImage(4, 3, 1), constantImage(3, 4, 1));
    EXPECT_EQ(map.width, 0u);
    EXPECT_TRUE(map.rgba.empty());
}

}  // namespace
}  // namespace irad
