// The GPU records in C++ (render/gpu_structs.h, shared with the shaders), in namespace irad.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

namespace irad {

namespace gpu {
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using mat4 = glm::mat4;
#include "render/gpu_structs.h"
}  // namespace gpu

using gpu::CameraData;
using gpu::GpuVpl;
using gpu::MaterialData;
using gpu::VplInput;

static_assert(sizeof(GpuVpl) == 96, "GpuVpl: six vec4s, as std430 and std140 lay them out");
static_assert(sizeof(VplInput) == 64, "VplInput: four vec4s");
static_assert(sizeof(CameraData) == 80, "CameraData: a mat4 and a vec4");
static_assert(sizeof(MaterialData) == 64, "MaterialData: four vec4s");

}  // namespace irad
