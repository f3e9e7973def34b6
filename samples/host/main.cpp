// A host engine's view of irad: the host creates its own Vulkan instance and device (with the
// two features irad needs), builds a scene in code, hands both to irad and writes the result.
// This is the example to copy from.
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "irad/host_device.h"
#include "irad/image.h"
#include "irad/renderer.h"
#include "irad/scene.h"
#include "irad/session.h"

namespace {

// A floor with a square emitter above it, built in code.
irad::Scene floorAndLamp() {
    irad::Scene scene;
    scene.source = "host sample scene";
    irad::Material floor;
    floor.baseColor = {0.7f, 0.7f, 0.7f};  // Material{} is diffuse: only the colour to set
    irad::Material lamp = floor;
    lamp.emissive = {5.0f, 5.0f, 5.0f};
    scene.materials = {floor, lamp};
    auto quad = [](float half, float y, bool facingDown, int material) {
        irad::Primitive p;
        p.positions = {{-half, y, -half}, {half, y, -half}, {half, y, half}, {-half, y, half}};
        float ny = facingDown ? -1.0f : 1.0f;
        p.normals.assign(4, irad::Vec3{0, ny, 0});
        p.indices = facingDown ? std::vector<uint32_t>{0, 1, 2, 0, 2, 3} : std::vector<uint32_t>{0, 2, 1, 0, 3, 2};
        p.material = material;
        return p;
    };
    irad::Mesh mesh;
    mesh.name = "floor and lamp";
    mesh.primitives = {quad(2.0f, 0.0f, false, 0), quad(0.3f, 1.5f, true, 1)};
    scene.meshes.push_back(mesh);
    scene.instances.push_back({0, irad::Mat4{}, "room"});
    irad::Camera camera;  // at (0, 1, 4) looking down -Z
    camera.cameraToWorld.m[13] = 1.0f;
    camera.cameraToWorld.m[14] = 4.0f;
    camera.yfov = 0.8f;
    scene.cameras.push_back(camera);
    return scene;
}

constexpr const char* kUsage =
    "usage: irad_host_sample [OUT.exr]\n"
    "  Renders a floor under a lamp, built in code, on a Vulkan device the sample creates itself\n"
    "  (as a host engine would), twice: with Renderer::render, and recorded into the sample's own\n"
    "  command buffers, a few passes a frame; checks that both give the same image and writes it\n"
    "  to OUT.exr (default host.exr).\n"
    "  IRAD_VALIDATION=1 enables the Khronos validation layer on the sample's instance; any\n"
    "  validation error fails the sample.\n";

const char* resultName(VkResult result) {
    switch (result) {
    case VK_SUCCESS: return "VK_SUCCESS";
    case VK_NOT_READY: return "VK_NOT_READY";
    case VK_TIMEOUT: return "VK_TIMEOUT";
    case VK_INCOMPLETE: return "VK_INCOMPLETE";
    case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
    case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
    case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
    case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
    case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
    case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
    case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER";
    default: return "a VkResult error";
    }
}

// Every Vulkan call the sample makes is checked; a failure names the call and its result.
struct VulkanFailure {
    std::string message;
};

void check(VkResult result, const char* call) {
    if (result < 0) throw VulkanFailure{std::string(call) + " failed: " + resultName(result)};
}

// The host's own validation set-up (IRAD_VALIDATION=1): irad's work on the host device is
// checked by the host's layer, and any error fails the sample.
std::atomic<int> validationErrors{0};

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                         VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                         void*) {
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
        ++validationErrors;
        std::fprintf(stderr, "validation: %s\n", data->pMessage);
    }
    return VK_FALSE;
}

struct HostVulkan {
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    uint32_t family = 0;
    VkQueue queue = VK_NULL_HANDLE;
    HostVulkan() = default;
    HostVulkan(const HostVulkan&) = delete;
    HostVulkan& operator=(const HostVulkan&) = delete;
    ~HostVulkan() {
        if (device) vkDestroyDevice(device, nullptr);
        if (messenger) {
            auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
            if (destroy) destroy(instance, messenger, nullptr);
        }
        if (instance) vkDestroyInstance(instance, nullptr);
    }
};

// The first queue family with graphics and compute, as irad needs (irad/host_device.h).
bool findQueueFamily(VkPhysicalDevice physical, uint32_t& family) {
    uint32_t families = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, nullptr);
    std::vector<VkQueueFamilyProperties> props(families);
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, props.data());
    const VkQueueFlags wanted = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    for (uint32_t i = 0; i < families; ++i)
        if ((props[i].queueFlags & wanted) == wanted) {
            family = i;
            return true;
        }
    return false;
}

void createHostVulkan(HostVulkan& host) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_2;
    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pApplicationInfo = &app;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    const char* env = std::getenv("IRAD_VALIDATION");
    bool validate = env && *env && std::strcmp(env, "0") != 0;
    if (validate) {
        ici.enabledLayerCount = 1;
        ici.ppEnabledLayerNames = &layer;
        ici.enabledExtensionCount = 1;
        ici.ppEnabledExtensionNames = &extension;
    }
    check(vkCreateInstance(&ici, nullptr, &host.instance), "vkCreateInstance");
    if (validate) {
        VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
        mci.pfnUserCallback = onMessage;
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(host.instance, "vkCreateDebugUtilsMessengerEXT"));
        if (!create) throw VulkanFailure{"vkCreateDebugUtilsMessengerEXT is not available"};
        check(create(host.instance, &mci, nullptr, &host.messenger), "vkCreateDebugUtilsMessengerEXT");
    }
    uint32_t count = 1;
    VkResult enumerated = vkEnumeratePhysicalDevices(host.instance, &count, &host.physical);
    check(enumerated, "vkEnumeratePhysicalDevices");  // VK_INCOMPLETE: more devices; the first will do
    if (count == 0) throw VulkanFailure{"no Vulkan device"};
    if (!findQueueFamily(host.physical, host.family))
        throw VulkanFailure{"the first Vulkan device has no queue family with graphics and compute"};
    float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = host.family;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    // The two features irad needs (irad/host_device.h).
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    v12.shaderOutputLayer = VK_TRUE;
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.pNext = &v12;
    features.features.depthClamp = VK_TRUE;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &features;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    check(vkCreateDevice(host.physical, &dci, nullptr, &host.device), "vkCreateDevice");
    vkGetDeviceQueue(host.device, host.family, 0, &host.queue);
}

// A host's per-frame objects: a command buffer and the fence that says when the GPU is done
// with it. The sample waits on the fence before it touches the session again, as the session
// requires; a real host would do other work (or record the next frame's own commands) first.
struct FrameResources {
    VkDevice device = VK_NULL_HANDLE;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence done = VK_NULL_HANDLE;
    bool inFlight = false;  // submitted with `done` and not yet waited for
    explicit FrameResources(const HostVulkan& vulkan) : device(vulkan.device) {
        VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pci.queueFamilyIndex = vulkan.family;
        check(vkCreateCommandPool(device, &pci, nullptr, &pool), "vkCreateCommandPool");
        VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        cai.commandPool = pool;
        cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        cai.commandBufferCount = 1;
        check(vkAllocateCommandBuffers(device, &cai, &cmd), "vkAllocateCommandBuffers");
        VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        check(vkCreateFence(device, &fci, nullptr, &done), "vkCreateFence");
    }
    FrameResources(const FrameResources&) = delete;
    FrameResources& operator=(const FrameResources&) = delete;
    ~FrameResources() {
        // Nothing of ours may still run when it is destroyed (a frame that failed mid-way).
        if (inFlight) vkWaitForFences(device, 1, &done, VK_TRUE, UINT64_MAX);
        if (done) vkDestroyFence(device, done, nullptr);
        if (pool) vkDestroyCommandPool(device, pool, nullptr);
    }
};

// A frame loop's use: the host records irad's passes into its own command buffer, a few per
// frame, submits them itself with a fence, and reads the running estimate back when it likes.
irad::Result<irad::Image> recordOnHost(const HostVulkan& vulkan, irad::Renderer& renderer, const irad::Scene& scene,
                                       const irad::RenderSettings& settings) {
    auto session = renderer.beginSession(scene, settings);
    if (!session) return session.status();
    FrameResources frame(vulkan);
    auto waitForFrame = [&] {
        check(vkWaitForFences(vulkan.device, 1, &frame.done, VK_TRUE, UINT64_MAX), "vkWaitForFences");
        frame.inFlight = false;
        check(vkResetFences(vulkan.device, 1, &frame.done), "vkResetFences");
    };
    while (!(*session)->complete()) {  // one "frame": up to 4 passes
        // The session's contract: the last frame's passes complete before the next call on it.
        if (frame.inFlight) waitForFrame();
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        check(vkResetCommandBuffer(frame.cmd, 0), "vkResetCommandBuffer");
        check(vkBeginCommandBuffer(frame.cmd, &begin), "vkBeginCommandBuffer");
        (*session)->recordPasses(frame.cmd, 4);
        check(vkEndCommandBuffer(frame.cmd), "vkEndCommandBuffer");
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &frame.cmd;
        check(vkQueueSubmit(vulkan.queue, 1, &submit, frame.done), "vkQueueSubmit");
        frame.inFlight = true;
    }
    if (frame.inFlight) waitForFrame();
    return (*session)->readback();
}

// The output path, or why the arguments are wrong; `help` for --help.
std::string parseArguments(int argc, char** argv, std::string& output, bool& help) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-h" || a == "--help") {
            help = true;
            return {};
        }
        if (a.size() > 1 && a[0] == '-') return "unknown option '" + a + "'";
        if (i != argc - 1) return "takes one output file, got '" + a + "' and more";
        output = a;
    }
    const size_t dot = output.find_last_of('.');
    if (dot == std::string::npos || output.substr(dot) != ".exr")
        return output + ": the image is written as OpenEXR; give it a .exr name";
    return {};
}

int run(const std::string& output) {
    HostVulkan vulkan;
    createHostVulkan(vulkan);
    irad::HostDevice host;
    host.instance = vulkan.instance;
    host.physicalDevice = vulkan.physical;
    host.device = vulkan.device;
    host.queueFamily = vulkan.family;
    host.queue = vulkan.queue;
    host.getInstanceProcAddr = vkGetInstanceProcAddr;
    auto renderer = irad::Renderer::createOnHostDevice(host);
    if (!renderer) {
        std::fprintf(stderr, "host: %s\n", renderer.message().c_str());
        return 1;
    }
    irad::RenderSettings settings;
    settings.width = 128;
    settings.height = 96;
    settings.paths = 64;
    settings.shadowResolution = 64;
    auto image = (*renderer)->render(floorAndLamp(), settings);
    if (!image) {
        std::fprintf(stderr, "host: %s\n", image.message().c_str());
        return 1;
    }
    if (irad::Status s = irad::writeExr(*image, output); !s) {
        std::fprintf(stderr, "host: %s\n", s.message().c_str());
        return 1;
    }
    // The same render recorded into the host's own command buffer, submitted by the host.
    auto recorded = recordOnHost(vulkan, **renderer, floorAndLamp(), settings);
    if (!recorded) {
        std::fprintf(stderr, "host: %s\n", recorded.message().c_str());
        return 1;
    }
    for (size_t i = 0; i < image->rgba.size(); ++i)
        if (recorded->rgba[i] != image->rgba[i]) {
            std::fprintf(stderr, "host: the host-recorded render differs from render() at value %zu\n", i);
            return 1;
        }
    double sum = 0;
    for (size_t i = 0; i < image->rgba.size(); i += 4) sum += image->rgba[i];
    std::printf("host: rendered %ux%u on %s into %s, mean red %.4f\n", image->width, image->height,
                (*renderer)->deviceName().c_str(), output.c_str(), sum / (image->rgba.size() / 4));
    if (validationErrors > 0) {
        std::fprintf(stderr, "host: %d validation error(s)\n", validationErrors.load());
        return 1;
    }
    return sum > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    std::string output = "host.exr";
    bool help = false;
    if (std::string e = parseArguments(argc, argv, output, help); !e.empty()) {
        std::fprintf(stderr, "host: %s\nsee irad_host_sample --help\n", e.c_str());
        return 2;
    }
    if (help) {
        std::printf("%s", kUsage);
        return 0;
    }
    try {
        return run(output);
    } catch (const VulkanFailure& f) {
        std::fprintf(stderr, "host: %s\n", f.message.c_str());
        return 1;
    }
}
