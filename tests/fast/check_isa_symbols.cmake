# ctest -R lane_kernel_isa_objects: the external symbols that the x86-64-v3 and AVX-512
# objects of the lane kernel, of the general kernels and of the velocity path define
# must be their entry points alone (the lane kernel's: lane_step and lane_sync). A shared inline
# function compiled there could be the copy the linker keeps for baseline callers.
# Data that holds no code, the same whatever the ISA, is allowed (below).
# Arguments: NM, OBJECTS (list), UNITS (comma-separated: the units built for their
# instruction set, from lane_kernel_v3, lane_kernel_avx512, fast_kernels_v3,
# fast_kernels_avx512, velocity_path_kernel_v3 and velocity_path_kernel_avx512).
string(REPLACE "," ";" units "${UNITS}")
foreach(unit IN LISTS units)
  if(unit STREQUAL "lane_kernel_v3")
    set(isa lane_isa_v3)
    set(entries "lane_step|lane_sync")
  elseif(unit STREQUAL "lane_kernel_avx512")
    set(isa lane_isa_avx512)
    set(entries "lane_step|lane_sync")
  elseif(unit STREQUAL "velocity_path_kernel_v3" OR unit STREQUAL "velocity_path_kernel_avx512")
    string(REPLACE "velocity_path_kernel_" "velocity_isa_" isa "${unit}")
    set(entries "velocity_kinematics|velocity_command|velocity_apply_exact|velocity_plant_step")
  else()
    string(REPLACE "fast_kernels_" "kernel_isa_" isa "${unit}")
    set(entries "compute_edges|node_pass")
  endif()
  set(found FALSE)
  foreach(obj IN LISTS OBJECTS)
    if(NOT obj MATCHES "${unit}\\.cpp")
      continue()
    endif()
    set(found TRUE)
    execute_process(COMMAND ${NM} -C --defined-only --extern-only ${obj}
                    OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "nm failed on ${obj}")
    endif()
    string(REPLACE "\n" ";" lines "${syms}")
    set(entry FALSE)
    foreach(line IN LISTS lines)
      if(line STREQUAL "")
        continue()
      endif()
      if(line MATCHES "rendezvous::fast::${isa}::(${entries})\\(")
        set(entry TRUE)
      elseif(line MATCHES " V DW\\.ref\\.__gxx_personality_v0$")
        # The unwinder's pointer to the C++ personality routine: one data word, the same
        # in every position-independent object with exception-handling code (the
        # sanitizer builds' instrumented kernels have some), no instructions of any ISA.
      else()
        message(FATAL_ERROR "the ${unit} object also defines: ${line}")
      endif()
    endforeach()
    if(NOT entry)
      message(FATAL_ERROR "the ${unit} object does not define ${isa}::${entries}")
    endif()
    message(STATUS "${obj}: only ${isa}::${entries}")
  endforeach()
  if(NOT found)
    message(FATAL_ERROR "no ${unit} object among the library's objects")
  endif()
endforeach()
