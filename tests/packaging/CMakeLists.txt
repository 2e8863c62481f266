# Installs the library into a scratch prefix, then configures, builds and runs a
# tiny consumer project that uses find_package(rendezvous).
add_test(NAME packaging_find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(packaging_find_package_consumer PROPERTIES LABELS packaging TIMEOUT 300)
