# irad_embed_spirv(TARGET <name> SHADERS <files...> [INCLUDE_DIRS <dirs...>])
# Compiles each GLSL file to SPIR-V with glslangValidator at build time and writes a header
# <file-stem>_<stage>.spv.h holding `static const uint32_t <stem>_<stage>[]`, so the library
# carries its shaders and finds no files at run time. glslang's depfile lists every file a
# shader includes, so editing an included file rebuilds exactly the shaders that include it.
function(irad_embed_spirv)
  cmake_parse_arguments(ARG "" "TARGET" "SHADERS;INCLUDE_DIRS" ${ARGN})
  set(includes -I${CMAKE_CURRENT_SOURCE_DIR})
  foreach(dir ${ARG_INCLUDE_DIRS})
    list(APPEND includes -I${dir})
  endforeach()
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/include/irad_shaders)
  file(MAKE_DIRECTORY ${out_dir})
  set(headers)
  foreach(src ${ARG_SHADERS})
    get_filename_component(name ${src} NAME)
    string(REPLACE "." "_" var ${name})
    set(header ${out_dir}/${name}.spv.h)
    add_custom_command(
      OUTPUT ${header}
      COMMAND ${IRAD_GLSLANG_VALIDATOR} --quiet --target-env vulkan1.2 -V
              ${includes} --vn ${var} -o ${header} --depfile ${header}.d
              ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      DEPFILE ${header}.d
      COMMENT "SPIR-V ${name}"
      VERBATIM)
    list(APPEND headers ${header})
  endforeach()
  add_custom_target(${ARG_TARGET}_spirv DEPENDS ${headers})
  add_library(${ARG_TARGET} INTERFACE)
  add_dependencies(${ARG_TARGET} ${ARG_TARGET}_spirv)
  target_include_directories(${ARG_TARGET} INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
endfunction()
