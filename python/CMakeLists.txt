# The Python module ocio_tonemap: its C++ part, ocio_tonemap._core (measurement only; no OCIO
# object crosses into Python, so nothing couples it to the OCIO inside the PyPI wheel). Built by
# scikit-build-core (pip install ., pyproject.toml), which installs component "python" only.
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
# pybind11 of the building Python's environment first (pip's build requirement), else the
# system's (Debian pybind11-dev)
execute_process(COMMAND ${Python_EXECUTABLE} -m pybind11 --cmakedir OUTPUT_VARIABLE _pybind11_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
find_package(pybind11 2.10 CONFIG REQUIRED HINTS "${_pybind11_dir}")
pybind11_add_module(_core MODULE src/module.cpp)
target_link_libraries(_core PRIVATE otm_ocio)
# Our static layers stay private to the module
target_link_options(_core PRIVATE "LINKER:--exclude-libs,ALL")
install(TARGETS _core LIBRARY DESTINATION ocio_tonemap COMPONENT python)
# The config ships inside the package: ocio_tonemap.bundled_config()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/ocio/ DESTINATION ocio_tonemap/ocio COMPONENT python)
