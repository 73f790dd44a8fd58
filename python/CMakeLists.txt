# The Python extension luxgrid._luxgrid (nanobind), built by `pip install .` through
# scikit-build-core (pyproject.toml), against the same CMake project.
find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT RESULT_VARIABLE _nb_rc)
if(NOT _nb_rc EQUAL 0)
  message(FATAL_ERROR "LUXGRID_BUILD_PYTHON needs nanobind in ${Python_EXECUTABLE} (scripts/setup installs it in .venv)")
endif()
find_package(nanobind CONFIG REQUIRED)
nanobind_add_module(_luxgrid NB_STATIC module.cpp)
target_link_libraries(_luxgrid PRIVATE luxgrid)
install(TARGETS _luxgrid LIBRARY DESTINATION luxgrid COMPONENT python)
