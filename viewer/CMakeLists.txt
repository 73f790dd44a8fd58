# The interactive viewer (docs/viewer.md): GLFW window, OpenGL 3.3 core through libepoxy,
# Dear ImGui 1.86 (Debian's static libimgui.a already holds the GLFW and OpenGL 3 backends).
# It uses only luxgrid's public API. Added before app/, which links it when the target exists.
find_package(OpenGL REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

file(GLOB LUXGRID_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(luxgrid_viewer STATIC ${LUXGRID_VIEWER_SOURCES})
target_include_directories(luxgrid_viewer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(luxgrid_viewer
  PUBLIC  luxgrid
  PRIVATE luxgrid_warnings luxgrid_sanitize glfw PkgConfig::EPOXY PkgConfig::IMGUI OpenGL::GL PkgConfig::OIIO
          nlohmann_json::nlohmann_json glm::glm Threads::Threads)
