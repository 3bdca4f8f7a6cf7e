add_library(otm_metrics STATIC tmqi.cpp)
target_link_libraries(otm_metrics PUBLIC otm_core)
set_target_properties(otm_metrics PROPERTIES POSITION_INDEPENDENT_CODE ON)
