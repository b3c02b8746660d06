# `import pelletdem` (pybind11 from Debian): built by default when pybind11 and the Python
# headers are found; not in sanitizer builds (an ASan module cannot load into a plain Python).
# Debian's interpreter where present (python3-dev, python3-numpy and python3-pytest are its
# packages), not a python3 that comes first in PATH.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "pelletdem: no pybind11 or Python headers: the Python module is not built")
  return()
endif()

set(package_dir ${PROJECT_BINARY_DIR}/python/pelletdem)
pybind11_add_module(_pelletdem module.cpp)
target_link_libraries(_pelletdem PRIVATE pelletdem::core pelletdem::internal)
pelletdem_target_warnings(_pelletdem)
set_target_properties(_pelletdem PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir}
                      INSTALL_RPATH "$ORIGIN/../../..")
configure_file(pelletdem/__init__.py ${package_dir}/__init__.py COPYONLY)
# The build tree's CLI, for pelletdem.sweep() before installation.
file(GENERATE OUTPUT ${package_dir}/_build_info.py
     CONTENT "CLI = \"$<TARGET_FILE:pelletdem>\"\n")

# For the tests (tests/CMakeLists.txt registers the pytest run when these are set).
set(PELLETDEM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)
set(PELLETDEM_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
install(TARGETS _pelletdem LIBRARY DESTINATION lib/python3/dist-packages/pelletdem)
install(FILES pelletdem/__init__.py DESTINATION lib/python3/dist-packages/pelletdem)
