add_library(otm_filters STATIC dct.cpp gaussian.cpp poisson.cpp bloom.cpp bloom_pocketfft.cpp)
target_link_libraries(otm_filters PUBLIC otm_core)
# pocketfft (BSD-3, header-only, vendored): a system include, so that its code is not held to
# our warnings
target_include_directories(otm_filters SYSTEM PRIVATE ${PROJECT_SOURCE_DIR}/third_party/pocketfft)
set_target_properties(otm_filters PROPERTIES POSITION_INDEPENDENT_CODE ON)
