# The operator interface and registry, and one folder per operator (its maths, options, local
# and spatial variants, looks and OCIO packaging). Adding an operator: its folder, its sources
# here, one line in registry.cpp.
add_library(otm_operators STATIC registry.cpp adaptive.cpp
  gamma/gamma.cpp
  normalize/normalize.cpp
  ward94/ward94.cpp
  reinhard/reinhard.cpp reinhard/dodge_burn.cpp
  night/night.cpp night/acuity.cpp
  drago/drago.cpp
  fattal/fattal.cpp
  ward97/ward97.cpp)
target_link_libraries(otm_operators PUBLIC otm_filters nlohmann_json::nlohmann_json)
set_target_properties(otm_operators PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The block kernels vectorise only when FP compares may not trap; results are the same either way
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(registry.cpp reinhard/reinhard.cpp night/night.cpp drago/drago.cpp ward97/ward97.cpp
    PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
endif()
