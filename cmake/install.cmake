# Installing luxgrid as a CMake package (luxgrid::luxgrid), a pkg-config module and, when
# doxygen is present, the `docs` target. Included at the end of the top CMakeLists.txt.
#
# Two static libraries are exported: luxgrid::luxgrid (the compute core) and luxgrid::io (result
# files). Their private dependencies still appear in the exported link interfaces as
# $<LINK_ONLY:...>: OpenCL::OpenCL and Threads::Threads for the core, PkgConfig::OIIO for io
# alone. luxgridConfig.cmake recreates those targets (OpenImageIO only when it is present, so
# an embedder who wants only numbers needs no image library). The header-only dependencies
# (nlohmann_json, the OpenCL C++ bindings) are linked as $<BUILD_INTERFACE:...>, so a consumer
# needs neither installed. Kernels are embedded in the library: nothing else is installed.
include(CMakePackageConfigHelpers)

# The public headers need C++17 (inline constexpr, std::optional); say so to consumers.
target_compile_features(luxgrid INTERFACE cxx_std_17)
target_compile_features(luxgrid_io INTERFACE cxx_std_17)

set(LUXGRID_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/luxgrid CACHE STRING
    "Where luxgridConfig.cmake goes, relative to the install prefix")
mark_as_advanced(LUXGRID_INSTALL_CMAKEDIR)

install(TARGETS luxgrid luxgrid_io EXPORT luxgridTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/luxgrid
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT luxgridTargets
  NAMESPACE luxgrid::
  FILE luxgridTargets.cmake
  DESTINATION ${LUXGRID_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/luxgridConfig.cmake.in
  ${PROJECT_BINARY_DIR}/luxgridConfig.cmake
  INSTALL_DESTINATION ${LUXGRID_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/luxgridConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/luxgridConfig.cmake ${PROJECT_BINARY_DIR}/luxgridConfigVersion.cmake
  DESTINATION ${LUXGRID_INSTALL_CMAKEDIR})

# pkg-config. The prefix is derived from the .pc file's own location (${pcfiledir}), so the
# file stays right for `cmake --install BUILD --prefix ANYWHERE`. Being a static library, the
# private libraries go on the Libs line: `pkg-config --libs luxgrid` links without --static.
set(LUXGRID_PC_LIBDIR ${CMAKE_INSTALL_LIBDIR})
set(LUXGRID_PC_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR})
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(LUXGRID_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH _luxgrid_pc_up "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
  string(REGEX REPLACE "/$" "" _luxgrid_pc_up "${_luxgrid_pc_up}")
  set(LUXGRID_PC_PREFIX "\${pcfiledir}/${_luxgrid_pc_up}")
  set(LUXGRID_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
endif()
if(NOT IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(LUXGRID_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
set(LUXGRID_PC_PRIVATE_LIBS " -lOpenCL -pthread")
configure_file(${PROJECT_SOURCE_DIR}/cmake/luxgrid.pc.in ${PROJECT_BINARY_DIR}/luxgrid.pc @ONLY)
set(_luxgrid_io_pc_private "")
foreach(_dir IN LISTS OIIO_LIBRARY_DIRS)
  if(NOT _dir IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES)  # the linker searches those anyway
    string(APPEND _luxgrid_io_pc_private " -L${_dir}")
  endif()
endforeach()
foreach(_lib IN LISTS OIIO_LIBRARIES)
  string(APPEND _luxgrid_io_pc_private " -l${_lib}")
endforeach()
set(LUXGRID_IO_PC_PRIVATE_LIBS "${_luxgrid_io_pc_private}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/luxgrid-io.pc.in ${PROJECT_BINARY_DIR}/luxgrid-io.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/luxgrid.pc ${PROJECT_BINARY_DIR}/luxgrid-io.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# API reference from the Doxygen comments of the public headers, plus docs/api.md as the
# main page. Optional: only when doxygen is installed.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(DOXYGEN_PROJECT_NAME luxgrid)
  set(DOXYGEN_PROJECT_NUMBER ${PROJECT_VERSION})
  set(DOXYGEN_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/docs)
  set(DOXYGEN_USE_MDFILE_AS_MAINPAGE ${PROJECT_SOURCE_DIR}/docs/api.md)
  set(DOXYGEN_STRIP_FROM_INC_PATH ${PROJECT_SOURCE_DIR}/include)
  set(DOXYGEN_EXTRACT_ALL YES)
  set(DOXYGEN_GENERATE_LATEX NO)
  set(DOXYGEN_WARN_IF_UNDOCUMENTED NO)
  doxygen_add_docs(docs ${PROJECT_SOURCE_DIR}/include/luxgrid ${PROJECT_SOURCE_DIR}/docs/api.md
    COMMENT "Generating the luxgrid API reference (build/docs/html/index.html)")
endif()
