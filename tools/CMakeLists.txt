find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
# Only set in CI's sanitizer trees (-O0): tools built to be run by the tests, not to be installed.
csg_aux_optimization()

# Options, logging and the exception -> exit code mapping shared by every tool.
file(GLOB _common CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp")
add_library(csg_tools_common STATIC ${_common})
target_include_directories(csg_tools_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(csg_tools_common PUBLIC csg::csg CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(csg_tools_common PUBLIC ${CSG_WITH_LLM_DEFINE})
csg_aux_target_options(csg_tools_common)
# Where default_data_path() looks for the shipped data (tools/common/data_path.hpp).
set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/common/data_path.cpp" PROPERTIES COMPILE_DEFINITIONS
  "CSG_SOURCE_DATA_DIR=\"${PROJECT_SOURCE_DIR}/data\";CSG_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/csg\"")
# CLI11 and spdlog are header-only here and every tool file includes them: parsed once (the
# tools' compile time in CI's sanitizer tree 184 -> 151 s; the rest is their code generation). data_path.cpp has its own definitions,
# which a shared header would not match, and includes neither.
csg_precompile_headers(csg_tools_common TOOL)
set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/common/data_path.cpp" PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

# Every folder tools/csg-*/ with a main.cpp is one tool.
file(GLOB _tool_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/csg-*")
foreach(_dir IN LISTS _tool_dirs)
  if(IS_DIRECTORY "${_dir}" AND EXISTS "${_dir}/main.cpp")
    get_filename_component(_tool "${_dir}" NAME)
    file(GLOB _src CONFIGURE_DEPENDS "${_dir}/*.cpp")
    add_executable(${_tool} ${_src})
    target_link_libraries(${_tool} PRIVATE csg_tools_common)
    csg_aux_target_options(${_tool})
    csg_precompile_headers(${_tool} REUSE csg_tools_common)
    if(CSG_INSTALL)
      install(TARGETS ${_tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    endif()
  endif()
endforeach()
