# cagex study end to end (issue 13) on resources/examples.
add_test(NAME cli_study COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/study_test.sh $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_study PROPERTIES LABELS "cli" TIMEOUT 300)
# The study report's pictures and PDF (renders: needs the X display).
add_test(NAME cli_study_report COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/study_report_test.sh $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_study_report PROPERTIES LABELS "cli;render" TIMEOUT 300)
# The Slurm path: a single-node Slurm started by the test runs the manifest's
# slurm.sbatch; skips where Slurm cannot start (not root, no slurm-wlm).
add_test(NAME cli_study_slurm COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/study_slurm_test.sh $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_study_slurm PROPERTIES LABELS "cli;slurm" TIMEOUT 420)
