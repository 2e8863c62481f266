# A sweep through a real single-node Slurm cluster started by the test (munge,
# slurmctld, slurmd from Debian; docs/sweep.md). Label: slurm. Exit 77 = skipped
# (this machine cannot start slurmd; the test prints why).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME slurm.sweep_through_single_node_cluster
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.py
                 --exe $<TARGET_FILE:rendezvous_cli> --source ${PROJECT_SOURCE_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(slurm.sweep_through_single_node_cluster PROPERTIES
                     LABELS slurm TIMEOUT 180 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
