# uvms_common: what every layer reads input and writes output with, and nothing of the physics:
# the JSON reader and its one-line InputError, the input objects' key tables (input_keys.h), the
# number formatting of every message, the JSON spellings of the result tables. Below plant/: it includes nothing of the tree but itself.
add_library(uvms_common input_error.cc input_keys.cc json_reader.cc json_output.cc)
target_include_directories(uvms_common PUBLIC $<BUILD_INTERFACE:${UVMS_SOURCE_ROOT}>
  $<INSTALL_INTERFACE:${UVMS_INSTALL_INCLUDEDIR}>)
target_compile_features(uvms_common PUBLIC cxx_std_20)
target_link_libraries(uvms_common PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
uvms_install_library(uvms_common common)
uvms_install_headers()
