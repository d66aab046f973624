# A real private Slurm cluster (tools/slurm_cluster: Debian's slurmctld, slurmd and
# munge on loopback ports, every file in a temporary folder) runs array jobs through
# sbatch --wait; the test also checks that stopping it leaves no daemon behind.
add_test(NAME slurm_cluster_array
  COMMAND bash ${HEXSIM_SOURCE_DIR}/test/cluster/slurm_cluster_test.sh ${HEXSIM_SOURCE_DIR})
set_tests_properties(slurm_cluster_array PROPERTIES
  LABELS cluster TIMEOUT 300 PASS_REGULAR_EXPRESSION "slurm_cluster_test: PASS")

# hexsim sweep --slurm on such a cluster against the same 16-run sweep flown locally:
# byte-identical runs.csv and summary.json, failed runs (exit 1) and a killed array task
# (named by hexsim, exit 3; submitting again finishes the sweep with the same bytes).
add_test(NAME sweep_on_slurm
  COMMAND bash ${HEXSIM_SOURCE_DIR}/test/cluster/sweep_on_slurm_test.sh ${HEXSIM_SOURCE_DIR}
          ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(sweep_on_slurm PROPERTIES
  LABELS cluster TIMEOUT 600 PASS_REGULAR_EXPRESSION "sweep_on_slurm_test: PASS")

# hexsim tune --slurm on such a cluster: six trials of the detuned study from two array
# tasks sharing the study's journal, then the validation and the report.
if(HEXSIM_PYTHON)
  add_test(NAME tune_on_slurm
    COMMAND bash ${HEXSIM_SOURCE_DIR}/test/cluster/tune_on_slurm_test.sh ${HEXSIM_SOURCE_DIR}
            ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
  set_tests_properties(tune_on_slurm PROPERTIES
    LABELS "cluster;python" TIMEOUT 600 PASS_REGULAR_EXPRESSION "tune_on_slurm_test: PASS")
endif()
