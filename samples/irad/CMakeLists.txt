add_executable(irad main.cpp render_estimate.cpp cli_args.cpp setting_names.cpp output_files.cpp animate.cpp merge.cpp scene_source.cpp reference_cache.cpp bench.cpp bench_csv.cpp plot.cpp)
target_link_libraries(irad PRIVATE irad::engine)
target_compile_options(irad PRIVATE -Wall -Wextra)

# The reference cache's keys include a hash of the path tracer's sources (and of what it uses),
# so that changing the reference invalidates what is cached.
file(GLOB IRAD_REFERENCE_CODE CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/engine/include/irad/reference.h
  ${PROJECT_SOURCE_DIR}/engine/src/reference/*.cpp ${PROJECT_SOURCE_DIR}/engine/src/reference/*.h
  ${PROJECT_SOURCE_DIR}/engine/src/scene/scene_geometry.* ${PROJECT_SOURCE_DIR}/engine/src/scene/texture_lookup.*
  ${PROJECT_SOURCE_DIR}/engine/src/walk/ray_scene.* ${PROJECT_SOURCE_DIR}/engine/src/walk/light_sampler.*
  ${PROJECT_SOURCE_DIR}/engine/src/render/camera_setup.* ${PROJECT_SOURCE_DIR}/engine/src/render/brdf.h
  ${PROJECT_SOURCE_DIR}/engine/src/render/brdf_model.*
  ${PROJECT_SOURCE_DIR}/engine/src/sampling/pcg32.cpp ${PROJECT_SOURCE_DIR}/engine/src/sampling/point_set.h)
string(REPLACE ";" "|" IRAD_REFERENCE_CODE_ARG "${IRAD_REFERENCE_CODE}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/reference_version.h
  COMMAND ${CMAKE_COMMAND} "-DSOURCES=${IRAD_REFERENCE_CODE_ARG}" -DROOT=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/reference_version.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/reference_version.cmake
  DEPENDS ${IRAD_REFERENCE_CODE} ${CMAKE_CURRENT_SOURCE_DIR}/reference_version.cmake
  COMMENT "Hashing the reference path tracer's sources"
  VERBATIM)
target_sources(irad PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/reference_version.h)
target_include_directories(irad PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# test_bench and test_cli_animate run this executable (tests/ is configured after samples/, hence the deferral).
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _irad_bench_test_depends)
function(_irad_bench_test_depends)
  foreach(test test_bench test_cli_animate)
    if(TARGET ${test})
      add_dependencies(${test} irad)
    endif()
  endforeach()
endfunction()
