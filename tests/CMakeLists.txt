find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file: tests/<area>/<name>_test.cpp -> <area>_<name>_test.
file(GLOB RENDEZVOUS_TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/model/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/graph/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sensing/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/control/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/vehicle/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/safety/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sim/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/io/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/fast/*_test.cpp)
if(TARGET rendezvous_mujoco)
  file(GLOB RENDEZVOUS_MUJOCO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/*_test.cpp)
  list(APPEND RENDEZVOUS_TEST_SOURCES ${RENDEZVOUS_MUJOCO_TEST_SOURCES})
endif()
foreach(src ${RENDEZVOUS_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(area ${dir} NAME)
  set(target ${area}_${name})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE rendezvous::rendezvous GTest::gtest_main)
  if(TARGET rendezvous_io)
    target_link_libraries(${target} PRIVATE rendezvous::io)
  endif()
  if(area STREQUAL "mujoco")
    target_link_libraries(${target} PRIVATE rendezvous::mujoco)
  endif()
  if(area STREQUAL "sweep")
    target_link_libraries(${target} PRIVATE rendezvous::sweep)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    RENDEZVOUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RENDEZVOUS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area})
endforeach()

# The threaded parts under ThreadSanitizer (scripts/sanitize.sh, docs/sanitizers.md): in a
# RENDEZVOUS_SANITIZE=thread build, each executable whose cases run the engines' or the
# sweep's worker threads is also one test of its own, label threads (one process for all
# its cases: TSan's start-up is paid once), built by the target threaded_tests.
if(RENDEZVOUS_SANITIZE STREQUAL "thread")
  foreach(target fast_fast_engine_test fast_fast_simulator_test sim_engine_test sweep_sweep_test
                 sim_team_lyapunov_test sim_reference_recorder_test io_run_output_test)
    add_test(NAME threads.${target} COMMAND ${target})
    set_tests_properties(threads.${target} PROPERTIES LABELS threads TIMEOUT 900)
    add_dependencies(threaded_tests ${target})
  endforeach()
  # tests/sanitizers/tsan.supp against the Fast DDS pattern it must hide
  # (tests/sanitizers/shm_mutex_race.cpp): the program reproduces the report without
  # the file, and the file hides it. Each test sets TSAN_OPTIONS itself, so neither
  # writes into scripts/sanitize.sh's report folder.
  find_package(Threads REQUIRED)
  add_executable(tsan_shm_mutex_race sanitizers/shm_mutex_race.cpp)
  target_link_libraries(tsan_shm_mutex_race PRIVATE Threads::Threads)
  add_dependencies(threaded_tests tsan_shm_mutex_race)
  add_test(NAME threads.tsan_shm_mutex_race_is_reported COMMAND tsan_shm_mutex_race)
  set_tests_properties(threads.tsan_shm_mutex_race_is_reported PROPERTIES LABELS threads
    ENVIRONMENT "TSAN_OPTIONS=exitcode=66"
    PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race.*pthread_mutex_timedlock.*mmap")
  add_test(NAME threads.tsan_supp_hides_the_shm_mutex_race COMMAND tsan_shm_mutex_race)
  set_tests_properties(threads.tsan_supp_hides_the_shm_mutex_race PROPERTIES LABELS threads
    ENVIRONMENT "TSAN_OPTIONS=exitcode=66:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/tsan.supp"
    FAIL_REGULAR_EXPRESSION "ThreadSanitizer")
endif()

add_subdirectory(packaging)
if(TARGET rendezvous_cli)
  add_subdirectory(apps)
  add_subdirectory(slurm)
endif()
add_subdirectory(plots)
add_subdirectory(python)

# The lane kernel's x86-64-v3 and AVX-512 objects may define nothing shared but their
# entry points: a shared inline function compiled there could be the copy the linker
# keeps for baseline callers (src/fast/lane_kernel.hpp). Only the objects this compiler
# builds for their instruction set are checked (the others compile to nothing:
# CMakeLists.txt, RENDEZVOUS_CXX_HAS_AVX2_FMA and RENDEZVOUS_CXX_HAS_AVX512F).
find_program(RENDEZVOUS_NM nm)
set(_isa_units)
if(RENDEZVOUS_CXX_HAS_AVX2_FMA)
  list(APPEND _isa_units lane_kernel_v3 fast_kernels_v3 velocity_path_kernel_v3)
  if(RENDEZVOUS_CXX_HAS_AVX512F)
    list(APPEND _isa_units lane_kernel_avx512 fast_kernels_avx512 velocity_path_kernel_avx512)
  endif()
endif()
if(RENDEZVOUS_NM AND _isa_units)
  list(JOIN _isa_units "," _isa_unit_list)
  add_test(NAME fast.lane_kernel_isa_objects_define_only_their_entry_points
           COMMAND ${CMAKE_COMMAND} -DNM=${RENDEZVOUS_NM} "-DOBJECTS=$<TARGET_OBJECTS:rendezvous>"
                   -DUNITS=${_isa_unit_list}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/fast/check_isa_symbols.cmake)
  set_tests_properties(fast.lane_kernel_isa_objects_define_only_their_entry_points PROPERTIES LABELS fast)
endif()

# RENDEZVOUS_MAX_ISA (src/fast/lane_kernel.hpp) is read once per process: one process
# per value, each running the test that checks it.
foreach(cap baseline x86-64-v3 avx512 bogus)
  add_test(NAME fast.isa_cap_${cap}
           COMMAND fast_lane_kernel_test --gtest_filter=LaneKernel.EnvironmentCapsTheInstructionSet)
  set_tests_properties(fast.isa_cap_${cap} PROPERTIES LABELS fast ENVIRONMENT "RENDEZVOUS_MAX_ISA=${cap}"
                       FAIL_REGULAR_EXPRESSION "SKIPPED")
endforeach()

# The collision study's one command (scripts/collision_study.py, docs/safety.md), with
# two seeds per configuration.
if(TARGET rendezvous_cli)
  add_test(NAME safety.collision_study_script
           COMMAND ${RENDEZVOUS_PLOT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/safety/collision_study_test.py
                   --cli $<TARGET_FILE:rendezvous_cli> --out ${CMAKE_CURRENT_BINARY_DIR}/collision_study)
  set_tests_properties(safety.collision_study_script PROPERTIES LABELS safety TIMEOUT 300)
endif()

# The command's allocator (apps/CMakeLists.txt): jemalloc, configured by the binary's
# malloc_conf for transparent huge pages; its statistics name the options in effect.
if(TARGET rendezvous_cli AND RENDEZVOUS_USE_JEMALLOC AND NOT RENDEZVOUS_SANITIZE)
  add_test(NAME apps.allocator_uses_huge_pages COMMAND $<TARGET_FILE:rendezvous_cli> --help)
  set_tests_properties(apps.allocator_uses_huge_pages PROPERTIES LABELS apps
    ENVIRONMENT "MALLOC_CONF=stats_print:true" PASS_REGULAR_EXPRESSION "opt\\.thp: \"always\"")
endif()

# The physics comparison's one command (scripts/physics_comparison.py, docs/physics.md),
# shortened to 3 s of Experiment 1 and two sweep entries: both plants run and the
# tables come out with a row per run.
if(TARGET rendezvous_cli AND TARGET rendezvous_mujoco)
  add_test(NAME mujoco.physics_comparison_script
           COMMAND ${RENDEZVOUS_PLOT_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/physics_comparison.py
                   --cli $<TARGET_FILE:rendezvous_cli> --out ${CMAKE_CURRENT_BINARY_DIR}/physics_quick
                   --seeds 1 --sweep-seeds 1 --duration 3 --experiments 1 --only-sweep none,gain_r_1.1)
  set_tests_properties(mujoco.physics_comparison_script PROPERTIES LABELS mujoco TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\\| 1 \\| 1 \\| MuJoCo \\|.*\\| right wheel gain 1.1 \\| MuJoCo \\| 1 \\|")
endif()

# The C++ sources follow .clang-format (docs/contributing.md): scripts/format.sh --check
# names every tracked file whose formatting differs and exits 1.
find_program(RENDEZVOUS_GIT git)
if(RENDEZVOUS_GIT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME style.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check)
  set_tests_properties(style.clang_format PROPERTIES LABELS style)
endif()
