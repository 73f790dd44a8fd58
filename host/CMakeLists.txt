# The host library, one folder per layer (docs/architecture.md). Each layer is an OBJECT
# library so that its own include and link needs are stated where it lives; the exported
# targets collect their objects:
#   luxgrid::luxgrid  photometry + cl + scene + direct + indirect + engine  (links only OpenCL)
#   luxgrid::io       output: result files, PNG legends, colour map          (adds OpenImageIO)
# Dependencies run one way: scene -> direct -> indirect -> engine, with output beside them;
# tests/cli/layers.sh checks the #include lines against that order.

# Common settings of every layer: warnings, sanitizers, PIC, the include roots.
function(luxgrid_layer name)
  add_library(${name} OBJECT ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}
                                             ${PROJECT_SOURCE_DIR}/kernels)
  target_compile_definitions(${name} PRIVATE
    CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS
    CL_TARGET_OPENCL_VERSION=120)
  target_link_libraries(${name} PRIVATE luxgrid_warnings luxgrid_sanitize)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# Include paths of the OpenCL C and C++ headers (no link: objects only).
function(luxgrid_layer_uses_opencl name)
  target_include_directories(${name} PRIVATE $<TARGET_PROPERTY:OpenCL::OpenCL,INTERFACE_INCLUDE_DIRECTORIES>)
  if(TARGET OpenCL::HeadersCpp)
    target_link_libraries(${name} PRIVATE OpenCL::HeadersCpp)
  endif()
endfunction()

include(${PROJECT_SOURCE_DIR}/cmake/kernels.cmake)

file(GLOB _photometry CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/photometry/*.cpp)
file(GLOB _cl        CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cl/*.cpp)
file(GLOB _scene     CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp)
file(GLOB _direct    CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/direct/*.cpp)
file(GLOB _indirect  CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/indirect/*.cpp)
file(GLOB _engine    CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
# output/ is beside the chain. Its text part (summary JSON, colour scale) is in the core,
# because embedders and sweeps need the summary; its file part needs OpenImageIO.
set(_output_core ${CMAKE_CURRENT_SOURCE_DIR}/output/summary_json.cpp ${CMAKE_CURRENT_SOURCE_DIR}/output/colormap.cpp)
file(GLOB _output CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/output/*.cpp)
list(REMOVE_ITEM _output ${_output_core})

luxgrid_layer(luxgrid_photometry ${_photometry})
luxgrid_layer(luxgrid_cl ${_cl} ${LUXGRID_EMBEDDED_KERNELS_CPP})
luxgrid_layer_uses_opencl(luxgrid_cl)
luxgrid_layer(luxgrid_scene ${_scene})
target_link_libraries(luxgrid_scene PRIVATE nlohmann_json::nlohmann_json)
luxgrid_layer(luxgrid_direct ${_direct})
luxgrid_layer_uses_opencl(luxgrid_direct)
luxgrid_layer(luxgrid_indirect ${_indirect})
luxgrid_layer_uses_opencl(luxgrid_indirect)
luxgrid_layer(luxgrid_engine ${_engine})
luxgrid_layer_uses_opencl(luxgrid_engine)
target_link_libraries(luxgrid_engine PRIVATE nlohmann_json::nlohmann_json)
luxgrid_layer(luxgrid_output_core ${_output_core})
target_link_libraries(luxgrid_output_core PRIVATE nlohmann_json::nlohmann_json)
luxgrid_layer(luxgrid_output ${_output})
target_link_libraries(luxgrid_output PRIVATE nlohmann_json::nlohmann_json PkgConfig::OIIO)

# The compute core: numbers only, no image or GUI stack.
add_library(luxgrid STATIC
  $<TARGET_OBJECTS:luxgrid_photometry> $<TARGET_OBJECTS:luxgrid_cl> $<TARGET_OBJECTS:luxgrid_scene>
  $<TARGET_OBJECTS:luxgrid_direct> $<TARGET_OBJECTS:luxgrid_indirect> $<TARGET_OBJECTS:luxgrid_engine>
  $<TARGET_OBJECTS:luxgrid_output_core>)
add_library(luxgrid::luxgrid ALIAS luxgrid)
target_include_directories(luxgrid PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(luxgrid PRIVATE OpenCL::OpenCL Threads::Threads)
set_target_properties(luxgrid PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(LUXGRID_SANITIZE)
  target_link_libraries(luxgrid PUBLIC $<BUILD_INTERFACE:luxgrid_sanitize>)
endif()

# Result files (CSV, EXR, PNG with legends, summary.json on disk) and the colour map.
add_library(luxgrid_io STATIC $<TARGET_OBJECTS:luxgrid_output>)
add_library(luxgrid::io ALIAS luxgrid_io)
set_target_properties(luxgrid_io PROPERTIES EXPORT_NAME io OUTPUT_NAME luxgrid_io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(luxgrid_io PUBLIC luxgrid PRIVATE PkgConfig::OIIO)
