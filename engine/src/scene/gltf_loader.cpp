// glTF 2.0 -> irad::Scene, following conventions.md §1. tinygltf parses the JSON and fetches buffers and
// images; everything it leaves unchecked (accessor byte ranges, indices between objects, the
// shape of the node graph) is checked here before a byte is read, so a malformed file yields
// a message naming the file and the object, never an out-of-bounds read.
//
// What validateScene() checks instead (it applies to scenes built in memory too): vertex
// indices against the vertex count, attribute counts, finite values, material indices, and
// that something emits.
//
// Read: TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN primitives (the last two as lists); POSITION
// and NORMAL as float VEC3, TEXCOORD_0 as float or normalized unsigned VEC2; sparse accessors;
// node matrices and TRS; perspective and orthographic cameras; KHR_lights_punctual and
// KHR_materials_emissive_strength; animations of node translation, rotation and scale with
// STEP, LINEAR and CUBICSPLINE samplers, into Scene::nodes and Scene::animations (the scene
// itself is the rest pose; irad/animation.h poses it). Left out, on purpose: POINTS and LINES
// primitives and primitives without POSITION (glTF says such primitives are not rendered),
// skins, morph targets and their "weights" channels, textures read
// through a TEXCOORD other than 0 and textures without a core image source (the material is
// then read without that texture). A file that *requires* any other extension is refused.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include "irad/scene.h"

namespace irad {
namespace {

// Elements of an accessor without a bufferView, which glTF fills with zeros (before sparse
// substitutions): the count in the JSON alone would otherwise decide the allocation. Data from
// a buffer needs no such bound: it is in the file.
constexpr size_t kMaxZeroFilledElements = size_t(1) << 24;

// tinygltf quotes whole data URIs in some messages.
std::string abbreviated(const std::string& text) {
    const size_t limit = 200;
    return text.size() <= limit ? text : text.substr(0, limit) + "...";
}

std::string firstLineTrimmed(const std::string& text) {
    const char* space = " \t\r\n";
    size_t begin = text.find_first_not_of(space);
    if (begin == std::string::npos) return {};
    size_t end = text.find_first_of("\r\n", begin);
    std::string line = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    return line.substr(0, line.find_last_not_of(space) + 1);
}

// "mesh 'floor'" for named meshes, "mesh 3" otherwise; validate_scene.cpp words it alike.
std::string describeMesh(int index, const std::string& name) {
    return name.empty() ? "mesh " + std::to_string(index) : "mesh '" + name + "'";
}

// "node 4 ('lamp')" for named objects, "node 4" otherwise.
std::string describe(const char* kind, int index, const std::string& name) {
    std::string text = std::string(kind) + " " + std::to_string(index);
    return name.empty() ? text : text + " ('" + name + "')";
}

// A number from the file as a person would write it: 0.5, 1e+30, nan.
std::string formatNumber(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

template <class T>
bool inRange(int index, const std::vector<T>& items) {
    return index >= 0 && size_t(index) < items.size();
}

// ---------------------------------------------------------------------------------------------
// The file: read whole, then told apart by its magic (a .glb that lacks it is an error).

uint32_t littleEndian32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

bool hasGlbMagic(const std::vector<unsigned char>& bytes) {
    return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

bool hasGlbExtension(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return extension == ".glb";
}

Result<std::vector<unsigned char>> readWholeFile(const std::string& path) {
    std::error_code error;
    if (!std::filesystem::exists(path, error)) return Status::failure(ErrorCode::File, path + ": no such file");
    if (std::filesystem::is_directory(path, error))
        return Status::failure(ErrorCode::File, path + ": is a directory, not a glTF file");
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const std::streamoff size = in ? std::streamoff(in.tellg()) : -1;
    if (size < 0) return Status::failure(ErrorCode::File, path + ": could not be opened");
    if (size == 0) return Status::failure(ErrorCode::File, path + ": the file is empty");
    // tinygltf takes the length as an unsigned int.
    if (uint64_t(size) > std::numeric_limits<unsigned int>::max())
        return Status::failure(ErrorCode::File, path + ": larger than 4 GiB, which glTF readers cannot take");
    std::vector<unsigned char> bytes(static_cast<size_t>(size));
    in.seekg(0);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) return Status::failure(ErrorCode::File, path + ": could not be read");
    return bytes;
}

// tinygltf compares the declared length with the file too, but says only "Invalid glTF
// binary."; a cut-off download deserves a plainer message.
Status checkGlbHeader(const std::string& path, const std::vector<unsigned char>& bytes) {
    const size_t headerSize = 12;
    if (bytes.size() < headerSize)
        return Status::failure(ErrorCode::File, path + ": truncated GLB: " + std::to_string(bytes.size()) +
                               " bytes, fewer than the 12-byte header");
    uint32_t version = littleEndian32(bytes.data() + 4);
    if (version != 2)
        return Status::failure(ErrorCode::File, path + ": GLB version " + std::to_string(version) +
                               "; only glTF 2.0 is supported");
    uint32_t declared = littleEndian32(bytes.data() + 8);
    if (declared > bytes.size())
        return Status::failure(ErrorCode::File, path + ": truncated GLB: the header declares " +
                               std::to_string(declared) + " bytes but the file has " +
                               std::to_string(bytes.size()));
    return {};
}

// tinygltf decodes an image stored in a bufferView from `buffer.data[byteOffset]` on, for
// `byteLength` bytes, without checking that range against the buffer. So images from
// bufferViews are left undecoded here and decoded after the converter has bounds-checked the
// view (decodeImageInBufferView); images from files and data URIs go to tinygltf's own decoder (stb_image,
// expanded to 4 channels).
bool decodeUnlessInBufferView(tinygltf::Image* image, const int index, std::string* err,
                              std::string* warn, int width, int height,
                              const unsigned char* bytes, int size, void*) {
    if (image->bufferView >= 0) return true;
    return tinygltf::LoadImageData(image, index, err, warn, width, height, bytes, size, nullptr);
}

struct ParsedFile {
    tinygltf::Model model;
    std::string warnings;  // tinygltf's; names images whose files it could not read
};

Result<ParsedFile> parseGltf(const std::string& path) {
    auto bytes = readWholeFile(path);
    if (!bytes) return bytes.status();
    bool binary = hasGlbMagic(*bytes);
    if (!binary && hasGlbExtension(path))
        return Status::failure(ErrorCode::File, path + ": not a binary glTF file (it does not start with 'glTF')");
    if (binary) {
        Status header = checkGlbHeader(path, *bytes);
        if (!header) return header;
    }

    size_t slash = path.find_last_of('/');
    std::string baseDir = slash == std::string::npos ? "" : path.substr(0, slash);
    tinygltf::TinyGLTF parser;
    parser.SetImageLoader(&decodeUnlessInBufferView, nullptr);
    ParsedFile parsed;
    std::string error;
    bool loaded = false;
    // tinygltf reports most problems through `error`, but a few malformed inputs reach a
    // throwing std::vector::at inside it.
    try {
        auto size = static_cast<unsigned int>(bytes->size());
        loaded = binary ? parser.LoadBinaryFromMemory(&parsed.model, &error, &parsed.warnings,
                                                      bytes->data(), size, baseDir)
                        : parser.LoadASCIIFromString(
                              &parsed.model, &error, &parsed.warnings,
                              reinterpret_cast<const char*>(bytes->data()), size, baseDir);
    } catch (const std::exception& e) {
        error = e.what();
    }
    if (!loaded) {
        std::string reason = abbreviated(firstLineTrimmed(error.empty() ? parsed.warnings : error));
        return Status::failure(ErrorCode::File, path + ": " + (reason.empty() ? "tinygltf could not read it" : reason));
    }
    return parsed;
}

// ---------------------------------------------------------------------------------------------
// Accessor formats and component decoding (glTF data is little-endian).

size_t componentSize(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;
        default: return 0;
    }
}

const char* componentTypeName(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "DOUBLE";
        default: return "an unknown component type";
    }
}

const char* typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "an unknown type";
    }
}

// "VEC2 of normalized UNSIGNED_BYTE"
std::string formatName(const tinygltf::Accessor& accessor) {
    return std::string(typeName(accessor.type)) + " of " + (accessor.normalized ? "normalized " : "") +
           componentTypeName(accessor.componentType);
}

bool isIndexComponentType(int componentType) {
    return componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
           componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
           componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

uint32_t decodeUnsigned(const unsigned char* p, int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return uint32_t(p[0]) | uint32_t(p[1]) << 8;
        default: return littleEndian32(p);
    }
}

// A float component, or an unsigned normalized one mapped to [0, 1] as glTF defines.
float decodeFloatOrUnorm(const unsigned char* p, int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return float(p[0]) / 255.0f;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return float(decodeUnsigned(p, componentType)) / 65535.0f;
        default: {
            uint32_t bits = littleEndian32(p);
            float value;
            std::memcpy(&value, &bits, sizeof value);
            return value;
        }
    }
}

std::vector<uint32_t> sequentialIndices(size_t count) {
    std::vector<uint32_t> indices(count);
    for (size_t i = 0; i < count; ++i) indices[i] = uint32_t(i);
    return indices;
}

// Strips and fans as triangle lists, with glTF's vertex order so that every triangle keeps
// the strip's (or fan's) orientation.
std::vector<uint32_t> triangleList(const std::vector<uint32_t>& vertices, int mode) {
    if (mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) return vertices;
    std::vector<uint32_t> list;
    for (size_t i = 0; i + 2 < vertices.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN)
            list.insert(list.end(), {vertices[i + 1], vertices[i + 2], vertices[0]});
        else if (i % 2 == 0)
            list.insert(list.end(), {vertices[i], vertices[i + 1], vertices[i + 2]});
        else
            list.insert(list.end(), {vertices[i], vertices[i + 2], vertices[i + 1]});
    }
    return list;
}

bool isTriangleMode(int mode) {
    return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
           mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

// ---------------------------------------------------------------------------------------------
// Transforms.

Mat4 toMat4(const glm::dmat4& matrix) {
    Mat4 out;
    for (int column = 0; column < 4; ++column)
        for (int row = 0; row < 4; ++row) out.m[size_t(column * 4 + row)] = float(matrix[column][row]);
    return out;
}

Vec3 toVec3(const glm::dvec3& v) { return {float(v.x), float(v.y), float(v.z)}; }

// The camera's frame without scale or shear: -Z (the view direction) is kept, +Y is made
// orthogonal to it, +X completes a right-handed frame.
std::optional<glm::dmat4> orthonormalFrame(const glm::dmat4& world) {
    glm::dvec3 z(world[2]), y(world[1]);
    if (glm::length(z) == 0.0) return std::nullopt;
    z = glm::normalize(z);
    y -= glm::dot(y, z) * z;
    if (glm::length(y) == 0.0) return std::nullopt;
    y = glm::normalize(y);
    glm::dmat4 frame(1.0);
    frame[0] = glm::dvec4(glm::cross(y, z), 0.0);
    frame[1] = glm::dvec4(y, 0.0);
    frame[2] = glm::dvec4(z, 0.0);
    frame[3] = world[3];
    return frame;
}

// ---------------------------------------------------------------------------------------------

class GltfConverter {
public:
    GltfConverter(const ParsedFile& parsed, const std::string& path)
        : model_(parsed.model), warnings_(parsed.warnings), path_(path),
          imageReferenced_(parsed.model.images.size(), false) {}

    Result<Scene> convert();

private:
    Status fail(const std::string& what) const { return Status::failure(ErrorCode::InvalidScene, path_ + ": " + what); }

    Status checkRequiredExtensions() const;

    // Accessors.
    struct ElementBytes {
        const unsigned char* first = nullptr;
        size_t stride = 0;
    };
    Result<ElementBytes> locateElements(int viewIndex, size_t byteOffset, size_t count,
                                        size_t elementSize, bool honourStride,
                                        const std::string& who) const;
    Result<const tinygltf::Accessor*> findAccessor(int index, const std::string& role) const;
    template <class T, class Decode>
    Result<std::vector<T>> readComponents(int index, const std::string& who, Decode decode) const;
    template <class T, class Decode>
    Status applySparse(const tinygltf::Accessor& accessor, const std::string& who, Decode decode,
                       std::vector<T>& components) const;
    Result<std::vector<Vec3>> readVec3Floats(int index, const std::string& role) const;
    Result<std::vector<Vec2>> readTexcoords(int index, const std::string& role) const;
    Result<std::vector<uint32_t>> readIndices(int index, const std::string& role) const;

    // Meshes, materials, images.
    Result<Mesh> convertMesh(int meshIndex) const;
    Result<Primitive> convertPrimitive(const tinygltf::Primitive& primitive, const std::string& who) const;
    Result<TextureRef> convertTextureRef(const tinygltf::TextureInfo& info, const std::string& who);
    Result<float> emissiveStrength(const tinygltf::Material& material, const std::string& who) const;
    Result<Material> convertMaterial(int materialIndex);
    void giveDefaultMaterialAnIndex();
    Result<TextureImage> convertImage(int imageIndex) const;
    Result<tinygltf::Image> decodeImageInBufferView(int imageIndex) const;
    std::string whyImageIsMissing(const tinygltf::Image& image) const;

    // Nodes.
    Result<std::vector<int>> sceneRoots() const;
    Result<glm::dmat4> localTransform(int nodeIndex) const;
    Status walkNodes(const std::vector<int>& roots);
    Status placeNodeContents(int nodeIndex, const glm::dmat4& world);
    Result<int> punctualLightIndex(int nodeIndex) const;
    Result<Light> convertLight(int lightIndex, int nodeIndex, const glm::dmat4& world) const;
    Result<Camera> convertCamera(int cameraIndex, int nodeIndex, const glm::dmat4& world) const;

    // Animations (after the nodes: they need what each node places).
    Result<std::vector<float>> readAnimationFloats(int index, const std::string& role, int type,
                                                   bool normalizedAllowed) const;
    Result<SceneNode> convertNode(int nodeIndex) const;
    Status convertAnimations();

    const tinygltf::Model& model_;
    const std::string& warnings_;
    const std::string& path_;
    std::vector<bool> imageReferenced_;  // by a material's texture: must have decoded pixels
    std::vector<std::pair<int, Camera>> camerasByNode_;
    // Per glTF node: its parent in the default scene's trees (-1: a root or not in the scene)
    // and the instances and lights it placed, for Scene::nodes.
    std::vector<int> nodeParent_;
    std::vector<std::vector<int>> nodeInstances_, nodeLights_;
    Scene scene_;
};

Status GltfConverter::checkRequiredExtensions() const {
    for (const std::string& extension : model_.extensionsRequired)
        if (extension != "KHR_lights_punctual" && extension != "KHR_materials_emissive_strength")
            return fail("the file requires extension " + extension + ", which irad does not support");
    return {};
}

// Where `count` elements of `elementSize` bytes start and how far apart they lie, once the
// view is known to lie inside its buffer and the elements inside the view.
Result<GltfConverter::ElementBytes> GltfConverter::locateElements(
    int viewIndex, size_t byteOffset, size_t count, size_t elementSize, bool honourStride,
    const std::string& who) const {
    if (!inRange(viewIndex, model_.bufferViews))
        return fail(who + " refers to bufferView " + std::to_string(viewIndex) +
                    ", which does not exist (bufferViews: " + std::to_string(model_.bufferViews.size()) + ")");
    const tinygltf::BufferView& view = model_.bufferViews[size_t(viewIndex)];
    std::string viewName = "bufferView " + std::to_string(viewIndex);
    if (!inRange(view.buffer, model_.buffers))
        return fail(viewName + " (read by " + who + ") refers to buffer " + std::to_string(view.buffer) +
                    ", which does not exist (buffers: " + std::to_string(model_.buffers.size()) + ")");
    const std::vector<unsigned char>& data = model_.buffers[size_t(view.buffer)].data;
    std::string bufferName = "buffer " + std::to_string(view.buffer);
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
        return fail(viewName + " (read by " + who + ") reads past the end of " + bufferName + ": bytes " +
                    std::to_string(view.byteOffset) + " + " + std::to_string(view.byteLength) +
                    " of " + std::to_string(data.size()));

    size_t stride = honourStride && view.byteStride != 0 ? view.byteStride : elementSize;
    if (stride < elementSize)
        return fail(viewName + " has byteStride " + std::to_string(stride) + ", less than the " +
                    std::to_string(elementSize) + "-byte elements of " + who);
    // The last element starts (count - 1) strides after the first; written to stay clear of
    // overflow for any count the JSON may hold.
    size_t room = byteOffset <= view.byteLength ? view.byteLength - byteOffset : 0;
    bool fits = byteOffset <= view.byteLength &&
                (count == 0 ||
                 (elementSize <= room && count - 1 <= (room - elementSize) / std::max<size_t>(stride, 1)));
    if (!fits)
        return fail(who + " reads past the end of " + viewName + " of " + bufferName + ": " +
                    std::to_string(count) + " elements of " + std::to_string(elementSize) +
                    " bytes from offset " + std::to_string(byteOffset) + ", the view has " +
                    std::to_string(view.byteLength) + " bytes");
    return ElementBytes{data.data() + view.byteOffset + byteOffset, stride};
}

Result<const tinygltf::Accessor*> GltfConverter::findAccessor(int index, const std::string& role) const {
    if (!inRange(index, model_.accessors))
        return fail(role + " refers to accessor " + std::to_string(index) +
                    ", which does not exist (accessors: " + std::to_string(model_.accessors.size()) + ")");
    return &model_.accessors[size_t(index)];
}

// All components of an accessor whose format the caller has checked, in element order;
// zeros where glTF says so (no bufferView), then the sparse substitutions.
template <class T, class Decode>
Result<std::vector<T>> GltfConverter::readComponents(int index, const std::string& who, Decode decode) const {
    const tinygltf::Accessor& accessor = model_.accessors[size_t(index)];
    const size_t components = size_t(tinygltf::GetNumComponentsInType(uint32_t(accessor.type)));
    const size_t size = componentSize(accessor.componentType);
    ElementBytes bytes;
    if (accessor.bufferView >= 0) {
        auto located = locateElements(accessor.bufferView, accessor.byteOffset, accessor.count,
                                      components * size, true, who);
        if (!located) return located.status();
        bytes = *located;
    } else if (accessor.count > kMaxZeroFilledElements) {
        return fail(who + " has no bufferView and " + std::to_string(accessor.count) +
                    " elements, more than the " + std::to_string(kMaxZeroFilledElements) +
                    " zeros irad fills in");
    }

    std::vector<T> values(accessor.count * components, T{});
    if (bytes.first)
        for (size_t i = 0; i < accessor.count; ++i)
            for (size_t c = 0; c < components; ++c)
                values[i * components + c] = decode(bytes.first + i * bytes.stride + c * size);
    if (accessor.sparse.isSparse) {
        Status sparse = applySparse(accessor, who, decode, values);
        if (!sparse) return sparse;
    }
    return values;
}

template <class T, class Decode>
Status GltfConverter::applySparse(const tinygltf::Accessor& accessor, const std::string& who,
                                  Decode decode, std::vector<T>& values) const {
    const auto& sparse = accessor.sparse;
    if (sparse.count < 0 || size_t(sparse.count) > accessor.count)
        return fail(who + " has a sparse count of " + std::to_string(sparse.count) + " for " +
                    std::to_string(accessor.count) + " elements");
    if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0)
        return fail(who + " has a negative sparse byteOffset");
    if (!isIndexComponentType(sparse.indices.componentType))
        return fail(who + " has sparse indices of " + componentTypeName(sparse.indices.componentType) +
                    "; expected UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    const size_t count = size_t(sparse.count);
    const size_t indexSize = componentSize(sparse.indices.componentType);
    const size_t components = size_t(tinygltf::GetNumComponentsInType(uint32_t(accessor.type)));
    const size_t size = componentSize(accessor.componentType);
    // Sparse data is tightly packed: glTF forbids byteStride on these views.
    auto indices = locateElements(sparse.indices.bufferView, size_t(sparse.indices.byteOffset), count,
                                  indexSize, false, who + " sparse indices");
    if (!indices) return indices.status();
    auto substitutes = locateElements(sparse.values.bufferView, size_t(sparse.values.byteOffset), count,
                                      components * size, false, who + " sparse values");
    if (!substitutes) return substitutes.status();
    for (size_t k = 0; k < count; ++k) {
        uint32_t element = decodeUnsigned(indices->first + k * indexSize, sparse.indices.componentType);
        if (element >= accessor.count)
            return fail(who + " has sparse index " + std::to_string(element) + ", out of range (count " +
                        std::to_string(accessor.count) + ")");
        for (size_t c = 0; c < components; ++c)
            values[element * components + c] = decode(substitutes->first + k * components * size + c * size);
    }
    return {};
}

Result<std::vector<Vec3>> GltfConverter::readVec3Floats(int index, const std::string& role) const {
    auto accessor = findAccessor(index, role);
    if (!accessor) return accessor.status();
    std::string who = "accessor " + std::to_string(index) + " (" + role + ")";
    const tinygltf::Accessor& a = **accessor;
    if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        return fail(who + " is " + formatName(a) + "; expected VEC3 of FLOAT");
    auto floats = readComponents<float>(index, who, [](const unsigned char* p) {
        return decodeFloatOrUnorm(p, TINYGLTF_COMPONENT_TYPE_FLOAT);
    });
    if (!floats) return floats.status();
    std::vector<Vec3> vectors(a.count);
    for (size_t i = 0; i < a.count; ++i) vectors[i] = {(*floats)[3 * i], (*floats)[3 * i + 1], (*floats)[3 * i + 2]};
    return vectors;
}

Result<std::vector<Vec2>> GltfConverter::readTexcoords(int index, const std::string& role) const {
    auto accessor = findAccessor(index, role);
    if (!accessor) return accessor.status();
    std::string who = "accessor " + std::to_string(index) + " (" + role + ")";
    const tinygltf::Accessor& a = **accessor;
    bool unorm = a.normalized && (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                  a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    if (a.type != TINYGLTF_TYPE_VEC2 || !(unorm || a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT))
        return fail(who + " is " + formatName(a) +
                    "; expected VEC2 of FLOAT, normalized UNSIGNED_BYTE or normalized UNSIGNED_SHORT");
    const int componentType = a.componentType;
    auto floats = readComponents<float>(index, who, [componentType](const unsigned char* p) {
        return decodeFloatOrUnorm(p, componentType);
    });
    if (!floats) return floats.status();
    std::vector<Vec2> uvs(a.count);
    for (size_t i = 0; i < a.count; ++i) uvs[i] = {(*floats)[2 * i], (*floats)[2 * i + 1]};
    return uvs;
}

Result<std::vector<uint32_t>> GltfConverter::readIndices(int index, const std::string& role) const {
    auto accessor = findAccessor(index, role);
    if (!accessor) return accessor.status();
    std::string who = "accessor " + std::to_string(index) + " (" + role + ")";
    const tinygltf::Accessor& a = **accessor;
    if (a.type != TINYGLTF_TYPE_SCALAR || !isIndexComponentType(a.componentType))
        return fail(who + " is " + formatName(a) +
                    "; expected SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    const int componentType = a.componentType;
    return readComponents<uint32_t>(index, who, [componentType](const unsigned char* p) {
        return decodeUnsigned(p, componentType);
    });
}

Result<Primitive> GltfConverter::convertPrimitive(const tinygltf::Primitive& primitive,
                                                  const std::string& who) const {
    Primitive out;
    out.material = primitive.material;  // its range is validateScene's to check
    auto positions = readVec3Floats(primitive.attributes.at("POSITION"), who + " POSITION");
    if (!positions) return positions.status();
    out.positions = std::move(*positions);

    auto normal = primitive.attributes.find("NORMAL");
    if (normal != primitive.attributes.end()) {
        auto normals = readVec3Floats(normal->second, who + " NORMAL");
        if (!normals) return normals.status();
        out.normals = std::move(*normals);
    }
    auto texcoord = primitive.attributes.find("TEXCOORD_0");
    if (texcoord != primitive.attributes.end()) {
        auto uvs = readTexcoords(texcoord->second, who + " TEXCOORD_0");
        if (!uvs) return uvs.status();
        out.uvs = std::move(*uvs);
    }

    std::vector<uint32_t> vertices;
    if (primitive.indices >= 0) {
        auto indices = readIndices(primitive.indices, who + " indices");
        if (!indices) return indices.status();
        vertices = std::move(*indices);
    } else {
        vertices = sequentialIndices(out.positions.size());
    }
    out.indices = triangleList(vertices, primitive.mode);
    return out;
}

Result<Mesh> GltfConverter::convertMesh(int meshIndex) const {
    const tinygltf::Mesh& mesh = model_.meshes[size_t(meshIndex)];
    Mesh out;
    out.name = mesh.name;
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const tinygltf::Primitive& primitive = mesh.primitives[p];
        // glTF: primitives without POSITION are not rendered; points and lines have no area.
        if (!isTriangleMode(primitive.mode) || primitive.attributes.count("POSITION") == 0) continue;
        auto converted = convertPrimitive(primitive, describeMesh(meshIndex, mesh.name) +
                                                         " primitive " + std::to_string(p));
        if (!converted) return converted.status();
        out.primitives.push_back(std::move(*converted));
    }
    return out;
}

Result<TextureRef> GltfConverter::convertTextureRef(const tinygltf::TextureInfo& info, const std::string& who) {
    // irad interpolates TEXCOORD_0 only; a texture read through another set is left out.
    if (info.index < 0 || info.texCoord != 0) return TextureRef{};
    if (!inRange(info.index, model_.textures))
        return fail(who + " uses texture " + std::to_string(info.index) + ", which does not exist (textures: " +
                    std::to_string(model_.textures.size()) + ")");
    const tinygltf::Texture& texture = model_.textures[size_t(info.index)];
    // No core source: the image is only in an extension (KHR_texture_basisu, ...).
    if (texture.source < 0) return TextureRef{};
    if (!inRange(texture.source, model_.images))
        return fail("texture " + std::to_string(info.index) + " uses image " + std::to_string(texture.source) +
                    ", which does not exist (images: " + std::to_string(model_.images.size()) + ")");

    TextureRef ref;
    ref.image = texture.source;
    imageReferenced_[size_t(texture.source)] = true;
    if (texture.sampler < 0) return ref;  // glTF's default: repeat, filter up to the renderer
    if (!inRange(texture.sampler, model_.samplers))
        return fail("texture " + std::to_string(info.index) + " uses sampler " + std::to_string(texture.sampler) +
                    ", which does not exist (samplers: " + std::to_string(model_.samplers.size()) + ")");
    const tinygltf::Sampler& sampler = model_.samplers[size_t(texture.sampler)];
    auto wrap = [&](int mode, const char* axis) -> Result<Wrap> {
        switch (mode) {
            case TINYGLTF_TEXTURE_WRAP_REPEAT: return Wrap::Repeat;
            case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Wrap::ClampToEdge;
            case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Wrap::MirroredRepeat;
            default:
                return fail("sampler " + std::to_string(texture.sampler) + " has " + axis + " " +
                            std::to_string(mode) + ", not a glTF wrap mode");
        }
    };
    auto wrapS = wrap(sampler.wrapS, "wrapS");
    if (!wrapS) return wrapS.status();
    auto wrapT = wrap(sampler.wrapT, "wrapT");
    if (!wrapT) return wrapT.status();
    ref.wrapS = *wrapS;
    ref.wrapT = *wrapT;
    ref.filter = sampler.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ? Filter::Nearest : Filter::Linear;
    return ref;
}

Result<float> GltfConverter::emissiveStrength(const tinygltf::Material& material, const std::string& who) const {
    auto extension = material.extensions.find("KHR_materials_emissive_strength");
    if (extension == material.extensions.end() || !extension->second.Has("emissiveStrength")) return 1.0f;
    const tinygltf::Value& strength = extension->second.Get("emissiveStrength");
    if (!strength.IsNumber()) return fail(who + ": KHR_materials_emissive_strength.emissiveStrength is not a number");
    return float(strength.GetNumberAsDouble());
}

Result<Material> GltfConverter::convertMaterial(int materialIndex) {
    const tinygltf::Material& material = model_.materials[size_t(materialIndex)];
    const std::string who = describe("material", materialIndex, material.name);
    const tinygltf::PbrMetallicRoughness& pbr = material.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4)
        return fail(who + " has a baseColorFactor of " + std::to_string(pbr.baseColorFactor.size()) +
                    " numbers; expected 4");
    // tinygltf fills in [0, 0, 0] when the file has none.
    if (material.emissiveFactor.size() != 3)
        return fail(who + " has an emissiveFactor of " + std::to_string(material.emissiveFactor.size()) +
                    " numbers; expected 3");

    Material out;
    out.name = material.name;
    out.baseColor = toVec3({pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]});
    out.metallic = float(pbr.metallicFactor);
    out.roughness = float(pbr.roughnessFactor);
    out.emissive = toVec3({material.emissiveFactor[0], material.emissiveFactor[1], material.emissiveFactor[2]});
    out.doubleSided = material.doubleSided;
    auto strength = emissiveStrength(material, who);
    if (!strength) return strength.status();
    out.emissiveStrength = *strength;

    auto readSlot = [&](const tinygltf::TextureInfo& info, const char* slot, TextureRef& ref) -> Status {
        auto converted = convertTextureRef(info, who + " " + slot);
        if (!converted) return converted.status();
        ref = *converted;
        return {};
    };
    Status base = readSlot(pbr.baseColorTexture, "baseColorTexture", out.baseColorTexture);
    if (!base) return base;
    Status metallic = readSlot(pbr.metallicRoughnessTexture, "metallicRoughnessTexture", out.metallicRoughnessTexture);
    if (!metallic) return metallic;
    Status emissive = readSlot(material.emissiveTexture, "emissiveTexture", out.emissiveTexture);
    if (!emissive) return emissive;
    return out;
}

// A glTF primitive without a material uses the format's default material, which is fully
// metallic (metallicFactor 1). Primitive::material = -1 means Material{}, which is diffuse, so
// such primitives get an explicit material with glTF's defaults, after the file's own.
void GltfConverter::giveDefaultMaterialAnIndex() {
    const int index = int(scene_.materials.size());
    bool used = false;
    for (Mesh& mesh : scene_.meshes)
        for (Primitive& p : mesh.primitives)
            if (p.material < 0) {
                p.material = index;
                used = true;
            }
    if (!used) return;
    Material gltfDefault;
    gltfDefault.metallic = 1.0f;
    gltfDefault.roughness = 1.0f;
    gltfDefault.name = "glTF default material";
    scene_.materials.push_back(gltfDefault);
}

// tinygltf keeps going when an image file cannot be read, with a warning naming the file.
std::string GltfConverter::whyImageIsMissing(const tinygltf::Image& image) const {
    size_t begin = 0;
    while (begin < warnings_.size()) {
        size_t end = warnings_.find('\n', begin);
        if (end == std::string::npos) end = warnings_.size();
        std::string line = firstLineTrimmed(warnings_.substr(begin, end - begin));
        if (!image.uri.empty() && line.find(image.uri) != std::string::npos) return line;
        begin = end + 1;
    }
    return "the file could not be read";
}

Result<tinygltf::Image> GltfConverter::decodeImageInBufferView(int imageIndex) const {
    const tinygltf::Image& image = model_.images[size_t(imageIndex)];
    const std::string who = describe("image", imageIndex, image.name);
    // tinygltf has checked that the view exists.
    const size_t size = model_.bufferViews[size_t(image.bufferView)].byteLength;
    if (size == 0) return fail(who + " is stored in an empty bufferView");
    if (size > size_t(std::numeric_limits<int>::max())) return fail(who + " is larger than 2 GiB");
    auto bytes = locateElements(image.bufferView, 0, 1, size, false, who);
    if (!bytes) return bytes.status();
    tinygltf::Image decoded = image;
    std::string error, warning;
    if (!tinygltf::LoadImageData(&decoded, imageIndex, &error, &warning, image.width, image.height,
                                 bytes->first, int(size), nullptr))
        return fail(who + " could not be decoded: " + firstLineTrimmed(error));
    return decoded;
}

// Texels as 8-bit RGBA. Images no material uses are not kept (an empty TextureImage holds
// their place, so image indices stay those of the file).
Result<TextureImage> GltfConverter::convertImage(int imageIndex) const {
    const tinygltf::Image& image = model_.images[size_t(imageIndex)];
    TextureImage out;
    out.name = image.name.empty() ? image.uri : image.name;
    if (!imageReferenced_[size_t(imageIndex)]) return out;
    std::string who = "image " + std::to_string(imageIndex) + " ('" + (image.uri.empty() ? out.name : image.uri) + "')";

    tinygltf::Image decoded;
    if (image.bufferView >= 0) {
        auto fromView = decodeImageInBufferView(imageIndex);
        if (!fromView) return fromView.status();
        decoded = std::move(*fromView);
    }
    const tinygltf::Image& pixels = image.bufferView >= 0 ? decoded : image;
    if (pixels.image.empty()) return fail(who + " could not be loaded: " + whyImageIsMissing(image));

    const int components = pixels.component, bytesPerChannel = pixels.bits / 8;
    if (components < 1 || components > 4 || (pixels.bits != 8 && pixels.bits != 16) || pixels.width < 1 ||
        pixels.height < 1)
        return fail(who + " has " + std::to_string(components) + " channels of " + std::to_string(pixels.bits) +
                    " bits; expected 1 to 4 channels of 8 or 16 bits");
    const size_t texels = size_t(pixels.width) * size_t(pixels.height);
    if (pixels.image.size() != texels * size_t(components * bytesPerChannel))
        return fail(who + " decoded to " + std::to_string(pixels.image.size()) + " bytes, not " +
                    std::to_string(pixels.width) + " x " + std::to_string(pixels.height) + " texels");

    auto channel = [&](size_t texel, int c) -> uint8_t {
        const unsigned char* p = pixels.image.data() + (texel * size_t(components) + size_t(c)) * size_t(bytesPerChannel);
        if (bytesPerChannel == 1) return *p;
        uint16_t wide;  // stb_image returns 16-bit texels in the machine's byte order
        std::memcpy(&wide, p, sizeof wide);
        return uint8_t((uint32_t(wide) * 255u + 32767u) / 65535u);
    };
    out.width = uint32_t(pixels.width);
    out.height = uint32_t(pixels.height);
    out.rgba.resize(texels * 4);
    for (size_t t = 0; t < texels; ++t) {
        uint8_t* rgba = &out.rgba[t * 4];
        // Grey (+alpha) images spread their first channel over red, green and blue.
        bool grey = components < 3;
        rgba[0] = channel(t, 0);
        rgba[1] = grey ? rgba[0] : channel(t, 1);
        rgba[2] = grey ? rgba[0] : channel(t, 2);
        rgba[3] = components == 2 ? channel(t, 1) : components == 4 ? channel(t, 3) : 255;
    }
    return out;
}

// The default scene's roots, else those of scenes[0], else every node that no node lists as a
// child.
Result<std::vector<int>> GltfConverter::sceneRoots() const {
    if (model_.defaultScene >= 0 && !inRange(model_.defaultScene, model_.scenes))
        return fail("the default scene " + std::to_string(model_.defaultScene) +
                    " does not exist (scenes: " + std::to_string(model_.scenes.size()) + ")");
    if (!model_.scenes.empty()) return model_.scenes[size_t(std::max(model_.defaultScene, 0))].nodes;

    std::vector<bool> isChild(model_.nodes.size(), false);
    for (const tinygltf::Node& node : model_.nodes)
        for (int child : node.children)
            if (inRange(child, model_.nodes)) isChild[size_t(child)] = true;
    std::vector<int> roots;
    for (size_t n = 0; n < model_.nodes.size(); ++n)
        if (!isChild[n]) roots.push_back(int(n));
    return roots;
}

Result<glm::dmat4> GltfConverter::localTransform(int nodeIndex) const {
    const tinygltf::Node& node = model_.nodes[size_t(nodeIndex)];
    const std::string who = describe("node", nodeIndex, node.name);
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16)
            return fail(who + " has a matrix of " + std::to_string(node.matrix.size()) + " numbers; expected 16");
        return glm::make_mat4(node.matrix.data());  // both column-major
    }
    auto expectSize = [&](const std::vector<double>& values, size_t size, const char* what) -> Status {
        if (!values.empty() && values.size() != size)
            return fail(who + " has a " + what + " of " + std::to_string(values.size()) + " numbers; expected " +
                        std::to_string(size));
        return {};
    };
    for (Status s : {expectSize(node.translation, 3, "translation"), expectSize(node.rotation, 4, "rotation"),
                     expectSize(node.scale, 3, "scale")})
        if (!s) return s;

    glm::dmat4 matrix(1.0);
    if (!node.translation.empty())
        matrix = glm::translate(matrix, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (!node.rotation.empty()) {
        // glTF stores x, y, z, w; glm's constructor takes w first.
        glm::dquat rotation(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        double length = glm::length(rotation);
        if (!(length > 0.0)) return fail(who + " has a rotation quaternion of zero or non-finite length");
        matrix *= glm::mat4_cast(rotation / length);
    }
    if (!node.scale.empty()) matrix = glm::scale(matrix, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return matrix;
}

Result<int> GltfConverter::punctualLightIndex(int nodeIndex) const {
    const tinygltf::Node& node = model_.nodes[size_t(nodeIndex)];
    auto extension = node.extensions.find("KHR_lights_punctual");
    if (extension == node.extensions.end() || !extension->second.Has("light")) return -1;
    const tinygltf::Value& light = extension->second.Get("light");
    if (!light.IsNumber() || !inRange(light.GetNumberAsInt(), model_.lights))
        return fail(describe("node", nodeIndex, node.name) +
                    " refers to a KHR_lights_punctual light that does not exist (lights: " +
                    std::to_string(model_.lights.size()) + ")");
    return light.GetNumberAsInt();
}

Result<Light> GltfConverter::convertLight(int lightIndex, int nodeIndex, const glm::dmat4& world) const {
    const tinygltf::Light& light = model_.lights[size_t(lightIndex)];
    const std::string who = describe("light", lightIndex, light.name);
    Light out;
    out.name = light.name;
    if (light.type == "point") out.type = LightType::Point;
    else if (light.type == "spot") out.type = LightType::Spot;
    else if (light.type == "directional") out.type = LightType::Directional;
    else return fail(who + " has type '" + light.type + "'; expected point, spot or directional");
    if (!light.color.empty()) {
        if (light.color.size() != 3)
            return fail(who + " has a color of " + std::to_string(light.color.size()) + " numbers; expected 3");
        out.color = toVec3({light.color[0], light.color[1], light.color[2]});
    }
    out.intensity = float(light.intensity);
    out.innerConeAngle = float(light.spot.innerConeAngle);
    out.outerConeAngle = float(light.spot.outerConeAngle);
    out.position = toVec3(glm::dvec3(world * glm::dvec4(0, 0, 0, 1)));
    glm::dvec3 direction = glm::dmat3(world) * glm::dvec3(0, 0, -1);
    if (glm::length(direction) > 0.0) out.direction = toVec3(glm::normalize(direction));
    else if (out.type != LightType::Point)
        return fail(describe("node", nodeIndex, model_.nodes[size_t(nodeIndex)].name) + " aims " + who +
                    " with a transform that collapses its direction");
    return out;
}

// A perspective camera's yfov is validateScene's to check (it applies to scenes built in code
// too); an orthographic camera's magnifications are checked here, where the file can be named.
Result<Camera> GltfConverter::convertCamera(int cameraIndex, int nodeIndex, const glm::dmat4& world) const {
    const tinygltf::Camera& camera = model_.cameras[size_t(cameraIndex)];
    const tinygltf::Node& node = model_.nodes[size_t(nodeIndex)];
    const std::string who = describe("camera", cameraIndex, camera.name);
    auto frame = orthonormalFrame(world);
    if (!frame) return fail(describe("node", nodeIndex, node.name) + " carries " + who + " with a degenerate transform");
    Camera out;
    out.cameraToWorld = toMat4(*frame);
    out.name = camera.name.empty() ? node.name : camera.name;
    if (camera.type == "perspective") {
        out.yfov = float(camera.perspective.yfov);
        return out;
    }
    if (camera.type != "orthographic")
        return fail(who + " has type '" + camera.type + "'; expected perspective or orthographic");
    const double xmag = camera.orthographic.xmag, ymag = camera.orthographic.ymag;
    // glTF: must not be zero, should not be negative. A negative one would mirror the image.
    if (!(ymag > 0 && std::isfinite(ymag)) || !(xmag > 0 && std::isfinite(xmag)))
        return fail(who + " is orthographic with xmag " + formatNumber(xmag) + ", ymag " + formatNumber(ymag) +
                    "; irad needs both finite and > 0");
    out.projection = Projection::Orthographic;
    out.xmag = float(xmag);
    out.ymag = float(ymag);
    return out;
}

// What one node places in the world: a mesh instance, a camera, a light.
Status GltfConverter::placeNodeContents(int nodeIndex, const glm::dmat4& world) {
    const tinygltf::Node& node = model_.nodes[size_t(nodeIndex)];
    const std::string who = describe("node", nodeIndex, node.name);
    if (node.mesh >= 0) {
        if (!inRange(node.mesh, model_.meshes))
            return fail(who + " uses mesh " + std::to_string(node.mesh) + ", which does not exist (meshes: " +
                        std::to_string(model_.meshes.size()) + ")");
        nodeInstances_[size_t(nodeIndex)].push_back(int(scene_.instances.size()));
        scene_.instances.push_back({node.mesh, toMat4(world), node.name});
    }
    if (node.camera >= 0) {
        if (!inRange(node.camera, model_.cameras))
            return fail(who + " uses camera " + std::to_string(node.camera) + ", which does not exist (cameras: " +
                        std::to_string(model_.cameras.size()) + ")");
        auto camera = convertCamera(node.camera, nodeIndex, world);
        if (!camera) return camera.status();
        camerasByNode_.push_back({nodeIndex, std::move(*camera)});
    }
    auto lightIndex = punctualLightIndex(nodeIndex);
    if (!lightIndex) return lightIndex.status();
    if (*lightIndex >= 0) {
        auto light = convertLight(*lightIndex, nodeIndex, world);
        if (!light) return light.status();
        nodeLights_[size_t(nodeIndex)].push_back(int(scene_.lights.size()));
        scene_.lights.push_back(std::move(*light));
    }
    return {};
}

// Depth first with an explicit stack (no recursion depth for a file to exhaust), composing
// parent * child. glTF nodes form disjoint trees: a node met again is either its own ancestor
// (a cycle) or has a second parent, and both are refused.
Status GltfConverter::walkNodes(const std::vector<int>& roots) {
    enum class Visit : uint8_t { NotYet, OnPath, Done };
    std::vector<Visit> visit(model_.nodes.size(), Visit::NotYet);
    struct Frame {
        int node;
        glm::dmat4 world;
        size_t nextChild;
    };
    std::vector<Frame> path;
    auto enter = [&](int node, const glm::dmat4& parentWorld) -> Status {
        auto local = localTransform(node);
        if (!local) return local.status();
        glm::dmat4 world = parentWorld * *local;
        nodeParent_[size_t(node)] = path.empty() ? -1 : path.back().node;
        Status placed = placeNodeContents(node, world);
        if (!placed) return placed;
        visit[size_t(node)] = Visit::OnPath;
        path.push_back({node, world, 0});
        return {};
    };
    auto checkUnvisited = [&](int node) -> Status {
        if (visit[size_t(node)] == Visit::OnPath)
            return fail("node hierarchy has a cycle through node " + std::to_string(node));
        if (visit[size_t(node)] == Visit::Done)
            return fail("node " + std::to_string(node) +
                        " is reached twice (more than one parent); glTF nodes must form disjoint trees");
        return {};
    };

    for (int root : roots) {
        if (!inRange(root, model_.nodes))
            return fail("the scene lists node " + std::to_string(root) + ", out of range (nodes: " +
                        std::to_string(model_.nodes.size()) + ")");
        Status unvisitedRoot = checkUnvisited(root);
        if (!unvisitedRoot) return unvisitedRoot;
        Status enteredRoot = enter(root, glm::dmat4(1.0));
        if (!enteredRoot) return enteredRoot;
        while (!path.empty()) {
            Frame& top = path.back();
            const std::vector<int>& children = model_.nodes[size_t(top.node)].children;
            if (top.nextChild == children.size()) {
                visit[size_t(top.node)] = Visit::Done;
                path.pop_back();
                continue;
            }
            int child = children[top.nextChild++];
            if (!inRange(child, model_.nodes))
                return fail("node " + std::to_string(top.node) + " has child index " + std::to_string(child) +
                            ", out of range (nodes: " + std::to_string(model_.nodes.size()) + ")");
            Status unvisited = checkUnvisited(child);
            if (!unvisited) return unvisited;
            glm::dmat4 parentWorld = top.world;  // `top` dangles once enter() pushes
            Status entered = enter(child, parentWorld);
            if (!entered) return entered;
        }
    }
    return {};
}

// ---------------------------------------------------------------------------------------------
// Animations.

// A signed normalized component mapped to [-1, 1] as glTF defines (max(c / (2^(n-1) - 1), -1)).
float decodeSnorm(const unsigned char* p, int componentType) {
    if (componentType == TINYGLTF_COMPONENT_TYPE_BYTE)
        return std::max(float(static_cast<int8_t>(p[0])) / 127.0f, -1.0f);
    int16_t v = int16_t(uint16_t(p[0]) | uint16_t(p[1]) << 8);
    return std::max(float(v) / 32767.0f, -1.0f);
}

// An animation sampler's input (SCALAR of FLOAT) or output (VEC3 of FLOAT; rotations VEC4 of
// FLOAT or of a normalized integer type, as glTF allows).
Result<std::vector<float>> GltfConverter::readAnimationFloats(int index, const std::string& role, int type,
                                                              bool normalizedAllowed) const {
    auto accessor = findAccessor(index, role);
    if (!accessor) return accessor.status();
    std::string who = "accessor " + std::to_string(index) + " (" + role + ")";
    const tinygltf::Accessor& a = **accessor;
    const int ct = a.componentType;
    bool normalized = normalizedAllowed && a.normalized &&
                      (ct == TINYGLTF_COMPONENT_TYPE_BYTE || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                       ct == TINYGLTF_COMPONENT_TYPE_SHORT || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    if (a.type != type || !(normalized || ct == TINYGLTF_COMPONENT_TYPE_FLOAT))
        return fail(who + " is " + formatName(a) + "; expected " + typeName(type) + " of FLOAT" +
                    (normalizedAllowed ? " or of a normalized BYTE, UNSIGNED_BYTE, SHORT or UNSIGNED_SHORT" : ""));
    return readComponents<float>(index, who, [ct](const unsigned char* p) {
        if (ct == TINYGLTF_COMPONENT_TYPE_BYTE || ct == TINYGLTF_COMPONENT_TYPE_SHORT) return decodeSnorm(p, ct);
        return decodeFloatOrUnorm(p, ct);
    });
}

// A node of Scene::nodes: its rest pose and parent; what it places is filled in by the caller.
Result<SceneNode> GltfConverter::convertNode(int nodeIndex) const {
    const tinygltf::Node& node = model_.nodes[size_t(nodeIndex)];
    const std::string who = describe("node", nodeIndex, node.name);
    SceneNode out;
    out.name = node.name;
    out.parent = nodeParent_[size_t(nodeIndex)];
    out.instances = nodeInstances_[size_t(nodeIndex)];
    out.lights = nodeLights_[size_t(nodeIndex)];
    auto local = localTransform(nodeIndex);  // checks the sizes and the rotation
    if (!local) return local.status();
    if (!node.matrix.empty()) {
        out.hasMatrix = true;
        out.matrix = toMat4(*local);
        return out;
    }
    if (!node.translation.empty()) out.translation = toVec3({node.translation[0], node.translation[1], node.translation[2]});
    if (!node.rotation.empty()) {
        glm::dvec4 r(node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]);
        r /= glm::length(r);
        out.rotation = {float(r.x), float(r.y), float(r.z), float(r.w)};
    }
    if (!node.scale.empty()) out.scale = toVec3({node.scale[0], node.scale[1], node.scale[2]});
    return out;
}

Status GltfConverter::convertAnimations() {
    for (size_t a = 0; a < model_.animations.size(); ++a) {
        const tinygltf::Animation& animation = model_.animations[a];
        const std::string who = describe("animation", int(a), animation.name);
        Animation out;
        out.name = animation.name;
        for (size_t c = 0; c < animation.channels.size(); ++c) {
            const tinygltf::AnimationChannel& channel = animation.channels[c];
            const std::string whoChannel = who + " channel " + std::to_string(c);
            // Morph target weights are not read; a channel without a node is for an extension.
            if (channel.target_path == "weights" || channel.target_node < 0) continue;
            AnimationChannel ch;
            if (channel.target_path == "translation") ch.path = AnimationPath::Translation;
            else if (channel.target_path == "rotation") ch.path = AnimationPath::Rotation;
            else if (channel.target_path == "scale") ch.path = AnimationPath::Scale;
            else
                return fail(whoChannel + " targets path '" + channel.target_path +
                            "'; expected translation, rotation, scale or weights");
            if (!inRange(channel.target_node, model_.nodes))
                return fail(whoChannel + " targets node " + std::to_string(channel.target_node) +
                            ", which does not exist (nodes: " + std::to_string(model_.nodes.size()) + ")");
            if (!model_.nodes[size_t(channel.target_node)].matrix.empty())
                return fail(whoChannel + " targets " +
                            describe("node", channel.target_node, model_.nodes[size_t(channel.target_node)].name) +
                            ", which has a matrix (glTF: an animated node must use translation, rotation, scale)");
            ch.node = channel.target_node;
            if (!inRange(channel.sampler, animation.samplers))
                return fail(whoChannel + " uses sampler " + std::to_string(channel.sampler) +
                            ", which does not exist (samplers: " + std::to_string(animation.samplers.size()) + ")");
            const tinygltf::AnimationSampler& sampler = animation.samplers[size_t(channel.sampler)];
            const std::string whoSampler = who + " sampler " + std::to_string(channel.sampler);
            if (sampler.interpolation == "LINEAR" || sampler.interpolation.empty()) ch.interpolation = Interpolation::Linear;
            else if (sampler.interpolation == "STEP") ch.interpolation = Interpolation::Step;
            else if (sampler.interpolation == "CUBICSPLINE") ch.interpolation = Interpolation::CubicSpline;
            else
                return fail(whoSampler + " has interpolation '" + sampler.interpolation +
                            "'; expected LINEAR, STEP or CUBICSPLINE");

            auto times = readAnimationFloats(sampler.input, whoSampler + " input", TINYGLTF_TYPE_SCALAR, false);
            if (!times) return times.status();
            ch.times = std::move(*times);
            if (ch.times.empty()) return fail(whoSampler + " has no keys (its input accessor is empty)");
            for (size_t k = 0; k < ch.times.size(); ++k) {
                if (!std::isfinite(ch.times[k]))
                    return fail(whoSampler + " has a non-finite key time at key " + std::to_string(k));
                if (k > 0 && !(ch.times[k] > ch.times[k - 1]))
                    return fail(whoSampler + " has key times that do not increase strictly (key " + std::to_string(k) +
                                ": " + std::to_string(ch.times[k]) + " after " + std::to_string(ch.times[k - 1]) + ")");
            }
            const bool rotation = ch.path == AnimationPath::Rotation;
            auto values = readAnimationFloats(sampler.output, whoSampler + " output",
                                              rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, rotation);
            if (!values) return values.status();
            ch.values = std::move(*values);
            const size_t perKey = ch.interpolation == Interpolation::CubicSpline ? 3 : 1;
            const size_t elements = ch.values.size() / ch.components();
            if (elements != perKey * ch.times.size())
                return fail(whoSampler + " (" + channel.target_path + ", " + interpolationName(ch.interpolation) +
                            ") has " + std::to_string(elements) + " output elements for " +
                            std::to_string(ch.times.size()) + " keys; expected " +
                            std::to_string(perKey * ch.times.size()) +
                            (perKey == 3 ? " (in-tangent, value, out-tangent per key)" : ""));
            for (float v : ch.values)
                if (!std::isfinite(v)) return fail(whoSampler + " output holds a non-finite value");
            if (rotation)
                for (size_t k = 0; k < ch.times.size(); ++k) {
                    const float* q = &ch.values[4 * (perKey == 3 ? 3 * k + 1 : k)];
                    if (!(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3] > 0))
                        return fail(whoSampler + " output has a zero rotation quaternion at key " + std::to_string(k));
                }
            out.channels.push_back(std::move(ch));
        }
        if (!out.channels.empty()) scene_.animations.push_back(std::move(out));
    }
    return {};
}

Result<Scene> GltfConverter::convert() {
    scene_.source = path_;
    Status extensions = checkRequiredExtensions();
    if (!extensions) return extensions;
    for (size_t m = 0; m < model_.meshes.size(); ++m) {
        auto mesh = convertMesh(int(m));
        if (!mesh) return mesh.status();
        scene_.meshes.push_back(std::move(*mesh));
    }
    // Materials before images: they decide which images must have pixels.
    for (size_t m = 0; m < model_.materials.size(); ++m) {
        auto material = convertMaterial(int(m));
        if (!material) return material.status();
        scene_.materials.push_back(std::move(*material));
    }
    giveDefaultMaterialAnIndex();
    for (size_t i = 0; i < model_.images.size(); ++i) {
        auto image = convertImage(int(i));
        if (!image) return image.status();
        scene_.images.push_back(std::move(*image));
    }

    auto roots = sceneRoots();
    if (!roots) return roots.status();
    nodeParent_.assign(model_.nodes.size(), -1);
    nodeInstances_.assign(model_.nodes.size(), {});
    nodeLights_.assign(model_.nodes.size(), {});
    Status walked = walkNodes(*roots);
    if (!walked) return walked;
    // conventions.md §1 picks "the first camera in node order": the order of the file's nodes array,
    // whatever order the hierarchy lists them in.
    std::stable_sort(camerasByNode_.begin(), camerasByNode_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<int> cameraNodes;
    for (auto& entry : camerasByNode_) {
        cameraNodes.push_back(entry.first);
        scene_.cameras.push_back(std::move(entry.second));
    }
    Status animations = convertAnimations();
    if (!animations) return animations;
    if (!scene_.animations.empty()) {
        for (size_t n = 0; n < model_.nodes.size(); ++n) {
            auto node = convertNode(int(n));
            if (!node) return node.status();
            scene_.nodes.push_back(std::move(*node));
        }
        for (size_t c = 0; c < cameraNodes.size(); ++c) scene_.nodes[size_t(cameraNodes[c])].cameras.push_back(int(c));
    }
    return std::move(scene_);
}

}  // namespace

Result<Scene> loadGltf(const std::string& path) {
    // Accessors may share one bufferView any number of times, so a small file can still ask
    // for more memory than there is; that is a failure to report, not to throw.
    try {
        auto parsed = parseGltf(path);
        if (!parsed) return parsed.status();
        return GltfConverter(*parsed, path).convert();
    } catch (const std::bad_alloc&) {
        return Status::failure(ErrorCode::OutOfMemory, path + ": not enough memory to load it");
    }
}

}  // namespace irad
