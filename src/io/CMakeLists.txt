add_library(otm_io STATIC image_io.cpp preflight.cpp sequence.cpp shot.cpp banded.cpp)
target_link_libraries(otm_io PUBLIC otm_engine otm_fs OpenImageIO::OpenImageIO OpenEXR::OpenEXR)
set_target_properties(otm_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
