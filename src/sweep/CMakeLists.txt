# Library part "sweep": Monte Carlo sweeps over scenarios (docs/sweep.md).
# Needs the io part (scenarios) and threads.
find_package(Threads REQUIRED)
file(GLOB RENDEZVOUS_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rendezvous_sweep STATIC ${RENDEZVOUS_SWEEP_SOURCES})
add_library(rendezvous::sweep ALIAS rendezvous_sweep)
target_compile_features(rendezvous_sweep PUBLIC cxx_std_20)
target_link_libraries(rendezvous_sweep PUBLIC rendezvous::io Threads::Threads)
target_compile_options(rendezvous_sweep PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(rendezvous_sweep PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sweep)
