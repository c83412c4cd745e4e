# The WebAssembly module (ILLUM_WEB, under emcmake; scripts/web.sh): the
# library and web/illum_web.cpp's functions, as illum.js + illum.wasm (and,
# with threads, illum.worker.js, Emscripten's pthread worker). The page's
# files are copied beside them by scripts/web.sh.
# size_t is 32 bits in wasm32: the library's counts held in 64 bits (file
# headers, byte budgets) are checked against its limits and the memory
# budget before they size anything, so their narrowing to size_t is not
# reported (clang's -Wconversion includes -Wshorten-64-to-32; g++'s does
# not, on a 64-bit target there is nothing to narrow).
target_compile_options(illum_warnings INTERFACE -Wno-shorten-64-to-32)

add_executable(illum_web illum_web.cpp third_party.cpp)
set_target_properties(illum_web PROPERTIES OUTPUT_NAME illum SUFFIX .js)
target_link_libraries(illum_web PRIVATE illum illum_warnings nlohmann_json::nlohmann_json
                                        tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF PkgConfig::STB)
# Debian's single-header libraries are not held to the library's warnings.
set_source_files_properties(third_party.cpp PROPERTIES COMPILE_OPTIONS "-w")
target_link_options(illum_web PRIVATE
  -sMODULARIZE=1 -sEXPORT_NAME=createIllum -sENVIRONMENT=web,worker
  "-sEXPORTED_RUNTIME_METHODS=['ccall','UTF8ToString','HEAPU8','FS']" -sFORCE_FILESYSTEM=1
  -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=268435456 -sMAXIMUM_MEMORY=2147483648
)
if(ILLUM_WEB_THREADS)
  # One pre-started Web Worker per renderer thread but the calling one:
  # a thread started later would wait for the event loop the render blocks.
  target_link_options(illum_web PRIVATE
    "-sPTHREAD_POOL_SIZE=Math.min(navigator.hardwareConcurrency||1,8)"
    -sDEFAULT_PTHREAD_STACK_SIZE=4194304)
endif()
