# The library's dependencies for the WebAssembly build (ILLUM_WEB, under
# emcmake). Emscripten's toolchain finds packages in its own sysroot only,
# and Emscripten's ports would be downloaded, so:
# - the header-only libraries are Debian's headers, compiled into the
#   module: a folder of links to just those headers, never all of
#   /usr/include, whose glibc headers would shadow Emscripten's libc;
# - the libraries without a wasm build (libdraco, meshoptimizer, libpng,
#   OpenEXR) are empty targets, and src/CMakeLists.txt compiles the sources
#   that say "not in this build" in place of theirs.
set(ILLUM_WEB_HEADERS ${PROJECT_BINARY_DIR}/web_headers)
file(MAKE_DIRECTORY ${ILLUM_WEB_HEADERS})
foreach(header nlohmann stb tiny_gltf.h tiny_obj_loader.h)
  if(NOT EXISTS /usr/include/${header})
    message(FATAL_ERROR "ILLUM_WEB needs Debian's /usr/include/${header} (scripts/setup.sh)")
  endif()
  file(CREATE_LINK /usr/include/${header} ${ILLUM_WEB_HEADERS}/${header} SYMBOLIC)
endforeach()

function(illum_web_header_target name)
  add_library(${name} INTERFACE IMPORTED)
  set_target_properties(${name} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${ARGN}")
endfunction()
illum_web_header_target(nlohmann_json::nlohmann_json ${ILLUM_WEB_HEADERS})
illum_web_header_target(tinyobjloader::tinyobjloader ${ILLUM_WEB_HEADERS})
illum_web_header_target(TinyGLTF::TinyGLTF ${ILLUM_WEB_HEADERS})
illum_web_header_target(PkgConfig::STB /usr/include/stb)
foreach(missing draco::draco meshoptimizer::meshoptimizer PNG::PNG PkgConfig::OPENEXR)
  add_library(${missing} INTERFACE IMPORTED)
endforeach()

# -pthread is given to every object below and to the threaded module's link
# (web/CMakeLists.txt), not through Threads::Threads: the module without
# threads links the same objects.
add_library(Threads::Threads INTERFACE IMPORTED)
# What Emscripten 3.1.6's libc++ and headers lack (web/compat/).
include_directories(SYSTEM ${PROJECT_SOURCE_DIR}/web/compat)
add_compile_options(-include ${PROJECT_SOURCE_DIR}/web/compat/libcxx_compat.h)
# The library reports bad input by exceptions, which Emscripten catches only
# when asked.
add_compile_options(-fexceptions)
add_link_options(-fexceptions)
# wasm SIMD: the shading loops' lanes (-fno-math-errno lets them vectorize).
add_compile_options(-msimd128)
if(ILLUM_WEB_THREADS)
  # Every object of a threaded module must be built with atomics. A module
  # without shared memory links them too (atomics on unshared memory are
  # plain accesses), so one compile serves both modules.
  add_compile_options(-pthread)
endif()
