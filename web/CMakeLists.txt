# The WebAssembly modules (ILLUM_WEB, under emcmake; scripts/web.sh): the
# library and web/illum_web.cpp's functions, linked twice from the same
# objects:
# - illum.js + illum.wasm (+ illum.worker.js, Emscripten's pthread worker):
#   WebAssembly threads, for a cross-origin isolated page;
# - illum_single.js + illum_single.wasm: one thread, for a page that is not
#   (no SharedArrayBuffer); web/render_worker.js picks one.
# The page's files are copied beside them by scripts/web.sh.

# size_t is 32 bits in wasm32: the library's counts held in 64 bits (file
# headers, byte budgets) are checked against its limits and the memory
# budget before they size anything, so their narrowing to size_t is not
# reported (clang's -Wconversion includes -Wshorten-64-to-32; g++'s does
# not, on a 64-bit target there is nothing to narrow).
target_compile_options(illum_warnings INTERFACE -Wno-shorten-64-to-32)

add_library(illum_web_objects OBJECT illum_web.cpp third_party.cpp)
target_link_libraries(illum_web_objects PRIVATE illum illum_warnings nlohmann_json::nlohmann_json
                      tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF PkgConfig::STB)
# Debian's single-header libraries are not held to the library's warnings.
set_source_files_properties(third_party.cpp PROPERTIES COMPILE_OPTIONS "-w")

set(ILLUM_WEB_LINK_OPTIONS
  -sMODULARIZE=1 -sEXPORT_NAME=createIllum -sENVIRONMENT=web,worker
  "-sEXPORTED_RUNTIME_METHODS=['ccall','UTF8ToString','HEAPU8','FS']" -sFORCE_FILESYSTEM=1
  -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=268435456 -sMAXIMUM_MEMORY=2147483648)

function(illum_web_module target output)
  add_executable(${target} $<TARGET_OBJECTS:illum_web_objects>)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output} SUFFIX .js)
  target_link_libraries(${target} PRIVATE illum)
  target_link_options(${target} PRIVATE ${ILLUM_WEB_LINK_OPTIONS} ${ARGN})
endfunction()

illum_web_module(illum_web_single illum_single)
if(ILLUM_WEB_THREADS)
  # One pre-started Web Worker per renderer thread but the calling one:
  # a thread started later would wait for the event loop the render blocks.
  illum_web_module(illum_web illum -pthread
    "-sPTHREAD_POOL_SIZE=Math.min(navigator.hardwareConcurrency||1,8)"
    -sDEFAULT_PTHREAD_STACK_SIZE=4194304)
endif()
