# The Python module `csg`: python/csg/ (pure Python) + csg._csg (pybind11, python/src/).
# In the build tree the package is assembled in <build>/python/csg (PYTHONPATH=<build>/python);
# `cmake --install` puts it in CSG_PYTHON_INSTALL_DIR under the prefix (docs/python.md).
# NO_EXTRAS: no link-time optimisation (a minute of serial LTRANS on a shared 2-core machine, for a
# layer that only forwards calls).
pybind11_add_module(csg_python MODULE NO_EXTRAS "${CMAKE_CURRENT_SOURCE_DIR}/src/module.cpp")
target_link_libraries(csg_python PRIVATE csg::csg)
csg_aux_target_options(csg_python)
set(_pkg "${CMAKE_CURRENT_BINARY_DIR}/csg")
set_target_properties(csg_python PROPERTIES OUTPUT_NAME _csg LIBRARY_OUTPUT_DIRECTORY "${_pkg}")

file(GLOB _py_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/csg/*.py")
foreach(_f IN LISTS _py_sources)
  get_filename_component(_name "${_f}" NAME)
  configure_file("${_f}" "${_pkg}/${_name}" COPYONLY)
endforeach()
# Where the package finds the shipped data (csg/__init__.py, share_dirs()): the source tree's
# data/ in the build tree; a path relative to the package once installed, so that
# `cmake --install --prefix P` works for any P.
set(CSG_PY_SOURCE_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
set(CSG_PY_SHARE_RELATIVE "")
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/paths.py.in" "${_pkg}/_paths.py" @ONLY)

if(SKBUILD)
  # pip install . (scikit-build-core): the package and the shipped data go into the wheel.
  install(TARGETS csg_python LIBRARY DESTINATION csg)
  install(FILES ${_py_sources} DESTINATION csg)
  set(CSG_PY_SOURCE_DATA_DIR "")
  set(CSG_PY_SHARE_RELATIVE "share")
  configure_file("${CMAKE_CURRENT_SOURCE_DIR}/paths.py.in" "${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py" @ONLY)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py" DESTINATION csg)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/data/" DESTINATION csg/share)
elseif(CSG_INSTALL)
  set(CSG_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
      CACHE STRING "Folder under the install prefix for the Python package csg (add it to PYTHONPATH)")
  set(CSG_PY_SOURCE_DATA_DIR "")
  file(RELATIVE_PATH CSG_PY_SHARE_RELATIVE "/p/${CSG_PYTHON_INSTALL_DIR}/csg" "/p/${CMAKE_INSTALL_DATADIR}/csg")
  configure_file("${CMAKE_CURRENT_SOURCE_DIR}/paths.py.in" "${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py" @ONLY)
  install(TARGETS csg_python LIBRARY DESTINATION "${CSG_PYTHON_INSTALL_DIR}/csg")
  install(FILES ${_py_sources} "${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py" DESTINATION "${CSG_PYTHON_INSTALL_DIR}/csg")
endif()

if(CSG_BUILD_TESTS)
  # pytest (Debian python3-pytest); each test file is one CTest test, label python.
  execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pytest, numpy" RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
  add_test(NAME python_import_build COMMAND "${Python_EXECUTABLE}" -c "import csg, sys; print(csg.__version__, csg.__file__)")
  set_tests_properties(python_import_build PROPERTIES LABELS python ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}")
  if(_no_pytest)
    message(STATUS "pytest or numpy not importable by ${Python_EXECUTABLE}: the Python tests are not registered (Debian: python3-pytest python3-numpy)")
  else()
    file(GLOB _py_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
    foreach(_t IN LISTS _py_tests)
      get_filename_component(_name "${_t}" NAME_WE)
      add_test(NAME python_${_name}
               COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${_t}"
               WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
      set_tests_properties(python_${_name} PROPERTIES LABELS python SKIP_RETURN_CODE 5 TIMEOUT 180
        ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};CSG_TOOLS_DIR=${PROJECT_BINARY_DIR}/tools;CSG_SOURCE_DIR=${PROJECT_SOURCE_DIR};CSG_DATA_DIR=${CSG_DATA_DIR}")
    endforeach()
  endif()
endif()
