# libFuzzer targets (clang, -fsanitize=fuzzer): the `fuzz` preset builds them
# with ASan and UBSan; scripts/fuzz.sh runs them.
foreach(name fuzz_scene fuzz_obj fuzz_gltf fuzz_gltf_instancing fuzz_image fuzz_ply)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE illum illum_test_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
