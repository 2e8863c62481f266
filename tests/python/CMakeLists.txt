# Tests of the rendezvous Python module (docs/python.md), run with pytest by the
# interpreter the module is built for (Debian's /usr/bin/python3: python3-pytest).
# One ctest per test file; the module comes from this build tree (PYTHONPATH), and
# test_install.py checks that /usr/bin/python3 finds the same module without it.
if(NOT TARGET rendezvous_python)
  message(STATUS "Python module tests disabled: the module is not built")
  return()
endif()
execute_process(COMMAND "${RENDEZVOUS_PYTHON}" -c "import pytest, numpy"
                RESULT_VARIABLE _rv_pytest OUTPUT_QUIET ERROR_QUIET)
if(NOT _rv_pytest EQUAL 0)
  message(WARNING "Python module tests disabled: ${RENDEZVOUS_PYTHON} lacks pytest or numpy "
                  "(Debian: python3-pytest python3-numpy)")
  return()
endif()

set(_py_env
  "PYTHONPATH=$<TARGET_FILE_DIR:rendezvous_python>:${PROJECT_SOURCE_DIR}/python"
  "RENDEZVOUS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "RENDEZVOUS_PYTHON_BUILD_DIR=$<TARGET_FILE_DIR:rendezvous_python>"
  "RENDEZVOUS_CLI=$<$<TARGET_EXISTS:rendezvous_cli>:$<TARGET_FILE:rendezvous_cli>>"
  "MPLBACKEND=Agg"
  "PYTHONDONTWRITEBYTECODE=1")
file(GLOB _py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(_file ${_py_tests})
  get_filename_component(_name ${_file} NAME_WE)
  string(REPLACE "test_" "python." _test ${_name})
  add_test(NAME ${_test}
           COMMAND "${RENDEZVOUS_PYTHON}" -m pytest -q -p no:cacheprovider ${_file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${_test} PROPERTIES ENVIRONMENT "${_py_env}" LABELS python TIMEOUT 600)
endforeach()
# test_dask.py starts a LocalCluster of two worker processes (python3-distributed).
if(TEST python.dask)
  set_tests_properties(python.dask PROPERTIES LABELS "python;dask" TIMEOUT 120)
endif()
