add_library(otm_engine STATIC calibration.cpp tonemap.cpp local.cpp temporal.cpp auto.cpp pipeline.cpp
  stats_json.cpp quality.cpp)
target_link_libraries(otm_engine PUBLIC otm_operators otm_metrics)
set_target_properties(otm_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(tonemap.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
endif()
