# libFuzzer targets for the photometry readers (clang only). They compile the photometry
# sources directly, so the gcc-built library (and OpenCL) play no part.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "LUXGRID_BUILD_FUZZ needs clang (CXX=clang++); the fuzz targets are skipped")
  return()
endif()

file(GLOB LUXGRID_FUZZ_PHOTOMETRY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/photometry/*.cpp)
foreach(_name fuzz_ies fuzz_ldt)
  add_executable(${_name} ${_name}.cpp ${LUXGRID_FUZZ_PHOTOMETRY_SOURCES})
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR})
  target_compile_options(${_name} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${_name} PRIVATE nlohmann_json::nlohmann_json luxgrid_warnings)
endforeach()
