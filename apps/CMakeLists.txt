# The gallery: the lecture's plates, text through stb_truetype with a font
# from Debian's fonts-dejavu-core.
set(ILLUM_GALLERY_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf" CACHE FILEPATH
    "TrueType font of the gallery's labels")
add_library(illum_gallery STATIC gallery/gallery.cpp gallery/plates.cpp gallery/text.cpp)
target_include_directories(illum_gallery PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                         PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(illum_gallery PUBLIC ILLUM_GALLERY_FONT="${ILLUM_GALLERY_FONT}")
target_link_libraries(illum_gallery PUBLIC illum PRIVATE illum_warnings PkgConfig::STB)
# g++ 12 reports its own std::string concatenation (GCC bug 105651).
target_compile_options(illum_gallery PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

add_executable(illum_cli illum_main.cpp)
set_target_properties(illum_cli PROPERTIES OUTPUT_NAME illum RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(illum_cli PRIVATE illum illum_gallery illum_warnings CLI11::CLI11)
