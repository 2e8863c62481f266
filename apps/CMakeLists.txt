# The `rendezvous` command (docs/cli.md). The target is rendezvous_cli because
# the core library already owns the target name `rendezvous`.
find_package(CLI11 REQUIRED)

add_executable(rendezvous_cli
  rendezvous_main.cpp
  run_command.cpp
  validate_command.cpp
  plot_command.cpp
  plotting.cpp
  options.cpp
  progress.cpp
  sweep_command.cpp
  sweep_submit_command.cpp)
set_target_properties(rendezvous_cli PROPERTIES OUTPUT_NAME rendezvous)
target_link_libraries(rendezvous_cli PRIVATE rendezvous::io rendezvous::sweep CLI11::CLI11)
target_compile_definitions(rendezvous_cli PRIVATE RENDEZVOUS_VERSION="${PROJECT_VERSION}"
  RENDEZVOUS_SOURCE_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python"
  RENDEZVOUS_PYTHON_INSTALL_DIR="${RENDEZVOUS_PYTHON_INSTALL_DIR}")
target_compile_options(rendezvous_cli PRIVATE -Wall -Wextra -Wpedantic)
if(RENDEZVOUS_BUILD_DEPLOY)
  # `run --mcap`: the run as a ROS 2 bag, with the deployment's message types.
  target_link_libraries(rendezvous_cli PRIVATE rendezvous::deploy)
  target_compile_definitions(rendezvous_cli PRIVATE RENDEZVOUS_HAVE_RUN_MCAP)
  # The run's messages are encoded with Fast CDR alone (deploy/src/run_mcap.cpp), so
  # nothing the CLI calls needs Fast DDS: --as-needed leaves libfastrtps out of its
  # DT_NEEDED list, and every command starts without loading and relocating it
  # (measured: 7.1-7.3 ms of start-up with it, 2.9-3.0 ms without; bench/README.md).
  target_link_options(rendezvous_cli PRIVATE LINKER:--as-needed)
endif()
# The command's allocator: jemalloc with transparent huge pages (apps/rendezvous_main.cpp
# sets its malloc_conf). On this project's VMs a page fault costs several microseconds, and
# a recorded run touches much fresh memory: the 10^5-robot run took 145k faults with
# glibc's malloc and 9k with this, experiment1.yaml's whole process 49 against 40 ms
# (bench/README.md, session 15). The sanitizer builds keep their runtimes' allocator.
option(RENDEZVOUS_USE_JEMALLOC "Link the rendezvous command with jemalloc (libjemalloc-dev)" ON)
if(RENDEZVOUS_USE_JEMALLOC AND NOT RENDEZVOUS_SANITIZE)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
  target_link_libraries(rendezvous_cli PRIVATE PkgConfig::JEMALLOC)
  target_compile_definitions(rendezvous_cli PRIVATE RENDEZVOUS_WITH_JEMALLOC=1)
endif()
if(TARGET rendezvous_mujoco)  # run renders figures/mujoco.mp4 (docs/physics.md)
  target_compile_definitions(rendezvous_cli PRIVATE RENDEZVOUS_WITH_MUJOCO=1)
endif()
install(TARGETS rendezvous_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
