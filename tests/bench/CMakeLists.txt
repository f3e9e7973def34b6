# irad_bench_floor: the machine's floor for what a VPL and a walk ray cost (minimal Vulkan
# pipelines and bare Embree, built here) measured side by side with irad's own cost.
# Google Benchmark (Debian: libbenchmark-dev) drives the repetitions; the bench is skipped when
# it is not installed, so the rest of irad builds without it.
find_package(benchmark CONFIG QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "irad_bench_floor: Google Benchmark not found (apt-get install libbenchmark-dev); not built")
  return()
endif()

# The floor's own shaders, compiled to SPIR-V headers like the engine's (cmake/EmbedSpirv.cmake),
# into a folder of their own.
set(_bench_shader_dir ${CMAKE_CURRENT_BINARY_DIR}/include/bench_shaders)
file(MAKE_DIRECTORY ${_bench_shader_dir})
set(_bench_shader_headers)
foreach(src floor_shadow.vert floor_shadow_linear.frag floor_gbuffer.vert floor_gbuffer.frag
            floor_fullscreen.vert floor_shade.frag floor_shade.comp)
  string(REPLACE "." "_" var ${src})
  set(header ${_bench_shader_dir}/${src}.spv.h)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${IRAD_GLSLANG_VALIDATOR} --quiet --target-env vulkan1.2 -V -I${CMAKE_CURRENT_SOURCE_DIR}/shaders
            --vn ${var} -o ${header} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${src}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${src} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/floor_light.glsl
    COMMENT "SPIR-V (bench) ${src}"
    VERBATIM)
  list(APPEND _bench_shader_headers ${header})
endforeach()

find_package(embree 3.13 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
add_executable(irad_bench_floor main.cpp gpu_floor.cpp embree_floor.cpp bench_scenes.cpp ${_bench_shader_headers})
# Private engine headers (VulkanContext, SceneGeometry, RayScene, the walk): the bench times the
# engine's own pieces next to the floor.
target_include_directories(irad_bench_floor PRIVATE ${PROJECT_SOURCE_DIR}/engine/src ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(irad_bench_floor PRIVATE irad::engine glm::glm embree benchmark::benchmark Threads::Threads)
# Vulkan is called through irad's loaded pointers (engine/src/vk/vk_dispatch.h), from
# inside namespace irad, like the engine itself.
target_compile_definitions(irad_bench_floor PRIVATE VK_NO_PROTOTYPES)
target_compile_options(irad_bench_floor PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
