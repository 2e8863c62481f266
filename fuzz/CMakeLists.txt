# libFuzzer harnesses (docs/fuzzing.md). Configured only with
# -DRENDEZVOUS_BUILD_FUZZERS=ON and clang, in a build folder of its own, where the
# top-level CMakeLists.txt compiles everything with -fsanitize=fuzzer-no-link,address,undefined.
#
# The harnesses link only the parsing and validation code they exercise (and what it
# needs), compiled here from the sources: never the engine's lane kernels.
cmake_minimum_required(VERSION 3.22)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(src ${PROJECT_SOURCE_DIR}/src)
# What a scenario's parse, validation and resolution call: the models, graphs, laws
# and the setup's checks (src/sim/simulation_setup.cpp), no simulator or engine.
file(GLOB RENDEZVOUS_FUZZ_CORE_SOURCES CONFIGURE_DEPENDS
     ${src}/model/*.cpp ${src}/graph/*.cpp ${src}/sensing/*.cpp ${src}/control/*.cpp
     ${src}/vehicle/*.cpp ${src}/safety/*.cpp)
# Each model's scenario entry (src/io/model_scenario.hpp).
file(GLOB RENDEZVOUS_FUZZ_MODEL_SCENARIOS CONFIGURE_DEPENDS ${src}/io/models/*.cpp)
add_library(rendezvous_fuzz_scenario STATIC ${RENDEZVOUS_FUZZ_CORE_SOURCES}
  ${src}/sim/simulation_setup.cpp ${src}/sim/realism.cpp ${src}/sim/integrators.cpp
  ${src}/sim/contact_model.cpp ${src}/sim/safety_settings.cpp
  ${src}/io/scenario.cpp ${src}/io/scenario_reader.cpp ${src}/io/model_scenarios.cpp ${src}/io/yaml_text.cpp
  ${src}/io/resolved_text.cpp
  ${RENDEZVOUS_FUZZ_MODEL_SCENARIOS} ${src}/io/did_you_mean.cpp ${src}/io/printable.cpp
  ${src}/sweep/sweep_files.cpp)
target_include_directories(rendezvous_fuzz_scenario PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(rendezvous_fuzz_scenario PUBLIC cxx_std_20)
target_link_libraries(rendezvous_fuzz_scenario PUBLIC Eigen3::Eigen yaml-cpp)

# The deployment's parsers and boundary checks, and the generated message types.
set(dsrc ${PROJECT_SOURCE_DIR}/deploy/src)
add_library(rendezvous_fuzz_deploy STATIC
  ${dsrc}/config.cpp ${dsrc}/sample_guard.cpp ${dsrc}/agent_core.cpp ${dsrc}/bearing_service_core.cpp
  ${dsrc}/fleet_plant.cpp ${dsrc}/wire.cpp ${dsrc}/dds.cpp ${dsrc}/ros2_geometry.cpp ${dsrc}/security.cpp ${dsrc}/laser_scan_msg.cpp
  ${src}/sim/plant.cpp)  # the Plant interface the fleet simulator's plant holds
target_include_directories(rendezvous_fuzz_deploy PUBLIC ${PROJECT_SOURCE_DIR}/deploy/include)
target_link_libraries(rendezvous_fuzz_deploy PUBLIC rendezvous_fuzz_scenario rendezvous_deploy_types)

add_custom_target(fuzzers)
set(RENDEZVOUS_FUZZ_SECONDS 15 CACHE STRING "Seconds each harness runs in the test suite")

# rendezvous_add_fuzzer(NAME LIBRARY SEED_DIRS...): fuzz/NAME.cpp -> fuzz_NAME, and a
# test fuzz.NAME that runs it RENDEZVOUS_FUZZ_SECONDS from the seeds (a fresh
# corpus folder each time: the seeds are read, never written).
function(rendezvous_add_fuzzer name library)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${library})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE RENDEZVOUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fuzzers fuzz_${name})
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  list(JOIN ARGN "|" seeds)  # one argument through ctest; run_fuzzer.cmake splits it
  add_test(NAME fuzz.${name}
           COMMAND ${CMAKE_COMMAND} -E env UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
                   ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_${name}> -DCORPUS=${corpus}
                   -DSECONDS=${RENDEZVOUS_FUZZ_SECONDS} "-DSEEDS=${seeds}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  # One line per harness in harnesses.txt (scripts/fuzz_long.py): name, executable, seeds.
  set_property(GLOBAL APPEND PROPERTY RENDEZVOUS_FUZZ_MANIFEST "${name}\t$<TARGET_FILE:fuzz_${name}>\t${seeds}")
endfunction()

# corpus/regressions/<harness>: the inputs of past findings (docs/fuzzing.md), run first.
set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/corpus/regressions)
rendezvous_add_fuzzer(scenario rendezvous_fuzz_scenario ${PROJECT_SOURCE_DIR}/scenarios ${regressions}/scenario)
rendezvous_add_fuzzer(set_override rendezvous_fuzz_scenario ${CMAKE_CURRENT_SOURCE_DIR}/corpus/set_override)
rendezvous_add_fuzzer(sweep_journal rendezvous_fuzz_scenario ${CMAKE_CURRENT_SOURCE_DIR}/corpus/sweep_journal)
rendezvous_add_fuzzer(fleet_config rendezvous_fuzz_deploy ${PROJECT_SOURCE_DIR}/deploy/config ${regressions}/fleet_config)
# The DDS seeds are encoded samples, written at build time by fuzz_dds_seeds.
add_executable(fuzz_dds_seeds ${CMAKE_CURRENT_SOURCE_DIR}/dds_seeds.cpp)
target_link_libraries(fuzz_dds_seeds PRIVATE rendezvous_fuzz_deploy)
target_include_directories(fuzz_dds_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/deploy)  # tb3_0_bearings.hpp
set(RENDEZVOUS_DDS_SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds/dds_messages)
add_custom_command(OUTPUT ${RENDEZVOUS_DDS_SEEDS}/pose_stamped
                   COMMAND fuzz_dds_seeds ${RENDEZVOUS_DDS_SEEDS} DEPENDS fuzz_dds_seeds
                   COMMENT "fuzz: encoded DDS samples as seeds")
add_custom_target(fuzz_dds_seed_corpus DEPENDS ${RENDEZVOUS_DDS_SEEDS}/pose_stamped)
rendezvous_add_fuzzer(dds_messages rendezvous_fuzz_deploy ${RENDEZVOUS_DDS_SEEDS} ${regressions}/dds_messages)
add_dependencies(fuzzers fuzz_dds_seed_corpus)

# The harnesses and their seed folders, for the long runs (scripts/fuzz_long.py,
# docs/fuzzing.md): one tab-separated line each, seeds joined by "|".
get_property(_manifest GLOBAL PROPERTY RENDEZVOUS_FUZZ_MANIFEST)
list(JOIN _manifest "\n" _manifest)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/harnesses.txt CONTENT "${_manifest}\n")

enable_testing()
