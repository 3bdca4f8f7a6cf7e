add_library(otm_core STATIC color.cpp encoding.cpp image.cpp stats.cpp)
target_link_libraries(otm_core PUBLIC otm_util Imath::Imath)
set_target_properties(otm_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The statistics' block loops vectorise only when FP compares may not trap (nothing here reads
# the FP environment); results are the same either way
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(stats.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
endif()
