find_package(CLI11 2.1 REQUIRED CONFIG)

add_executable(irad main.cpp render_estimate.cpp command_line.cpp cli_args.cpp environment_option.cpp setting_names.cpp output_files.cpp animate.cpp merge.cpp scene_source.cpp reference_cache.cpp bench.cpp bench_csv.cpp plot.cpp)
target_link_libraries(irad PRIVATE irad::engine CLI11::CLI11)
target_compile_options(irad PRIVATE -Wall -Wextra)

# test_bench and test_cli_animate run this executable (tests/ is configured after samples/, hence the deferral).
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _irad_bench_test_depends)
function(_irad_bench_test_depends)
  foreach(test test_bench test_cli_animate)
    if(TARGET ${test})
      add_dependencies(${test} irad)
    endif()
  endforeach()
endfunction()
