// OpenEXR files: RGBA 32-bit float out (conventions.md §1), any scanline or tiled RGB(A) file in.
// OpenEXR reports errors by throwing; every call into it sits inside a try block so that
// irad's API stays exception-free (result.h).
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <unistd.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfVersion.h>

#include "image/write_target.h"
#include "irad/image.h"

namespace irad {
namespace {

constexpr size_t kChannels = 4;
constexpr const char* kChannelNames[kChannels] = {"R", "G", "B", "A"};

Status fileFailure(const std::string& path, const std::string& what) {
    return Status::failure(ErrorCode::File, path + ": " + what);
}

// Interleaved RGBA slices over the image's storage; `base` is the first float of the pixel at
// the data window's origin.
Imf::FrameBuffer rgbaFrameBuffer(float* base, const Imath::Box2i& dataWindow, uint32_t width,
                                 bool alphaPresent) {
    const size_t xStride = kChannels * sizeof(float);
    const size_t yStride = xStride * width;
    Imf::FrameBuffer frameBuffer;
    for (size_t c = 0; c < kChannels; ++c) {
        // A file without alpha is opaque: fill A with 1 rather than OpenEXR's default 0.
        const double fill = (c == 3 && !alphaPresent) ? 1.0 : 0.0;
        frameBuffer.insert(kChannelNames[c], Imf::Slice::Make(Imf::FLOAT, base + c, dataWindow,
                                                              xStride, yStride, 1, 1, fill));
    }
    return frameBuffer;
}

// Encodes the whole image into an already opened stream; `path` names it in OpenEXR's
// messages. Throws what OpenEXR throws.
void encodeExr(const Image& image, std::ofstream& stream, const std::string& path, const ExrNumbers& numbers) {
    Imf::Header header(int(image.width), int(image.height));
    header.compression() = Imf::ZIP_COMPRESSION;  // lossless: the float bits survive
    for (const char* name : kChannelNames) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    for (const auto& [name, value] : numbers) header.insert(name, Imf::DoubleAttribute(value));

    Imf::StdOFStream exrStream(stream, path.c_str());
    Imf::OutputFile file(exrStream, header);
    // OpenEXR only reads through the frame buffer; its API takes a non-const pointer.
    float* pixels = const_cast<float*>(image.rgba.data());
    file.setFrameBuffer(rgbaFrameBuffer(pixels, header.dataWindow(), image.width, true));
    file.writePixels(int(image.height));
}  // ~OutputFile writes the line offset table, so the stream is complete only after this

// Removes a temporary file whose write failed, so that no partial file is left behind.
Status discardTemporary(const std::string& temporary, const std::string& path,
                        const std::string& what) {
    std::remove(temporary.c_str());
    return fileFailure(path, what);
}

bool isWellFormed(const Image& image) {
    return image.width > 0 && image.height > 0 &&
           image.rgba.size() == size_t(image.width) * image.height * kChannels;
}

// "R, B" for a file without R and B; empty when all colour channels are there.
std::string missingColourChannels(const Imf::ChannelList& channels) {
    std::string missing;
    for (size_t c = 0; c < 3; ++c) {
        if (channels.findChannel(kChannelNames[c])) continue;
        if (!missing.empty()) missing += ", ";
        missing += kChannelNames[c];
    }
    return missing;
}

}  // namespace

Status writeExr(const Image& image, const std::string& path) { return writeExr(image, path, ExrNumbers{}); }

Status writeExr(const Image& image, const std::string& path, const ExrNumbers& numbers) {
    if (!isWellFormed(image))
        return fileFailure(path, "image is empty or its pixel storage does not match its size");

    const std::string target = writeTarget(path);  // through a symbolic link, the file it names
    const std::string temporary = temporaryFor(target);
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream)
        return fileFailure(path, std::string("cannot create file: ") + std::strerror(errno));

    try {
        encodeExr(image, stream, path, numbers);
    } catch (const std::exception& e) {
        stream.close();
        return discardTemporary(temporary, path, e.what());
    }
    stream.close();  // flushes: a full disk shows up here
    if (!stream) return discardTemporary(temporary, path, "cannot write file");
    if (std::rename(temporary.c_str(), target.c_str()) != 0)
        return discardTemporary(temporary, path,
                                std::string("cannot replace file: ") + std::strerror(errno));
    return {};
}

// The image covers the file's data window, the rectangle that holds pixels; the display
// window is not applied (irad writes the two equal).
Result<Image> readExr(const std::string& path) {
    std::ifstream stream(path, std::ios::binary);
    if (!stream) {
        if (errno == ENOENT) return fileFailure(path, "no such file");
        return fileFailure(path, std::string("cannot open file: ") + std::strerror(errno));
    }
    char magic[4] = {};
    if (!stream.read(magic, sizeof magic) || !Imf::isImfMagic(magic))
        return fileFailure(path, "not an OpenEXR file");
    stream.seekg(0);

    try {
        Imf::StdIFStream exrStream(stream, path.c_str());
        Imf::InputFile file(exrStream);
        const Imf::Header& header = file.header();
        const std::string missing = missingColourChannels(header.channels());
        if (!missing.empty()) return fileFailure(path, "missing colour channels " + missing);

        const Imath::Box2i dataWindow = header.dataWindow();
        const int64_t width = int64_t(dataWindow.max.x) - dataWindow.min.x + 1;
        const int64_t height = int64_t(dataWindow.max.y) - dataWindow.min.y + 1;
        // OpenEXR has validated the window (min <= max); only the allocation can overflow.
        if (uint64_t(height) > SIZE_MAX / kChannels / sizeof(float) / uint64_t(width))
            return fileFailure(path, "data window is too large");

        Image image{uint32_t(width), uint32_t(height)};
        const bool alphaPresent = header.channels().findChannel("A") != nullptr;
        file.setFrameBuffer(
            rgbaFrameBuffer(image.rgba.data(), dataWindow, image.width, alphaPresent));
        file.readPixels(dataWindow.min.y, dataWindow.max.y);
        return image;
    } catch (const std::exception& e) {  // Iex::BaseExc, and std::bad_alloc for huge files
        return fileFailure(path, e.what());
    }
}

Result<ExrNumbers> readExrNumbers(const std::string& path) {
    std::ifstream stream(path, std::ios::binary);
    if (!stream) return fileFailure(path, errno == ENOENT ? "no such file" : std::string("cannot open file: ") + std::strerror(errno));
    try {
        Imf::StdIFStream exrStream(stream, path.c_str());
        Imf::InputFile file(exrStream);
        ExrNumbers numbers;
        for (auto it = file.header().begin(); it != file.header().end(); ++it)
            if (const auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&it.attribute())) numbers[it.name()] = d->value();
        return numbers;
    } catch (const std::exception& e) {
        return fileFailure(path, e.what());
    }
}

}  // namespace irad
