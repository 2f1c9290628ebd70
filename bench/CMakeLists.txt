find_package(benchmark REQUIRED)

# Every bench/bench_*.cpp is one Google Benchmark binary.
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(_src IN LISTS _benches)
  get_filename_component(_name "${_src}" NAME_WE)
  add_executable(csg_${_name} ${_src})
  target_link_libraries(csg_${_name} PRIVATE csg::csg benchmark::benchmark)
  target_include_directories(csg_${_name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  csg_aux_target_options(csg_${_name})
endforeach()
