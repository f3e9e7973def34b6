find_package(GTest REQUIRED)
include(GoogleTest)

# Every test runs with the Khronos validation layer on: the rendering tests create their
# renderer with validation, the CLI tests get IRAD_VALIDATION=1; the renderer counts the layer's
# errors and a render with any of them fails, so a validation error fails the test.
# (gtest_discover_tests passes only one ENVIRONMENT entry, so the paths are compiled in.)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)

# Labels select tests by what they need: `cpu` runs on the CPU alone (no Vulkan device; these
# also run under the sanitizers, .ci/sanitize), `cli` runs the sample executables, `gpu` renders
# with Vulkan; `slow` marks the full-size extremes (Vulkan too), which skip themselves unless
# IRAD_LONG_TESTS=1 (`IRAD_LONG_TESTS=1 ctest -L slow`, minutes). `ctest -L cpu` runs the first
# kind; the target irad_cpu_tests builds them.
set(IRAD_CPU_TESTS test_gltf test_gltf_extremes test_walk test_walk_surfaces test_sampling test_image test_reference
    test_animation test_environment)
add_custom_target(irad_cpu_tests)

# One executable per test_*.cpp; each gtest case becomes a CTest test.
file(GLOB IRAD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${IRAD_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name IN_LIST IRAD_CPU_TESTS)
    set(label cpu)
    add_dependencies(irad_cpu_tests ${name})
  elseif(name MATCHES "^test_cli")
    set(label cli)
  elseif(name STREQUAL "test_extremes_long")
    set(label slow)
  else()
    set(label gpu)
  endif()
  add_executable(${name} ${src} test_support.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE irad::engine glm::glm embree OpenEXR::OpenEXR GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE
    IRAD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    IRAD_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output"
    IRAD_BIN_PATH="${PROJECT_BINARY_DIR}/bin/irad")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "IRAD_VALIDATION=1" LABELS ${label})
  # The CLI tests (test_cli*.cpp) run the sample executable.
  if(TARGET irad AND name MATCHES "^test_cli")
    add_dependencies(${name} irad)
  endif()
  # ... and the host sample's command line is tested beside irad's.
  if(TARGET irad_host_sample AND name STREQUAL "test_cli_host_sample")
    add_dependencies(${name} irad_host_sample)
    target_compile_definitions(${name} PRIVATE IRAD_HOST_SAMPLE_PATH="$<TARGET_FILE:irad_host_sample>")
  endif()
endforeach()

# Consumer tests: a separate tiny project built against the installed package, the build tree
# and add_subdirectory(irad).
include(consumer/ConsumerTests.cmake)

# The host-engine sample renders on its own device with the validation layer on (its own
# messenger): any validation error, or a black image, fails it.
if(TARGET irad_host_sample)
  add_test(NAME HostSample COMMAND irad_host_sample ${CMAKE_CURRENT_BINARY_DIR}/output/host.exr)
  set_tests_properties(HostSample PROPERTIES ENVIRONMENT "IRAD_VALIDATION=1" LABELS cli)
endif()

# The Slurm example (examples/slurm/render.sbatch) end to end on a single-node cluster that the
# script stands up and takes down (munged, slurmctld, slurmd on localhost; ~25 s). Needs root and
# Debian's slurm-wlm and munge (.ci/packages.txt); skipped, and reported so, without them.
# `ctest -L cluster` runs it with the Kubernetes manifest's check.
if(TARGET irad)
  add_test(NAME SlurmEndToEnd
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_end_to_end.sh $<TARGET_FILE:irad> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/output/slurm)
  set_tests_properties(SlurmEndToEnd PROPERTIES ENVIRONMENT "IRAD_VALIDATION=1" LABELS "cluster;slurm"
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The Kubernetes example (examples/kubernetes/render-indexed-job.yaml) without a cluster: its
# structure, then its containers' scripts run here as the pods would run them (~8 s).
find_package(Python3 COMPONENTS Interpreter)
# The engine's folders include downward only and programs outside engine/ and tests/ use the
# public API alone.
if(Python3_Interpreter_FOUND)
  add_test(NAME Layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(Layers PROPERTIES LABELS cpu)
endif()
if(TARGET irad AND Python3_Interpreter_FOUND)
  add_test(NAME KubernetesManifest
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/kubernetes/check_manifest.py
            ${PROJECT_SOURCE_DIR}/examples/kubernetes/render-indexed-job.yaml $<TARGET_FILE:irad>
            ${CMAKE_CURRENT_BINARY_DIR}/output/kubernetes)
  set_tests_properties(KubernetesManifest PROPERTIES ENVIRONMENT "IRAD_VALIDATION=1" LABELS cluster TIMEOUT 300)
endif()

# irad_bench_floor: benchmarks of the engine's internals beside the machine's floor (not a test).
add_subdirectory(bench)
