# studies/: the top layer, one library per sub-folder, data flowing one way:
#
#   reference   (plant)                       trajectories: the desired xi_d(t) and its rates
#   analysis    (plant)                       metrics, spectrum, statistics of a trace
#   simulation  (reference, analysis,         study files, the sampled-data trial loop,
#                controllers, integrators)    trace CSV, the disturbance bounds
#   scaleout    (simulation; MPI)             parallel map, Monte Carlo, result tables, campaigns
#   tuning      (scaleout; NLopt)             search space, optimizer, tune files, tuner
#   cli         (tuning, scaleout)            the `uvmsbench` commands; main.cc on top
#
# Every list is explicit: a renamed file fails the configure instead of dropping out silently.
add_subdirectory(reference)
add_subdirectory(analysis)
add_subdirectory(simulation)
add_subdirectory(scaleout)
add_subdirectory(tuning)
add_subdirectory(cli)
