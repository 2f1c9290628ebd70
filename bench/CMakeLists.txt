find_package(benchmark REQUIRED)

# Every bench/bench_*.cpp is one Google Benchmark binary. Each links only the components it
# times (listed below; the umbrella csg::csg otherwise), so that a broken component elsewhere
# does not stop the benchmarks from building.
set(_libs_bench_graph csg::core)
set(_libs_bench_model csg::model)
set(_libs_bench_nav csg::nav csg::text)
set(_libs_bench_text csg::text)
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(_src IN LISTS _benches)
  get_filename_component(_name "${_src}" NAME_WE)
  add_executable(csg_${_name} ${_src})
  if(DEFINED _libs_${_name})
    target_link_libraries(csg_${_name} PRIVATE ${_libs_${_name}} benchmark::benchmark)
  else()
    target_link_libraries(csg_${_name} PRIVATE csg::csg benchmark::benchmark)
  endif()
  target_include_directories(csg_${_name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  csg_aux_target_options(csg_${_name})
endforeach()
# The model bench times the model's own blocked GEMM helper (src/model/kernels.hpp).
target_include_directories(csg_bench_model PRIVATE "${PROJECT_SOURCE_DIR}/src/model")
target_compile_definitions(csg_bench_model PRIVATE CSG_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(csg_bench_text PRIVATE CSG_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(csg_bench_localizer PRIVATE CSG_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(csg_bench_nav PRIVATE CSG_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CSG_BENCH_DATA_DIR="${CSG_DATA_DIR}")

# Plain programs: the degree distribution of the real scenes, and the PyTorch comparison's driver
# (bench/pytorch_compare.py runs it).
add_executable(csg_bench_degrees degree_stats.cpp)
target_link_libraries(csg_bench_degrees PRIVATE csg::core)
target_compile_definitions(csg_bench_degrees PRIVATE CSG_BENCH_DATA_DIR="${CSG_DATA_DIR}")
csg_aux_target_options(csg_bench_degrees)

add_executable(csg_bench_compare compare_driver.cpp)
target_link_libraries(csg_bench_compare PRIVATE csg::model csg::text Threads::Threads)
target_include_directories(csg_bench_compare PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
csg_aux_target_options(csg_bench_compare)

# CI smoke run (not a timing check): every benchmark once, briefly. ctest -L bench
if(CSG_BUILD_TESTS)
  foreach(_src IN LISTS _benches)
    get_filename_component(_name "${_src}" NAME_WE)
    add_test(NAME smoke_${_name} COMMAND csg_${_name} --benchmark_min_time=0.001)
    set_tests_properties(smoke_${_name} PROPERTIES LABELS bench TIMEOUT 120)
  endforeach()
  add_test(NAME smoke_bench_degrees COMMAND csg_bench_degrees)
  set_tests_properties(smoke_bench_degrees PROPERTIES LABELS bench SKIP_RETURN_CODE 77 TIMEOUT 120)
  add_test(NAME smoke_bench_compare COMMAND csg_bench_compare mem 50)
  set_tests_properties(smoke_bench_compare PROPERTIES LABELS bench TIMEOUT 60)
  # Outputs of libcsg and PyTorch must agree (skipped, 77, where torch is not importable).
  # Debian's python3-torch lives under /usr/bin/python3; a pyenv python3 earlier on PATH lacks it.
  if(DEFINED CSG_PYTHON AND EXISTS "${CSG_PYTHON}")
    set(CSG_BENCH_PYTHON "${CSG_PYTHON}" CACHE FILEPATH "Python with torch for the PyTorch comparison")
  endif()
  find_program(CSG_BENCH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(CSG_BENCH_PYTHON NAMES python3)
  if(CSG_BENCH_PYTHON)
    add_test(NAME smoke_pytorch_compare
             COMMAND ${CSG_BENCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/pytorch_compare.py --driver $<TARGET_FILE:csg_bench_compare>
                     --sizes 10 50 --min-time 0.01 --targets 3 --batch 4)
    set_tests_properties(smoke_pytorch_compare PROPERTIES LABELS bench SKIP_RETURN_CODE 77 TIMEOUT 120)
  endif()
endif()
