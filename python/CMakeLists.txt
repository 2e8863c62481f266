# The plotting package (docs/figures.md): pure Python, run by the system
# interpreter as `python3 -m rendezvous_plot DIR` with PYTHONPATH set to
# ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/rendezvous/python.
set(RENDEZVOUS_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/rendezvous/python CACHE STRING
    "Install folder (relative to the prefix) of the rendezvous_plot package")
install(DIRECTORY rendezvous_plot
        DESTINATION ${RENDEZVOUS_PYTHON_INSTALL_DIR}
        COMPONENT plot
        FILES_MATCHING PATTERN "*.py"
        PATTERN "__pycache__" EXCLUDE)

# ---------------------------------------------------------------------------
# The `rendezvous` Python module (docs/python.md): the pure-Python package
# python/rendezvous/ over the compiled extension `_rendezvous` (pybind11), built
# for Debian's interpreter. The build tree is importable as it stands:
# ${PROJECT_BINARY_DIR}/python holds _rendezvous*.so and rendezvous.pth, whose two
# lines (that folder, then python/ for the packages rendezvous and rendezvous_plot)
# scripts/setup.sh copies into /usr/bin/python3's site folder (an editable install:
# a rebuild is what every interpreter and Jupyter kernel imports next).
# ---------------------------------------------------------------------------
set(RENDEZVOUS_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "Python interpreter the rendezvous module is built for (Debian's, with numpy)")
set(_rv_pybind11_found OFF)
if(EXISTS "${RENDEZVOUS_PYTHON}")
  set(Python_EXECUTABLE "${RENDEZVOUS_PYTHON}")
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(_rv_pybind11_found ON)
  endif()
endif()
option(RENDEZVOUS_BUILD_PYTHON "Build the rendezvous Python module (needs pybind11-dev, python3-dev)"
       ${_rv_pybind11_found})
if(NOT RENDEZVOUS_BUILD_PYTHON)
  message(STATUS "rendezvous Python module not built (RENDEZVOUS_BUILD_PYTHON=OFF)")
  return()
endif()
if(NOT _rv_pybind11_found)
  message(FATAL_ERROR "RENDEZVOUS_BUILD_PYTHON=ON but pybind11 for ${RENDEZVOUS_PYTHON} was not "
                      "found (Debian: apt-get install pybind11-dev python3-dev)")
endif()

set(RENDEZVOUS_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(rendezvous_python MODULE bindings/rendezvous_module.cpp)
target_link_libraries(rendezvous_python PRIVATE rendezvous::sweep)
target_compile_options(rendezvous_python PRIVATE -Wall -Wextra)
set_target_properties(rendezvous_python PROPERTIES
  OUTPUT_NAME _rendezvous
  LIBRARY_OUTPUT_DIRECTORY ${RENDEZVOUS_PYTHON_BUILD_DIR})
file(WRITE ${RENDEZVOUS_PYTHON_BUILD_DIR}/rendezvous.pth
     "${RENDEZVOUS_PYTHON_BUILD_DIR}\n${CMAKE_CURRENT_SOURCE_DIR}\n")
# An installed copy (cmake --install): the extension module and the package (with its
# .pyi type hints) are installed beside rendezvous_plot in ${RENDEZVOUS_PYTHON_INSTALL_DIR}.
install(TARGETS rendezvous_python LIBRARY DESTINATION ${RENDEZVOUS_PYTHON_INSTALL_DIR}
        COMPONENT python)
install(DIRECTORY rendezvous DESTINATION ${RENDEZVOUS_PYTHON_INSTALL_DIR} COMPONENT python
        FILES_MATCHING PATTERN "*.py" PATTERN "*.pyi" PATTERN "py.typed"
        PATTERN "__pycache__" EXCLUDE)
