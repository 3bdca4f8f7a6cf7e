add_library(otm_util STATIC format.cpp)
# Internal headers are included from src/ ("core/image.h"); the installed ones are plugin/include
target_include_directories(otm_util PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(otm_util PUBLIC OpenImageIO::OpenImageIO_Util Threads::Threads)
set_target_properties(otm_util PROPERTIES POSITION_INDEPENDENT_CODE ON)
