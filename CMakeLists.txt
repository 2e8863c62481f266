cmake_minimum_required(VERSION 3.22)
project(rendezvous VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Bearing-only adaptive rendezvous of networked Euler-Lagrange robots")

option(RENDEZVOUS_BUILD_TESTS "Build the unit and integration tests" ON)
option(RENDEZVOUS_BUILD_APPS "Build the rendezvous command-line tools" ON)
option(RENDEZVOUS_BUILD_BENCHMARKS "Build the Google Benchmark suite" OFF)
# libFuzzer harnesses of the input parsers (fuzz/, docs/fuzzing.md). Clang only, in a
# build folder of their own: every target of that folder is compiled with coverage
# instrumentation, ASan and UBSan.
option(RENDEZVOUS_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; docs/fuzzing.md)" OFF)
if(RENDEZVOUS_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RENDEZVOUS_BUILD_FUZZERS needs clang (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}: "
                        "configure a separate build folder with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  enable_testing()
endif()
# ASan + UBSan or TSan for every target (docs/sanitizers.md, scripts/sanitize.sh).
include(cmake/sanitizers.cmake)
# The executables of the tests labelled threads (the engines' and the sweep's worker
# threads, the fleet's processes): what scripts/sanitize.sh builds and runs under TSan.
add_custom_target(threaded_tests)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# The MuJoCo plant (docs/physics.md): on when Debian's libmujoco-dev is installed
# (scripts/setup.sh installs it); its config needs libqhull-dev's headers. Its
# library (src/mujoco) is added after the core; the package config finds it again.
find_package(mujoco QUIET)
option(RENDEZVOUS_WITH_MUJOCO "Build the MuJoCo plant (libmujoco-dev)" ${mujoco_FOUND})
if(RENDEZVOUS_WITH_MUJOCO)
  find_package(mujoco REQUIRED)
  set(RENDEZVOUS_CONFIG_MUJOCO "find_dependency(mujoco)")
endif()

# ---------------------------------------------------------------------------
# The core library: models, graph, sensing, control (Sections II to IV).
# One concept per header; sources mirror include/.
# ---------------------------------------------------------------------------
file(GLOB RENDEZVOUS_CORE_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/model/*.cpp
     ${PROJECT_SOURCE_DIR}/src/graph/*.cpp
     ${PROJECT_SOURCE_DIR}/src/sensing/*.cpp
     ${PROJECT_SOURCE_DIR}/src/control/*.cpp
     ${PROJECT_SOURCE_DIR}/src/vehicle/*.cpp
     ${PROJECT_SOURCE_DIR}/src/safety/*.cpp
     ${PROJECT_SOURCE_DIR}/src/sim/*.cpp
     ${PROJECT_SOURCE_DIR}/src/fast/*.cpp)
add_library(rendezvous ${RENDEZVOUS_CORE_SOURCES})
add_library(rendezvous::rendezvous ALIAS rendezvous)
target_compile_features(rendezvous PUBLIC cxx_std_20)
target_include_directories(rendezvous PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rendezvous PUBLIC Eigen3::Eigen)
target_compile_options(rendezvous PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(rendezvous PROPERTIES POSITION_INDEPENDENT_CODE ON)
rendezvous_sanitize_consumers(rendezvous)
# The engine's kernels give the same bits on every instruction set: no FMA
# contraction anywhere in src/fast (the kernels' FMAs are explicit, src/fast/mul_add.hpp),
# and sqrt without errno so that it vectorises. The lane kernel is built three times
# and picked at run time (src/fast/lane_kernel.hpp), the general kernels too
# (fast_kernels_base.cpp, fast_kernels_v3.cpp, fast_kernels_avx512.cpp). The x86-64-v3 and AVX-512 builds exist
# only for an x86-64 target whose compiler takes their flags (RENDEZVOUS_FAST_V3, and
# RENDEZVOUS_FAST_AVX512 only with it); elsewhere their sources compile to nothing and the engine
# runs the baseline build (src/fast/isa.hpp).
include(CheckCXXCompilerFlag)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  check_cxx_compiler_flag("-mavx2 -mfma" RENDEZVOUS_CXX_HAS_AVX2_FMA)
  check_cxx_compiler_flag("-mavx512f -mfma" RENDEZVOUS_CXX_HAS_AVX512F)
endif()
file(GLOB RENDEZVOUS_FAST_SOURCES ${PROJECT_SOURCE_DIR}/src/fast/*.cpp)
set_source_files_properties(${RENDEZVOUS_FAST_SOURCES}
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")
# TeamLyapunov (V of (7) of a recorded run, the reference's bits): the same flags, so
# that its loop over the edges vectorises its square roots.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/sim/team_lyapunov.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")
if(RENDEZVOUS_CXX_HAS_AVX2_FMA)
  set_property(SOURCE ${RENDEZVOUS_FAST_SOURCES} APPEND PROPERTY COMPILE_DEFINITIONS RENDEZVOUS_FAST_V3=1)
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/fast/lane_kernel_v3.cpp
                      ${PROJECT_SOURCE_DIR}/src/fast/fast_kernels_v3.cpp
                      ${PROJECT_SOURCE_DIR}/src/fast/velocity_path_kernel_v3.cpp
    APPEND PROPERTY COMPILE_OPTIONS "-mavx2;-mfma")
endif()
if(RENDEZVOUS_CXX_HAS_AVX2_FMA AND RENDEZVOUS_CXX_HAS_AVX512F)
  set_property(SOURCE ${RENDEZVOUS_FAST_SOURCES} APPEND PROPERTY COMPILE_DEFINITIONS RENDEZVOUS_FAST_AVX512=1)
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/fast/lane_kernel_avx512.cpp
                      ${PROJECT_SOURCE_DIR}/src/fast/fast_kernels_avx512.cpp
                      ${PROJECT_SOURCE_DIR}/src/fast/velocity_path_kernel_avx512.cpp
    APPEND PROPERTY COMPILE_OPTIONS "-mavx512f;-mfma")
endif()
# Under AddressSanitizer the kernels' objects (the lane kernel's and the general
# kernels' builds for each instruction set) check memory through the runtime's calls
# (__asan_load8, ...) instead of inline checks: every access is still checked, but the
# inline test-and-branch per access made GCC's register allocation and dataflow passes
# over the kernels' long inlined bodies the slowest compiles of the sanitizer build, and
# that build is most of CI's time (lane_kernel_base.cpp 547.6 s of CPU with inline
# checks, 246.8 s with calls; fast_kernels_v3.cpp 68.2 s against 39.5 s). The calls make
# the kernel-bound tests 3-4x slower to run (the ASan fast tests: 220.7 s of CPU against
# 144.2 s with lane_kernel_base.cpp alone so built), less than the compile time saved
# (docs/sanitizers.md).
if(RENDEZVOUS_SANITIZE MATCHES "address")
  file(GLOB RENDEZVOUS_KERNEL_ISA_SOURCES ${PROJECT_SOURCE_DIR}/src/fast/lane_kernel_*.cpp
       ${PROJECT_SOURCE_DIR}/src/fast/fast_kernels_*.cpp)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set_property(SOURCE ${RENDEZVOUS_KERNEL_ISA_SOURCES} APPEND PROPERTY
                 COMPILE_OPTIONS "--param=asan-instrumentation-with-call-threshold=0")
  elseif(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set_property(SOURCE ${RENDEZVOUS_KERNEL_ISA_SOURCES} APPEND PROPERTY
                 COMPILE_OPTIONS "SHELL:-mllvm -asan-instrumentation-with-call-threshold=0")
  endif()
endif()

install(TARGETS rendezvous EXPORT rendezvousTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/rendezvous DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rendezvousTargets NAMESPACE rendezvous::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rendezvous)
configure_package_config_file(cmake/rendezvousConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rendezvousConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rendezvous)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rendezvousConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rendezvousConfig.cmake
              ${PROJECT_BINARY_DIR}/rendezvousConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rendezvous)

if(RENDEZVOUS_WITH_MUJOCO)
  add_subdirectory(src/mujoco)
endif()
add_subdirectory(src/io)
add_subdirectory(src/sweep)

add_subdirectory(python)

# Declared before apps/: the CLI's `run --mcap` uses the deployment's message types.
option(RENDEZVOUS_BUILD_DEPLOY "Build the DDS deployment" ON)

if(RENDEZVOUS_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(RENDEZVOUS_BUILD_DEPLOY)
  add_subdirectory(deploy)
endif()

if(RENDEZVOUS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(RENDEZVOUS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(RENDEZVOUS_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
