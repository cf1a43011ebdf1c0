# Suites for studies/: reference trajectories, trial metrics, Monte Carlo statistics, bounds,
# study files on an arm other than the paper's.
uvms_add_test(studies_trajectory_test SOURCES trajectory_test.cc
  LIBS uvms_reference uvms_test_support)
uvms_add_test(studies_metrics_test SOURCES metrics_test.cc LIBS uvms_analysis)
uvms_add_test(studies_statistics_test SOURCES statistics_test.cc LIBS uvms_analysis)
# Censored time-to-event statistics: Kaplan-Meier, median, paired and log-rank tests (issue 29).
uvms_add_test(studies_survival_test SOURCES survival_test.cc LIBS uvms_analysis)
uvms_add_test(studies_bounds_test SOURCES bounds_test.cc LIBS uvms_scaleout)
uvms_add_test(studies_designed_gains_test SOURCES designed_gains_test.cc LIBS uvms_scaleout)
uvms_add_test(studies_study_test SOURCES study_test.cc LIBS uvms_simulation)
uvms_add_test(studies_checkpoint_test SOURCES checkpoint_test.cc LIBS uvms_scaleout)
uvms_add_test(studies_monte_carlo_test SOURCES monte_carlo_test.cc LIBS uvms_scaleout)
uvms_add_test(studies_thruster_trial_test SOURCES thruster_trial_test.cc
  LIBS uvms_simulation uvms_test_support)
# A whole trial on MuJoCo's rigid tree against ours (benchmarks/mujoco_trial.h; issue 14).
if(UVMS_WITH_MUJOCO)
  include(${UVMS_SOURCE_ROOT}/benchmarks/mujoco_peer.cmake)
  uvms_add_test(studies_mujoco_trial_test SOURCES mujoco_trial_test.cc LIBS uvms_mujoco_trial)
endif()
# Controller parameters resolved and checked once per study entry and tuning point, never per
# trial (issue 28).
uvms_add_test(studies_parameters_once_test SOURCES parameters_once_test.cc LIBS uvms_tuning)
