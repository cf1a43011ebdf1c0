# uvms_analysis: metrics of one trace and statistics over trials. Needs the plant's types and
# JSON reader only: its tests link no SUNDIALS, NLopt or MPI.
add_library(uvms_analysis metrics.cc metric_names.cc spectrum.cc statistics.cc json_output.cc)
target_link_libraries(uvms_analysis PUBLIC uvms_plant)
