# uvms_reference: the reference trajectories a study asks the controllers to track.
add_library(uvms_reference trajectory.cc)
target_link_libraries(uvms_reference PUBLIC uvms_plant)
uvms_install_library(uvms_reference reference)
uvms_install_headers()
