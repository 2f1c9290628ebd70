# Per-target options for libcsg's own targets: language level, warnings, sanitizers.
# Nothing here is set globally, so a consumer's flags stay its own.

function(csg_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                                             -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
                                             -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # GCC 12 reports false -Wrestrict positives inside std::string (GCC PR 105651).
      target_compile_options(${target} PRIVATE -Wno-restrict)
    endif()
    if(CSG_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
  csg_target_sanitize(${target})
  if(CSG_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # PUBLIC: everything that links libcsg must see the same vector ISA, or Eigen's alignment
    # (EIGEN_MAX_ALIGN_BYTES) differs between allocating and freeing translation units.
    target_compile_options(${target} PUBLIC -march=native)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      # GCC 12's AVX-512 intrinsic headers trip -Wmaybe-uninitialized inside Eigen (GCC PR 105593).
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
    endif()
  endif()
endfunction()

# Test, bench and tool targets: sanitizers as the library, a lighter warning set.
function(csg_aux_target_options target)
  target_compile_features(${target} PRIVATE cxx_std_20)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-restrict)
      if(CSG_NATIVE AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
        target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)  # GCC PR 105593
      endif()
    endif()
  endif()
  csg_target_sanitize(${target})
endfunction()

# csg_aux_optimization([default...]): in the calling folder, CSG_AUX_OPTIMIZATION when set, else
# the given default options, for the targets' own code: the tests, the tools and the fuzz
# harnesses, never the library (a macro: add_compile_options acts on the caller's folder).
macro(csg_aux_optimization)
  if(CSG_AUX_OPTIMIZATION)
    add_compile_options(${CSG_AUX_OPTIMIZATION})
  elseif(${ARGC} GREATER 0)
    add_compile_options(${ARGN})
  endif()
endmacro()

function(csg_target_sanitize target)
  if(CSG_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${CSG_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
    if(CSG_SANITIZE MATCHES "address" AND CSG_SANITIZE MATCHES "undefined")
      # UBSan's object-size check finds out-of-bounds accesses that AddressSanitizer finds anyway
      # (exactly, where object-size sees only what __builtin_object_size knows), and it was a
      # quarter of the compile time of the Eigen-heavy files (clang 14: link_head.cpp 24 -> 19 s).
      target_compile_options(${target} PRIVATE -fno-sanitize=object-size)
    endif()
    target_link_options(${target} PUBLIC -fsanitize=${CSG_SANITIZE})
    # Clang 14 defines no __SANITIZE_ADDRESS__ / __SANITIZE_THREAD__: code that must know (malloc
    # hooks, address-space limits) tests this instead, whichever compiler built it.
    target_compile_definitions(${target} PRIVATE CSG_SANITIZED=1)
  endif()
endfunction()

# csg_add_component(NAME DIRS dir... [DEPS target...] [PUBLIC_LIBS lib...])
# Every .cpp directly inside the listed src/ folders becomes part of the static library csg_NAME.
function(csg_add_component name)
  cmake_parse_arguments(ARG "" "" "DIRS;DEPS;PUBLIC_LIBS" ${ARGN})
  set(_sources)
  foreach(_dir IN LISTS ARG_DIRS)
    file(GLOB _s CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/*.cpp")
    list(APPEND _sources ${_s})
  endforeach()
  if(NOT _sources)
    message(STATUS "libcsg component '${name}' has no sources yet; skipped")
    return()
  endif()
  add_library(csg_${name} STATIC ${_sources})
  add_library(csg::${name} ALIAS csg_${name})
  set_target_properties(csg_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME csg_${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(csg_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(csg_${name} PUBLIC ${ARG_DEPS} ${ARG_PUBLIC_LIBS})
  csg_target_options(csg_${name})
  # All components compile with the same flags, so they share csg_core's precompiled header.
  if(name STREQUAL "core")
    csg_precompile_headers(csg_${name} LIBRARY)
  else()
    csg_precompile_headers(csg_${name} REUSE csg_core)
  endif()
  set(CSG_COMPONENTS ${CSG_COMPONENTS} csg_${name} PARENT_SCOPE)
endfunction()

# csg_precompile_headers(target LIBRARY|TEST|TOOL | REUSE owner), with -DCSG_PRECOMPILE_HEADERS=ON
# only: the standard, Eigen, nlohmann-json (for tests GoogleTest, for tools CLI11 and spdlog)
# headers that nearly every translation unit includes, parsed once per group of targets with identical flags instead of
# once per file. A build-time option only (CI and scripts/test.sh turn it on): the sources include
# what they use and compile the same without it. -Winvalid-pch: a header that cannot be used
# (flags differ from its owner's) is reported rather than silently reparsed.
set(_csg_pch_std <algorithm> <cmath> <cstdint> <filesystem> <functional> <map> <memory> <optional> <set>
                 <string> <string_view> <unordered_map> <vector> <Eigen/Core> <nlohmann/json.hpp>)
function(csg_precompile_headers target kind)
  if(NOT CSG_PRECOMPILE_HEADERS)
    return()
  endif()
  if(kind STREQUAL "REUSE")
    target_precompile_headers(${target} REUSE_FROM ${ARGV2})
  elseif(kind STREQUAL "TEST")
    target_precompile_headers(${target} PRIVATE ${_csg_pch_std} <gtest/gtest.h>)
  elseif(kind STREQUAL "TOOL")
    target_precompile_headers(${target} PRIVATE ${_csg_pch_std} <CLI/CLI.hpp> <spdlog/spdlog.h>)
  else()
    target_precompile_headers(${target} PRIVATE ${_csg_pch_std})
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Winvalid-pch)
  endif()
endfunction()
