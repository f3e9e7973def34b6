# Every dependency irad links, from Debian 12's packages (see third_party_notes/).
find_package(Vulkan 1.2 REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(embree 3.13 CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(OpenEXR 3 CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_path(IRAD_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_program(IRAD_GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_library(IRAD_STB_LIBRARY stb REQUIRED)
# Debian's libstb has no CMake package: an imported target, so that the static library's link
# interface names irad::stb rather than this machine's path; irad-config.cmake defines it again
# for consumers of the installed package.
if(NOT TARGET irad::stb)
  add_library(irad::stb UNKNOWN IMPORTED)
  set_target_properties(irad::stb PROPERTIES IMPORTED_LOCATION ${IRAD_STB_LIBRARY})
endif()
