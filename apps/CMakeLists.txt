# The gallery: the lecture's plates, text through stb_truetype with a font
# from Debian's fonts-dejavu-core.
set(ILLUM_GALLERY_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf" CACHE FILEPATH
    "TrueType font of the gallery's labels")
add_library(illum_gallery STATIC gallery/gallery.cpp gallery/plates.cpp gallery/surface_plates.cpp
  gallery/environment_plates.cpp gallery/equation_plates.cpp gallery/text.cpp)
target_include_directories(illum_gallery PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                         PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(illum_gallery PUBLIC ILLUM_GALLERY_FONT="${ILLUM_GALLERY_FONT}")
target_link_libraries(illum_gallery PUBLIC illum PRIVATE illum_warnings)
# stb_truetype is compiled here: its header, not libstb (see src/CMakeLists.txt).
target_include_directories(illum_gallery SYSTEM PRIVATE ${STB_INCLUDE_DIRS})
# g++ 12 reports its own std::string concatenation (GCC bug 105651).
target_compile_options(illum_gallery PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# The viewer: a window through SDL2 (Debian libsdl2-dev).
pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)
add_library(illum_viewer STATIC viewer/viewer.cpp viewer/view_state.cpp)
target_include_directories(illum_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                        PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(illum_viewer PUBLIC illum illum_gallery PRIVATE illum_warnings PkgConfig::SDL2)

add_executable(illum_cli illum_main.cpp sequence/frame_sequence.cpp sequence/encode.cpp)
target_include_directories(illum_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(illum_cli PROPERTIES OUTPUT_NAME illum RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(illum_cli PRIVATE illum illum_gallery illum_viewer illum_warnings CLI11::CLI11)
