find_package(GTest REQUIRED)
include(GoogleTest)

# The tests' own code at -O1 in optimised builds: the library, the tools and the benchmarks they
# exercise keep the build's flags (-O3), while the test files (gtest macros, reference loops)
# compile about a third faster, which is most of what CI's Release stage spends beyond the library.
# CSG_AUX_OPTIMIZATION replaces that (CI's sanitizer trees: -O0, half the instrumented compile
# time of a test file; the sanitizers check -O0 code at least as closely).
csg_aux_optimization($<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:-O1>)

# Helpers every test may use: data locations, skipping without ../shared, running tools.
file(GLOB _support CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
add_library(csg_test_support STATIC ${_support})
target_include_directories(csg_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/support")
target_link_libraries(csg_test_support PUBLIC csg::csg GTest::gtest)
target_compile_definitions(csg_test_support PUBLIC
  CSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CSG_DEFAULT_DATA_DIR="${CSG_DATA_DIR}"
  CSG_BINARY_DIR="${PROJECT_BINARY_DIR}"
  CSG_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")
csg_aux_target_options(csg_test_support)
csg_precompile_headers(csg_test_support TEST)

# csg_add_test_suite(NAME DIRS dir... [LIBS lib...]): one gtest binary per folder set,
# each TEST registered with CTest on its own (label = NAME).
function(csg_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "DIRS;LIBS;LABELS" ${ARGN})
  set(_sources)
  foreach(_dir IN LISTS ARG_DIRS)
    file(GLOB _s CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/*.cpp")
    list(APPEND _sources ${_s})
  endforeach()
  if(NOT _sources)
    return()
  endif()
  add_executable(csg_test_${name} ${_sources})
  target_link_libraries(csg_test_${name} PRIVATE csg_test_support GTest::gtest_main ${ARG_LIBS})
  csg_aux_target_options(csg_test_${name})
  # The suites that also use cpp-httplib compile with its definitions, so they need their own header.
  if(name MATCHES "^(functional|llm)$")
    csg_precompile_headers(csg_test_${name} TEST)
  else()
    csg_precompile_headers(csg_test_${name} REUSE csg_test_support)
  endif()
  gtest_discover_tests(csg_test_${name} PROPERTIES LABELS "${name};${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

csg_add_test_suite(core DIRS unit/core LABELS unit)
csg_add_test_suite(io DIRS unit/io LABELS unit)
csg_add_test_suite(functional DIRS functional LABELS functional)
# The functional tests run every tool.
if(TARGET csg_test_functional)
  target_compile_definitions(csg_test_functional PRIVATE ${CSG_WITH_LLM_DEFINE})
  foreach(_tool csg-build csg-vectors csg-knowledge csg-eval csg-search csg-localize csg-train)
    if(TARGET ${_tool})
      add_dependencies(csg_test_functional ${_tool})
    endif()
  endforeach()
endif()
foreach(_comp text model nav llm pipeline train eval viz search)
  if(TARGET csg_${_comp})
    csg_add_test_suite(${_comp} DIRS unit/${_comp} LABELS unit)
  endif()
endforeach()
# The tools' own helpers (tools/common: csg-build's summary, csg-localize's job lists,
# csg-knowledge's reports), built with the tools.
if(TARGET csg_tools_common)
  csg_add_test_suite(tools DIRS unit/tools LIBS csg_tools_common LABELS unit)
endif()
# The dispatch tests call the model's internal kernel table (src/model/dispatch.hpp).
if(TARGET csg_test_model)
  target_include_directories(csg_test_model PRIVATE "${PROJECT_SOURCE_DIR}/src/model")
  # A static link (cmake/toolchains/aarch64-linux-gnu.cmake) takes malloc from libc.a together
  # with __libc_malloc, so the allocation test cannot replace it there (operator new still counts).
  if(CMAKE_EXE_LINKER_FLAGS MATCHES "(^| )-static( |$)")
    target_compile_definitions(csg_test_model PRIVATE CSG_NO_MALLOC_HOOK)
  endif()
endif()

# The llm tests run a real HTTP server on loopback (cpp-httplib). Debian's libcpp-httplib-dev has
# no CMake package, only pkg-config (and a compiled library whose ABI depends on its -D flags).
# csg_test_functional runs the same server for `csg-knowledge fill`.
foreach(_t csg_test_llm csg_test_functional)
  if(TARGET ${_t})
    find_package(httplib QUIET)
    if(TARGET httplib::httplib)
      target_link_libraries(${_t} PRIVATE httplib::httplib)
    else()
      find_package(PkgConfig REQUIRED)
      if(NOT TARGET PkgConfig::CPPHTTPLIB)
        pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
      endif()
      target_link_libraries(${_t} PRIVATE PkgConfig::CPPHTTPLIB)
    endif()
  endif()
endforeach()

# --- CSG-TL parity with a plain-PyTorch reference ----
# The driver writes random models + inputs + C++ outputs; the script recomputes them in PyTorch.
# The script exits 77 (skipped) when torch cannot be imported.
set(CSG_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with torch, for the model parity test")
if(TARGET csg_model)
  add_executable(csg_model_parity_driver "${CMAKE_CURRENT_SOURCE_DIR}/python/parity_driver.cpp")
  target_link_libraries(csg_model_parity_driver PRIVATE csg::csg)
  csg_aux_target_options(csg_model_parity_driver)
  add_test(NAME model_pytorch_parity
           COMMAND ${CSG_PYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/python/check_parity.py"
                   --driver $<TARGET_FILE:csg_model_parity_driver>
                   "--emulator=${CMAKE_CROSSCOMPILING_EMULATOR}"
                   --shipped "${PROJECT_SOURCE_DIR}/data/models/csg-tl.csgm" "${PROJECT_SOURCE_DIR}/data/models/csg-tl-nocs.csgm"
                   "${PROJECT_SOURCE_DIR}/data/models/csg-tl-cacheable.csgm")
  set_tests_properties(model_pytorch_parity PROPERTIES SKIP_RETURN_CODE 77 LABELS "model;parity" TIMEOUT 300)
endif()

# scripts/housekeep-orm-votes.py (Housekeep's amt_data -> the votes csg-eval orr reads) on synthetic
# annotations written by the test, read back by csg-eval orr.
add_test(NAME script_housekeep_orm_votes
         COMMAND ${CSG_PYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_housekeep_orm_votes.py"
                 "${PROJECT_SOURCE_DIR}/scripts/housekeep-orm-votes.py"
                 "$<$<TARGET_EXISTS:csg-eval>:$<TARGET_FILE:csg-eval>>")
set_tests_properties(script_housekeep_orm_votes PROPERTIES LABELS "scripts")

# The sources follow .clang-format (clang-format 14; skipped when it is not installed).
add_test(NAME format_check COMMAND "${PROJECT_SOURCE_DIR}/scripts/format.sh" --check)
set_tests_properties(format_check PROPERTIES SKIP_RETURN_CODE 77 LABELS "style")
