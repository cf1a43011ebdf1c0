# uvms_tuning: gain tuning of a controller on a study with NLopt.
add_library(uvms_tuning tuning.cc)
target_link_libraries(uvms_tuning PUBLIC uvms_scaleout NLopt::nlopt)
