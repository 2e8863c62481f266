# Tests of the DDS deployment (deploy/). Label: deploy.
find_package(GTest REQUIRED)
include(GoogleTest)
# The fleet tests read the run folders with numpy and pandas: Debian's interpreter
# (python3-numpy, python3-pandas), not whatever python3 comes first on PATH.
set(RENDEZVOUS_FLEET_TEST_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "Python interpreter with numpy and pandas for the fleet tests")

# The DDS domains of the tests: deploy_dds_faults_test takes RENDEZVOUS_TEST_DOMAIN_BASE
# and the next two, the fleet and secure-fleet cases one each from the base + 3 on, and
# the soak the one after them (25 in all, with the MuJoCo fleet case). Each test holds a
# machine-wide lock on its domain (fleet_test.py domain_lock, DomainLock in
# dds_faults_test.cpp): two build folders' suites on one base wait for each other instead
# of reading each other's fleets. A build folder whose tests should run beside another's
# takes another base (scripts/sanitize.sh).
set(RENDEZVOUS_TEST_DOMAIN_BASE 111 CACHE STRING "First of the 25 DDS domains the deploy tests use")

# Fast DDS's shared-memory transport leaves its files in /dev/shm (fastrtps_port<N>,
# fastrtps_<id> and their lock files) when a process is killed or crashes; on a
# long-lived machine enough of them block discovery in a domain (docs/sanitizers.md).
# Before the first deploy test, `fastdds shm clean` (Debian fastdds-tools) removes the
# ones no living process holds (their lock files are not locked); it leaves the files of
# running participants alone. Every deploy test requires this fixture.
find_program(RENDEZVOUS_FASTDDS_TOOL fastdds)
set(_dds_fixture)
if(RENDEZVOUS_FASTDDS_TOOL)
  add_test(NAME deploy.shm_clean COMMAND ${RENDEZVOUS_FASTDDS_TOOL} shm clean)
  set_tests_properties(deploy.shm_clean PROPERTIES LABELS deploy FIXTURES_SETUP dds_shm
                       PASS_REGULAR_EXPRESSION "zombie segments cleaned")
  set(_dds_fixture FIXTURES_REQUIRED dds_shm)
else()
  message(WARNING "fastdds (Debian fastdds-tools) not found: stale Fast DDS shared-memory files are not cleaned before the deploy tests")
endif()

foreach(name cdr_encoding config cores dds_faults ros2_schemas security sample_guard)
  add_executable(deploy_${name}_test ${name}_test.cpp)
  target_link_libraries(deploy_${name}_test PRIVATE rendezvous::deploy GTest::gtest_main)
  target_compile_definitions(deploy_${name}_test PRIVATE RENDEZVOUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(deploy_${name}_test TEST_PREFIX "deploy." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS deploy TIMEOUT 120 ${_dds_fixture})
endforeach()
target_compile_definitions(deploy_dds_faults_test PRIVATE RENDEZVOUS_TEST_DOMAIN_BASE=${RENDEZVOUS_TEST_DOMAIN_BASE})
# Under TSan (tests/CMakeLists.txt): the agent and bearing service on threads of one
# process, and the fleet's processes through `fleet up` (deploy.fleet.experiment2, the
# live view's server thread in deploy.fleet.live_view; labelled threads below).
if(RENDEZVOUS_SANITIZE STREQUAL "thread")
  add_test(NAME threads.deploy_dds_faults_test COMMAND deploy_dds_faults_test)
  set_tests_properties(threads.deploy_dds_faults_test PROPERTIES LABELS threads TIMEOUT 900 ${_dds_fixture})
  add_dependencies(threaded_tests deploy_dds_faults_test rendezvous_fleet rendezvous_cli)
endif()

# One participant of the all-pairs discovery test (fleet_test.py discovery_*).
add_executable(deploy_discovery_probe discovery_probe.cpp)
target_link_libraries(deploy_discovery_probe PRIVATE rendezvous::deploy CLI11::CLI11)

# A ROS 2 peer on a second DDS vendor, Eclipse Cyclone DDS (Debian cyclonedds-dev),
# with types written from the ROS 2 .msg definitions (interop/ros2_wire.idl,
# compiled by Cyclone's idlc): fleet_test.py's interop_* cases.
enable_language(C)
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET deploy_ros2_wire_cyclone FILES interop/ros2_wire.idl DEFAULT_EXTENSIBILITY final)
add_executable(deploy_cyclone_peer interop/cyclone_peer.c)
target_link_libraries(deploy_cyclone_peer PRIVATE deploy_ros2_wire_cyclone CycloneDDS::ddsc m)

# MCAP recordings are read back with Foxglove's readers (tests/node: npm ci there,
# as scripts/setup.sh does) under node.
find_program(RENDEZVOUS_NODE node)
set(_mcap_cases mcap_record live_view)
# The LiDAR and safety-filter cases read their scans and statuses from a recording.
set(_scan_cases lidar_scan safety_filter)
if(NOT RENDEZVOUS_NODE)
  message(WARNING "node not found: the MCAP recording tests are not registered (Debian: nodejs)")
  set(_mcap_cases)
  set(_scan_cases)
endif()

if(RENDEZVOUS_NODE)
  add_test(NAME deploy.run_mcap
           COMMAND ${RENDEZVOUS_FLEET_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_mcap_test.py
                   --rendezvous $<TARGET_FILE:rendezvous_cli> --node "${RENDEZVOUS_NODE}"
                   --source ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/run_mcap)
  set_tests_properties(deploy.run_mcap PROPERTIES LABELS deploy TIMEOUT 120 ${_dds_fixture})
  add_test(NAME deploy.run_live_view
           COMMAND ${RENDEZVOUS_FLEET_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_mcap_test.py --live
                   --rendezvous $<TARGET_FILE:rendezvous_cli> --node "${RENDEZVOUS_NODE}"
                   --source ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/run_live_view)
  set_tests_properties(deploy.run_live_view PROPERTIES LABELS deploy TIMEOUT 300 ${_dds_fixture})
endif()

# Fleet integration tests: real processes, one ROS_DOMAIN_ID each, shared memory
# transport (netem case: UDP inside test-made network namespaces, with tc netem or,
# on kernels without it, iptables loss and rendezvous-netdelay).
# simulator.plant: mujoco (docs/physics.md), when the MuJoCo plant is built
set(_mujoco_cases)
if(TARGET rendezvous_mujoco)
  set(_mujoco_cases mujoco_plant)
endif()
math(EXPR domain "${RENDEZVOUS_TEST_DOMAIN_BASE} + 2")  # incremented before each use
foreach(case experiment2 sigkill_restart impairment bad_input netem discovery_udp_loopback discovery_udp
        launcher_sigkill interop_cyclone interop_cyclone_stamped interop_cyclone_plays_robots
        interop_cyclone_netns ${_mcap_cases} ${_scan_cases} ${_mujoco_cases})
  math(EXPR domain "${domain} + 1")
  add_test(NAME deploy.fleet.${case}
           COMMAND ${RENDEZVOUS_FLEET_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_test.py ${case}
                   --exe $<TARGET_FILE:rendezvous_fleet> --netdelay $<TARGET_FILE:rendezvous_netdelay>
                   --probe $<TARGET_FILE:deploy_discovery_probe> --rendezvous $<TARGET_FILE:rendezvous_cli>
                   --cyclone-peer $<TARGET_FILE:deploy_cyclone_peer> --node "${RENDEZVOUS_NODE}"
                   --source ${PROJECT_SOURCE_DIR}
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/fleet_${case} --domain ${domain})
  set_tests_properties(deploy.fleet.${case} PROPERTIES LABELS deploy TIMEOUT 150 SKIP_RETURN_CODE 77
                       ${_dds_fixture})
endforeach()
set_tests_properties(deploy.fleet.experiment2 PROPERTIES LABELS "deploy;threads")
if(TEST deploy.fleet.live_view)
  set_tests_properties(deploy.fleet.live_view PROPERTIES LABELS "deploy;threads")
endif()

# The secure fleet (DDS Security through an SROS2-style keystore): secure_fleet_test.py.
foreach(case rendezvous outsiders permissions capture)
  math(EXPR domain "${domain} + 1")
  add_test(NAME deploy.secure.${case}
           COMMAND ${RENDEZVOUS_FLEET_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/secure_fleet_test.py ${case}
                   --exe $<TARGET_FILE:rendezvous_fleet> --cyclone-peer $<TARGET_FILE:deploy_cyclone_peer>
                   --source ${PROJECT_SOURCE_DIR}
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/secure_${case} --domain ${domain})
  set_tests_properties(deploy.secure.${case} PROPERTIES LABELS deploy TIMEOUT 180 SKIP_RETURN_CODE 77
                       ${_dds_fixture})
endforeach()

math(EXPR domain "${domain} + 1")
# Under AddressSanitizer the RSS of every process grows by design (its quarantine holds
# freed memory, 256 MB by default): there the memory check is LeakSanitizer's, at each
# process's exit (docs/sanitizers.md), and the soak judges everything else.
set(_soak_memory)
# And there the soak runs alone: beside it (its 13 netns processes, veths and netfilter
# queues, all under ASan), deploy.fleet.experiment2's agents received no bearing in 40 s,
# in each of three runs on 2026-12-25 (ctest -j2 had ordered the soak first from its cost
# data), while either test alone, the pair in the Release build, and experiment2 beside
# four busy loops passed. Why is not known (docs/sanitizers.md).
set(_soak_serial)
if(RENDEZVOUS_SANITIZE MATCHES "address")
  set(_soak_memory --no-rss-check "AddressSanitizer build: quarantine")
  set(_soak_serial RUN_SERIAL TRUE)
endif()
# A two-minute soak (tests/deploy/soak.py; the 30-minute run is documented in
# docs/deployment.md, "A soak"): agents killed and restarted at random under 20 % loss
# and 50 ms delay in network namespaces; fds, memory, leftovers and logs checked.
add_test(NAME deploy.soak.short
         COMMAND ${RENDEZVOUS_FLEET_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/soak.py --minutes 2 --seed 1
                 --exe $<TARGET_FILE:rendezvous_fleet> --netdelay $<TARGET_FILE:rendezvous_netdelay>
                 --source ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/soak_short --domain ${domain}
                 ${_soak_memory})
set_tests_properties(deploy.soak.short PROPERTIES LABELS deploy TIMEOUT 300 SKIP_RETURN_CODE 77
                     ${_dds_fixture} ${_soak_serial})
