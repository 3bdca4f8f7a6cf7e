add_library(otm_fs STATIC output_file.cpp input_file.cpp)
target_link_libraries(otm_fs PUBLIC otm_util)
set_target_properties(otm_fs PROPERTIES POSITION_INDEPENDENT_CODE ON)
