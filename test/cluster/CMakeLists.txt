# A real private Slurm cluster (tools/slurm_cluster: Debian's slurmctld, slurmd and
# munge on loopback ports, every file in a temporary folder) runs array jobs through
# sbatch --wait; the test also checks that stopping it leaves no daemon behind.
add_test(NAME slurm_cluster_array
  COMMAND bash ${HEXSIM_SOURCE_DIR}/test/cluster/slurm_cluster_test.sh ${HEXSIM_SOURCE_DIR})
set_tests_properties(slurm_cluster_array PROPERTIES
  LABELS cluster TIMEOUT 300 PASS_REGULAR_EXPRESSION "slurm_cluster_test: PASS")
