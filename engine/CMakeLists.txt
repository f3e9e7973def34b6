# The engine library, in folders layered as the pipeline runs (tests/check_layers.py): util, image,
# sampling, environment, scene, lights, reference, walk, vk, render, session; each includes only those before it.
# One concept per file; the glob keeps the list in the tree itself.
file(GLOB_RECURSE IRAD_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(irad_engine ${IRAD_ENGINE_SOURCES})
add_library(irad::engine ALIAS irad_engine)
set_target_properties(irad_engine PROPERTIES OUTPUT_NAME irad EXPORT_NAME engine)
target_include_directories(irad_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${IRAD_STB_INCLUDE_DIR})
# The public headers need C++17 (std::optional): a requirement of every consumer.
target_compile_features(irad_engine PUBLIC cxx_std_17)
# A static library's private link dependencies are part of its exported link interface
# ($<LINK_ONLY:...>): irad-config.cmake finds each of them again (cmake/irad-config.cmake.in).
target_link_libraries(irad_engine
  PUBLIC Vulkan::Vulkan
  PRIVATE embree TinyGLTF::TinyGLTF OpenEXR::OpenEXR meshoptimizer::meshoptimizer irad::stb Threads::Threads)
# Compile-only dependencies, taken as include paths rather than linked so that they stay out of
# the exported link interface (installed and build-tree packages alike): header-only glm, and
# the SPIR-V headers generated into the build tree (irad_shaders, defined below).
target_include_directories(irad_engine SYSTEM PRIVATE $<TARGET_PROPERTY:glm::glm,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(irad_engine PRIVATE $<TARGET_PROPERTY:glm::glm,INTERFACE_COMPILE_DEFINITIONS>)
target_include_directories(irad_engine PRIVATE $<TARGET_PROPERTY:irad_shaders,INTERFACE_INCLUDE_DIRECTORIES>)
add_dependencies(irad_engine irad_shaders_spirv)
# Vulkan structs are written `VkFooInfo info{VK_STRUCTURE_TYPE_FOO}`: the rest is value-initialised
# on purpose, which -Wextra would flag member by member.
target_compile_options(irad_engine PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
# irad calls Vulkan through its own loaded pointers (vk/vk_dispatch.h), so that a host's
# loader can be used and irad's symbols never clash with the host's.
target_compile_definitions(irad_engine PRIVATE VK_NO_PROTOTYPES)

# Headers defining a hash of some of the engine's code (cmake/HashSources.cmake), regenerated
# when any of those files changes.
function(irad_hash_sources header macro prefix length)
  string(REPLACE ";" "|" arg "${ARGN}")
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/${header}
    COMMAND ${CMAKE_COMMAND} "-DSOURCES=${arg}" -DROOT=${PROJECT_SOURCE_DIR} -DMACRO=${macro} -DPREFIX=${prefix}
            -DLENGTH=${length} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/${header}
            -P ${PROJECT_SOURCE_DIR}/cmake/HashSources.cmake
    DEPENDS ${ARGN} ${PROJECT_SOURCE_DIR}/cmake/HashSources.cmake
    COMMENT "Hashing the sources of ${header}"
    VERBATIM)
  target_sources(irad_engine PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/${header})
endfunction()

# irad's version and a hash of the engine's code, for the identity of a shard's part
# (irad/shard.h: iradVersion()).
file(GLOB_RECURSE IRAD_ENGINE_CODE CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/*.h ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h
  ${PROJECT_SOURCE_DIR}/shaders/*.comp ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag
  ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
irad_hash_sources(irad_engine_version.h IRAD_ENGINE_CODE_HASH "" 12 ${IRAD_ENGINE_CODE})

# The reference path tracer's code version (irad/reference.h: referenceCodeVersion()), which
# keys cached references: the reference folder and the folders below it, which are all it may
# include (tests/check_layers.py enforces the order), with the public headers.
set(IRAD_REFERENCE_CODE)
foreach(folder util image sampling environment scene lights reference)
  file(GLOB_RECURSE found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${folder}/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/src/${folder}/*.h)
  list(APPEND IRAD_REFERENCE_CODE ${found})
endforeach()
file(GLOB IRAD_PUBLIC_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/irad/*.h)
irad_hash_sources(reference_version.h IRAD_REFERENCE_CODE_VERSION "pt-" 16 ${IRAD_REFERENCE_CODE} ${IRAD_PUBLIC_HEADERS})
target_include_directories(irad_engine PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(irad_engine PRIVATE IRAD_VERSION="${PROJECT_VERSION}")
