# Embeds every kernels/*.cl (and the shared header) into the binary at build time.
# Each embedded text starts with a #line directive naming its real file, so that OpenCL
# compiler messages point at kernels/xxx.cl and not at an anonymous string.
file(GLOB LUXGRID_KERNEL_FILES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/kernels/*.cl ${PROJECT_SOURCE_DIR}/kernels/*.h)
list(SORT LUXGRID_KERNEL_FILES)
set(_out ${PROJECT_BINARY_DIR}/generated/embedded_kernels.cpp)
add_custom_command(
  OUTPUT ${_out}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_out} -DSOURCE_ROOT=${PROJECT_SOURCE_DIR}
          "-DINPUTS=${LUXGRID_KERNEL_FILES}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_kernels.cmake
  DEPENDS ${LUXGRID_KERNEL_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_kernels.cmake
  COMMENT "Embedding OpenCL kernel sources"
  VERBATIM)
set(LUXGRID_EMBEDDED_KERNELS_CPP ${_out})
