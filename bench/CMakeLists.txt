# Benchmarks and peer baselines: never run by the test suite (STYLE.md).
# Build: cmake -S . -B build-perf -G Ninja -DRENDEZVOUS_BUILD_BENCHMARKS=ON
# Run:   bench/run.sh build-perf
find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)

add_executable(rendezvous_bench ${CMAKE_CURRENT_SOURCE_DIR}/fast_bench.cpp)
target_link_libraries(rendezvous_bench PRIVATE rendezvous::rendezvous benchmark::benchmark)
target_compile_options(rendezvous_bench PRIVATE -Wall -Wextra)
# experiment1.hpp reuses the tests' Experiment 1 fixture (tests/sim/sim_fixtures.hpp).
target_include_directories(rendezvous_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# Whole-program driver for bench/compare.py: runs one scenario on the fast engine
# (and the reference) and prints JSON.
add_executable(rendezvous_fast_run ${CMAKE_CURRENT_SOURCE_DIR}/fast_run.cpp)
target_link_libraries(rendezvous_fast_run PRIVATE rendezvous::rendezvous CLI11::CLI11)
target_compile_options(rendezvous_fast_run PRIVATE -Wall -Wextra)
target_include_directories(rendezvous_fast_run PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# The parse and write phases of `rendezvous run` without the simulation (session 12).
add_executable(rendezvous_io_phases ${CMAKE_CURRENT_SOURCE_DIR}/io_phases.cpp)
target_link_libraries(rendezvous_io_phases PRIVATE rendezvous::io)
target_compile_options(rendezvous_io_phases PRIVATE -Wall -Wextra)
