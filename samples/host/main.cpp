// A host engine's view of irad: the host creates its own Vulkan instance and device (with the
// two features irad needs), builds a scene in code, hands both to irad and writes the result.
// This is the example to copy from.
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
    floor.baseColor = {0.7f, 0.7f, 0.7f};
    floor.metallic = 0.0f;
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
    ~HostVulkan() {
        if (device) vkDestroyDevice(device, nullptr);
        if (messenger) {
            auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
            destroy(instance, messenger, nullptr);
        }
        if (instance) vkDestroyInstance(instance, nullptr);
    }
};

bool createHostVulkan(HostVulkan& host) {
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
    if (vkCreateInstance(&ici, nullptr, &host.instance) != VK_SUCCESS) return false;
    if (validate) {
        VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
        mci.pfnUserCallback = onMessage;
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(host.instance, "vkCreateDebugUtilsMessengerEXT"));
        if (!create || create(host.instance, &mci, nullptr, &host.messenger) != VK_SUCCESS) return false;
    }
    uint32_t count = 1;
    if (vkEnumeratePhysicalDevices(host.instance, &count, &host.physical) < 0 || count == 0) return false;
    uint32_t families = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(host.physical, &families, nullptr);
    std::vector<VkQueueFamilyProperties> props(families);
    vkGetPhysicalDeviceQueueFamilyProperties(host.physical, &families, props.data());
    for (uint32_t i = 0; i < families; ++i)
        if ((props[i].queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) ==
            (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) {
            host.family = i;
            break;
        }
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
    features.features.imageCubeArray = VK_TRUE;
    features.features.depthClamp = VK_TRUE;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &features;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    if (vkCreateDevice(host.physical, &dci, nullptr, &host.device) != VK_SUCCESS) return false;
    vkGetDeviceQueue(host.device, host.family, 0, &host.queue);
    return true;
}

// A frame loop's use: the host records irad's passes into its own command buffer, a few per
// frame, submits them itself, and reads the running estimate back when it likes.
irad::Result<irad::Image> recordOnHost(const HostVulkan& vulkan, irad::Renderer& renderer, const irad::Scene& scene,
                                       const irad::RenderSettings& settings) {
    auto session = renderer.beginSession(scene, settings);
    if (!session) return session.status();
    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = vulkan.family;
    VkCommandPool pool;
    if (vkCreateCommandPool(vulkan.device, &pci, nullptr, &pool) != VK_SUCCESS)
        return irad::Status::failure("vkCreateCommandPool failed");
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = pool;
    cai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    vkAllocateCommandBuffers(vulkan.device, &cai, &cmd);
    while (!(*session)->complete()) {  // one "frame": up to 4 passes
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        vkResetCommandBuffer(cmd, 0);
        vkBeginCommandBuffer(cmd, &begin);
        (*session)->recordPasses(cmd, 4);
        vkEndCommandBuffer(cmd);
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &cmd;
        vkQueueSubmit(vulkan.queue, 1, &submit, VK_NULL_HANDLE);
        vkQueueWaitIdle(vulkan.queue);  // the contract: complete before the next session call
    }
    vkDestroyCommandPool(vulkan.device, pool, nullptr);
    return (*session)->readback();
}

}  // namespace

int main(int argc, char** argv) {
    const char* output = argc > 1 ? argv[1] : "host.exr";
    HostVulkan vulkan;
    if (!createHostVulkan(vulkan)) {
        std::fprintf(stderr, "host: could not create a Vulkan 1.2 device\n");
        return 1;
    }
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
                (*renderer)->deviceName().c_str(), output, sum / (image->rgba.size() / 4));
    if (validationErrors > 0) {
        std::fprintf(stderr, "host: %d validation error(s)\n", validationErrors.load());
        return 1;
    }
    return sum > 0 ? 0 : 1;
}
