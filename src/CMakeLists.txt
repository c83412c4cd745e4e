# Every source file of light/ (the registry, and one file per light type):
# adding a light type adds its file without a line here.
file(GLOB ILLUM_LIGHT_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} light/*.cpp)

# The sources of libdraco, meshoptimizer and OpenEXR's formats; the
# WebAssembly build (ILLUM_WEB) has none of those libraries and compiles,
# in their place, the sources that refuse those formats by name.
set(ILLUM_GLTF_COMPRESSION_SOURCE scene/gltf_compression.cpp)
set(ILLUM_EXR_SOURCE resolve/exr_file.cpp)
if(ILLUM_WEB)
  set(ILLUM_GLTF_COMPRESSION_SOURCE scene/gltf_compression_absent.cpp)
  set(ILLUM_EXR_SOURCE resolve/exr_file_absent.cpp)
endif()

# libillum, listed by pipeline stage.
add_library(illum
  core/math.cpp
  core/thread_pool.cpp
  core/read_file.cpp
  core/file_access.cpp
  core/memory_budget.cpp
  core/message_text.cpp
  # scene loading
  scene/json_object.cpp
  scene/scene_json.cpp
  scene/animation.cpp
  scene/scene.cpp
  scene/model_loader.cpp
  scene/obj_loader.cpp
  scene/ply_reader.cpp
  scene/ply_stl_loader.cpp
  scene/stl_reader.cpp
  scene/gltf_loader.cpp
  scene/gltf_animation.cpp
  ${ILLUM_GLTF_COMPRESSION_SOURCE}
  scene/primitives.cpp
  scene/normals.cpp
  scene/tangents.cpp
  scene/demo_scene.cpp
  ${ILLUM_LIGHT_SOURCES}
  brdf/brdf_registry.cpp
  # the pipeline
  environment/environment_map.cpp
  environment/environment_lighting.cpp
  cull/cluster_cull.cpp
  vertex/vertex_stage.cpp
  vertex/transform_lanes.cpp
  clip/clip.cpp
  setup/triangle_setup.cpp
  setup/setup_stage.cpp
  setup/setup_lanes.cpp
  setup/screen_lanes.cpp
  raster/rasterizer.cpp
  shade/illumination.cpp
  shade/fragment_stage.cpp
  shade/weight_lanes.cpp
  shade/normal_lanes.cpp
  shade/environment_shading.cpp
  shadow/shadow_lookup.cpp
  shadow/shadow_map.cpp
  texture/texture.cpp
  resolve/resolve.cpp
  resolve/aov.cpp
  resolve/encode.cpp
  resolve/png_file.cpp
  resolve/image_file.cpp
  ${ILLUM_EXR_SOURCE}
  resolve/output_file.cpp
  render/renderer.cpp
  render/memory_estimate.cpp
)
target_include_directories(illum
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The public headers use C++20 (<numbers>, <bit>, designated initializers).
target_compile_features(illum PUBLIC cxx_std_20)
# libillum is a static archive: a program linking it needs the libraries
# below as well, so the exported target names them (as $<LINK_ONLY:...>) and
# illumConfig.cmake finds them. nlohmann_json is header-only and stays out of
# the public headers: only this build needs it.
# libdraco carries a copy of stb of its own and exports it: libstb must come
# before it on every link line, or the dynamic linker binds illum's stbi_*
# calls to draco's copy (and --as-needed drops libstb). So nothing links
# PkgConfig::STB after illum; tests/link/stb_binding.sh checks the binding.
target_link_libraries(illum
  PUBLIC Threads::Threads
  PRIVATE $<BUILD_INTERFACE:illum_warnings> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF PkgConfig::STB draco::draco
          meshoptimizer::meshoptimizer PNG::PNG PkgConfig::OPENEXR)
target_compile_definitions(illum PUBLIC ILLUM_VERSION="${PROJECT_VERSION}")
# Nothing reads errno after a math call or the floating-point exception
# flags: without them, sqrt in the shading loops is one instruction, both
# arms of a select may be computed, and those loops vectorize. Neither
# option changes a result.
target_compile_options(illum PRIVATE -fno-math-errno -fno-trapping-math)
if(ILLUM_WEB)
  # 16-bit PNG output is libpng's (resolve/png_file.cpp); 8-bit is stb's.
  target_compile_definitions(illum PRIVATE ILLUM_WITHOUT_LIBPNG)
endif()
