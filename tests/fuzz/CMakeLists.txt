# libFuzzer harnesses, one per parser. A separate configure with Clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCSG_BUILD_FUZZERS=ON -DCSG_SANITIZE=address,undefined
# scripts/fuzz.sh does this, builds and runs every harness on its seed corpus (corpus/<harness>/).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CSG_BUILD_FUZZERS needs Clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()

# Coverage feedback from the library itself, not only from the harnesses.
foreach(_comp IN LISTS CSG_COMPONENTS)
  target_compile_options(${_comp} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

# The harnesses' own code (thin: they call the parsers) may be compiled at CSG_AUX_OPTIMIZATION.
csg_aux_optimization()

set(CSG_FUZZ_LIBS)
foreach(_comp core text model llm)
  if(TARGET csg_${_comp})
    list(APPEND CSG_FUZZ_LIBS csg_${_comp})
  endif()
endforeach()

file(GLOB _harnesses CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp")
set(CSG_FUZZERS)
foreach(_src IN LISTS _harnesses)
  get_filename_component(_name "${_src}" NAME_WE)
  if(_name STREQUAL "fuzz_llm_reply" AND NOT TARGET csg_llm)
    continue()  # a build without the LLM component (CSG_WITH_LLM=OFF) has no reply parser to fuzz
  endif()
  add_executable(${_name} "${_src}")
  # Only the components with parsers: the others (nav, search, ...) need not be built for fuzzing.
  target_link_libraries(${_name} PRIVATE ${CSG_FUZZ_LIBS})
  target_compile_definitions(${_name} PRIVATE CSG_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  csg_aux_target_options(${_name})
  target_compile_options(${_name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -g)
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer,address,undefined)
  list(APPEND CSG_FUZZERS ${_name})
endforeach()

# Writes the binary seeds (vectors, weights) that tests/fuzz/corpus holds; not a fuzzer.
add_executable(csg_fuzz_make_seeds "${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.cpp")
target_link_libraries(csg_fuzz_make_seeds PRIVATE ${CSG_FUZZ_LIBS})
csg_aux_target_options(csg_fuzz_make_seeds)

add_custom_target(csg_fuzzers DEPENDS ${CSG_FUZZERS})
