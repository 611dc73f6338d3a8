# hs_viz: OpenGL 3.3 renderer of Scenes, ImGui panels, plots, PNG output. GL entry points come from
# the current context (no libGL link), so the same code draws into GLFW windows and OSMesa buffers.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# OpenCV draws the 2D plots (plot.cpp): anti-aliased lines, polygons and Hershey text.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(hs_viz
  src/image.cpp
  src/offscreen_context.cpp
  src/gl.cpp
  src/camera.cpp
  src/renderer.cpp
  src/plot.cpp
)
add_library(hs::viz ALIAS hs_viz)
target_include_directories(hs_viz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hs_viz PUBLIC hs::core PRIVATE PkgConfig::STB ${CMAKE_DL_LIBS})
# OSMesa: headers only; the library is opened at run time (offscreen_context.cpp)
target_include_directories(hs_viz SYSTEM PRIVATE ${OSMESA_INCLUDE_DIRS} ${STB_INCLUDE_DIRS})
target_link_libraries(hs_viz PRIVATE opencv_core opencv_imgproc)
target_include_directories(hs_viz SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
hs_warnings(hs_viz)
