# Tests of the plotting package python/rendezvous_plot (docs/figures.md).
# Python unittest modules run with a system interpreter that has numpy and
# matplotlib (Debian: python3-matplotlib); a pyenv python3 on PATH usually lacks them.
set(RENDEZVOUS_PLOT_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "Python interpreter with numpy and matplotlib for the plot tests")
if(NOT EXISTS "${RENDEZVOUS_PLOT_PYTHON}")
  message(STATUS "plot tests disabled: ${RENDEZVOUS_PLOT_PYTHON} not found")
  return()
endif()
execute_process(COMMAND "${RENDEZVOUS_PLOT_PYTHON}" -c "import numpy, matplotlib"
                RESULT_VARIABLE _rv_plot_deps OUTPUT_QUIET ERROR_QUIET)
if(NOT _rv_plot_deps EQUAL 0)
  message(STATUS "plot tests disabled: ${RENDEZVOUS_PLOT_PYTHON} lacks numpy or matplotlib")
  return()
endif()

set(_plot_src ${CMAKE_CURRENT_SOURCE_DIR})
set(_plot_out ${CMAKE_CURRENT_BINARY_DIR}/artifacts)      # screenshots etc.
set(_plot_run ${CMAKE_CURRENT_BINARY_DIR}/experiment2_run) # the run every test plots
set(_plot_pp ${PROJECT_SOURCE_DIR}/python)

# The command-line executable: the library owns the target name `rendezvous`, so the
# CLI target is rendezvous_cli (OUTPUT_NAME rendezvous). Without it the tests use a
# SYNTHETIC run (tests/plots/synthetic_run.py) in the same format.
set(_plot_cli_target "")
foreach(_t rendezvous_cli rendezvous)
  if(TARGET ${_t} AND _plot_cli_target STREQUAL "")
    get_target_property(_type ${_t} TYPE)
    if(_type STREQUAL "EXECUTABLE")
      set(_plot_cli_target ${_t})
    endif()
  endif()
endforeach()

if(_plot_cli_target)
  set(_plot_kind real)
  add_test(NAME plots_make_run
           COMMAND $<TARGET_FILE:${_plot_cli_target}> run
                   ${PROJECT_SOURCE_DIR}/scenarios/experiment2_ideal.yaml --out ${_plot_run} --no-plots)
else()
  set(_plot_kind synthetic)
  add_test(NAME plots_make_run
           COMMAND "${RENDEZVOUS_PLOT_PYTHON}" ${_plot_src}/synthetic_run.py ${_plot_run})
endif()
set_tests_properties(plots_make_run PROPERTIES FIXTURES_SETUP plots_run LABELS plots
                     TIMEOUT 300)

set(_plot_env
  "PYTHONPATH=${_plot_pp}"
  "RENDEZVOUS_PLOT_PYTHONPATH=${_plot_pp}"
  "RENDEZVOUS_PLOT_RUN_DIR=${_plot_run}"
  "RENDEZVOUS_PLOT_RUN_KIND=${_plot_kind}"
  "RENDEZVOUS_PLOT_OUT=${_plot_out}"
  "RENDEZVOUS_PLOT_ALREADY_PLOTTED=1"
  "MPLBACKEND=Agg"
  "PYTHONDONTWRITEBYTECODE=1")

# Plot the run once with the real command line; the timing line lands in the test log.
add_test(NAME plots_render
         COMMAND ${CMAKE_COMMAND} -E env ${_plot_env}
                 "${RENDEZVOUS_PLOT_PYTHON}" -m rendezvous_plot ${_plot_run} --timing)
set_tests_properties(plots_render PROPERTIES FIXTURES_REQUIRED plots_run
                     FIXTURES_SETUP plots_report LABELS plots TIMEOUT 300)

if(_plot_cli_target)
  list(APPEND _plot_env "RENDEZVOUS_CLI=$<TARGET_FILE:${_plot_cli_target}>")
endif()

foreach(_m test_figures test_paper_figures test_bad_input test_progress test_cli test_browser
           test_collision_marks
           test_readme_images test_png_writer)
  string(REPLACE "test_" "plots_" _name ${_m})
  add_test(NAME ${_name}
           COMMAND "${RENDEZVOUS_PLOT_PYTHON}" -m unittest -v ${_m}
           WORKING_DIRECTORY ${_plot_src})
  set_tests_properties(${_name} PROPERTIES ENVIRONMENT "${_plot_env}" LABELS plots
                       FIXTURES_REQUIRED "plots_run;plots_report" TIMEOUT 300)
endforeach()
