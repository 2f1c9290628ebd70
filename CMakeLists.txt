cmake_minimum_required(VERSION 3.25)

# The version lives once, in include/csg/version.hpp.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/csg/version.hpp" _csg_ver REGEX "^#define CSG_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*CSG_VERSION_${_part} ([0-9]+).*" "\\1" CSG_VERSION_${_part} "${_csg_ver}")
endforeach()

project(csg
  VERSION ${CSG_VERSION_MAJOR}.${CSG_VERSION_MINOR}.${CSG_VERSION_PATCH}
  DESCRIPTION "Commonsense scene graphs for target localization and object search"
  LANGUAGES CXX)

# Tests, benchmarks and tools default on only when libcsg is the top-level project.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(CSG_MASTER_PROJECT ON)
else()
  set(CSG_MASTER_PROJECT OFF)
endif()

option(CSG_BUILD_TESTS "Build libcsg's tests" ${CSG_MASTER_PROJECT})
option(CSG_BUILD_BENCH "Build libcsg's benchmarks" ${CSG_MASTER_PROJECT})
option(CSG_BUILD_TOOLS "Build the csg-* command-line tools" ${CSG_MASTER_PROJECT})
option(CSG_INSTALL "Generate install rules" ${CSG_MASTER_PROJECT})
option(CSG_PRECOMPILE_HEADERS "Precompile the common standard / Eigen / json / gtest headers (faster builds)" OFF)
option(CSG_WITH_LLM "Build the LLM component (libcurl): LLM request resolution and csg-knowledge fill" ON)
option(CSG_BUILD_FUZZERS "Build the libFuzzer harnesses in tests/fuzz (Clang only; see scripts/fuzz.sh)" OFF)
option(CSG_WARNINGS_AS_ERRORS "Treat warnings as errors on libcsg's own targets" OFF)
option(CSG_NATIVE "Optimise for this machine's CPU (-march=native); the binaries may not run on other CPUs" OFF)
set(CSG_SANITIZE "" CACHE STRING "Sanitizers for libcsg's own targets: '', 'address,undefined' or 'thread'")
set(CSG_AUX_OPTIMIZATION "" CACHE STRING
    "Optimisation flag for the code of the tests, tools and fuzz harnesses only, e.g. -O0 in sanitizer builds (empty: the build's own; tests in optimised builds get -O1)")
set(CSG_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the public scene data (see scripts/fetch-data.sh); tests that need it skip when absent")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(CsgTargetOptions)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# simdjson: the JSON lexer under io::parse_json and the knowledge base's reader (README,
# docs/architecture.md). Optional: without it every JSON text goes through nlohmann's lexer, with
# the same results, 2-4x slower (the AArch64 cross build: Debian has no arm64 multiarch package).
find_package(simdjson 3 CONFIG QUIET)
option(CSG_WITH_SIMDJSON "Read JSON with simdjson (else nlohmann's lexer alone)" ${simdjson_FOUND})
if(CSG_WITH_SIMDJSON AND NOT simdjson_FOUND)
  message(FATAL_ERROR "CSG_WITH_SIMDJSON=ON but simdjson was not found (apt-get install libsimdjson-dev)")
endif()

# --- components -------------------------------------------------------------------------------
# libcsg is built as a few static components so that a broken or unfinished part cannot stop
# the others from building; consumers only ever see the umbrella target csg::csg.
add_subdirectory(src)

add_library(csg INTERFACE)
add_library(csg::csg ALIAS csg)
target_link_libraries(csg INTERFACE ${CSG_COMPONENTS})
target_compile_features(csg INTERFACE cxx_std_20)
# Whether the LLM component is there: the CMake variable CSG_WITH_LLM and the target csg::llm
# (find_package(csg) sets both); the tools and the functional tests get it as a definition.
if(CSG_WITH_LLM)
  set(CSG_WITH_LLM_DEFINE CSG_WITH_LLM=1)
else()
  set(CSG_WITH_LLM_DEFINE CSG_WITH_LLM=0)
endif()

if(CSG_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

if(CSG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python module (python/, docs/python.md): on when pybind11 is found.
set(CSG_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter (the model parity test, the Python module)")
if(NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE "${CSG_PYTHON}")
endif()
set(PYBIND11_FINDPYTHON ON)
# Not even looked for when turned off: pybind11's search needs the target's Python headers and
# library, which a cross build (scripts/test-arm.sh) does not have.
if(NOT DEFINED CSG_BUILD_PYTHON OR CSG_BUILD_PYTHON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(pybind11_FOUND AND CSG_SANITIZE)
  # A sanitized extension cannot be loaded by an uninstrumented interpreter.
  option(CSG_BUILD_PYTHON "Build the Python module csg (pybind11)" OFF)
  if(NOT CSG_BUILD_PYTHON)
    message(STATUS "CSG_SANITIZE is set: the Python module csg is not built")
  endif()
elseif(pybind11_FOUND)
  option(CSG_BUILD_PYTHON "Build the Python module csg (pybind11)" ON)
else()
  option(CSG_BUILD_PYTHON "Build the Python module csg (pybind11)" OFF)
  if(CSG_BUILD_PYTHON)
    message(FATAL_ERROR "CSG_BUILD_PYTHON=ON but pybind11 was not found (Debian: pybind11-dev python3-dev)")
  endif()
  message(STATUS "pybind11 not found: the Python module csg is not built (Debian: pybind11-dev python3-dev)")
endif()
if(CSG_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(CSG_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(CSG_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(CSG_INSTALL)
  include(CMakePackageConfigHelpers)
  if(CSG_WITH_LLM)
    install(DIRECTORY include/csg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  else()
    install(DIRECTORY include/csg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN llm EXCLUDE)
  endif()
  install(TARGETS csg ${CSG_COMPONENTS} EXPORT csgTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT csgTargets NAMESPACE csg:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/csg)
  configure_package_config_file(cmake/csgConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/csgConfig.cmake"
                                INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/csg)
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/csgConfigVersion.cmake"
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/csgConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/csgConfigVersion.cmake"
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/csg)
  install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/csg)
endif()
