add_library(otm_scenes STATIC scenes.cpp)
target_link_libraries(otm_scenes PUBLIC otm_core)
