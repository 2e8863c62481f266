# Install the library into a scratch prefix, then configure, build and run a
# project that uses it through find_package(rendezvous): the tiny consumer here,
# and the example of examples/ (a scenario built in C++, run, outputs written).
add_test(NAME packaging_find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DEXECUTABLE=consumer
    "-DEXPECT=tau = "
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(packaging_find_package_consumer PROPERTIES LABELS packaging TIMEOUT 300)

add_test(NAME packaging_example_circle_team
  COMMAND ${CMAKE_COMMAND}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE=${PROJECT_SOURCE_DIR}/examples
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/example-work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DEXECUTABLE=circle_team
    -DVALIDATE=out/circle/scenario.yaml
    "-DRUN_ARGS=out/circle;8"
    "-DEXPECT=rendezvous reached at t = "
    "-DEXPECT_FILES=out/circle/summary.json;out/circle/timeseries.csv;out/circle/robots.csv;out/circle/scenario.yaml"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(packaging_example_circle_team PROPERTIES LABELS packaging TIMEOUT 300)
