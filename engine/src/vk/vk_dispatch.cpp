#include "vk/vk_dispatch.h"

#include <string>

// The loader's one exported entry point; the rest of the API is reached through it.
extern "C" VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL vkGetInstanceProcAddr(VkInstance instance, const char* name);

namespace irad {

#define IRAD_VK_DEFINE(name) PFN_##name name = nullptr;
IRAD_VK_GLOBAL_FUNCTIONS(IRAD_VK_DEFINE)
IRAD_VK_INSTANCE_FUNCTIONS(IRAD_VK_DEFINE)
#undef IRAD_VK_DEFINE
PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr = nullptr;

PFN_vkGetInstanceProcAddr systemInstanceProcAddr() { return &::vkGetInstanceProcAddr; }

Status loadGlobalVulkanFunctions(PFN_vkGetInstanceProcAddr getProcAddr) {
    if (!getProcAddr) return Status::failure(ErrorCode::Vulkan, "Vulkan: no vkGetInstanceProcAddr");
    vkGetInstanceProcAddr = getProcAddr;
#define IRAD_VK_LOAD_GLOBAL(name)                                                              \
    name = reinterpret_cast<PFN_##name>(getProcAddr(VK_NULL_HANDLE, #name));                   \
    if (!name) return Status::failure(ErrorCode::Vulkan, "Vulkan: the loader has no " #name);
    IRAD_VK_GLOBAL_FUNCTIONS(IRAD_VK_LOAD_GLOBAL)
#undef IRAD_VK_LOAD_GLOBAL
    return {};
}

Status loadInstanceVulkanFunctions(VkInstance instance) {
    std::string missing;
#define IRAD_VK_LOAD_INSTANCE(name)                                                            \
    name = reinterpret_cast<PFN_##name>(vkGetInstanceProcAddr(instance, #name));               \
    if (!name && std::string(#name).find("DebugUtils") == std::string::npos) missing += " " #name;
    IRAD_VK_INSTANCE_FUNCTIONS(IRAD_VK_LOAD_INSTANCE)
#undef IRAD_VK_LOAD_INSTANCE
    if (!missing.empty()) return Status::failure(ErrorCode::Vulkan, "Vulkan: the instance lacks" + missing);
    return {};
}

}  // namespace irad
