find_package(GTest REQUIRED)
include(GoogleTest)

set(ILLUM_ASSIMP_MODELS "/usr/share/assimp/models" CACHE PATH "Debian assimp-testmodels")
set(ILLUM_REALWORLD_MODELS "${PROJECT_SOURCE_DIR}/../shared/realworld/gltf-sample-models"
    CACHE PATH "The Khronos glTF 2.0 sample models, beside the repository")

# One test program per module; they see the library's internal headers.
set(ILLUM_TESTS
  test_assert
  test_math test_clip test_fill_rule test_setup test_rasterizer test_interpolation test_normal_lanes test_primitives
  test_scene_json test_model_loader test_obj test_lighting test_image test_render test_shadows test_texture test_gltf test_realworld test_tangents test_microfacet test_robustness test_thread_pool test_ply_stl
  test_emission test_alpha_mask test_transparency test_gltf_compression test_cluster_cull test_environment
  test_aov test_animation test_gltf_animation)
foreach(name ${ILLUM_TESTS})
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE illum illum_test_warnings GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    ILLUM_ASSIMP_MODELS="${ILLUM_ASSIMP_MODELS}"
    ILLUM_REALWORLD_MODELS="${ILLUM_REALWORLD_MODELS}"
    ILLUM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
  # The robustness suite (`ctest -L robustness`): test_robustness's hostile
  # inputs, test_paths's file names and budget, test_outputs's file systems.
  if(name STREQUAL test_robustness)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS robustness)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
foreach(name test_cluster_cull test_aov)
  target_compile_definitions(${name} PRIVATE
    ILLUM_CONFORMANCE_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/conformance")
endforeach()
target_compile_definitions(test_robustness PRIVATE
  ILLUM_CONFORMANCE_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/conformance"
  ILLUM_FUZZ_REGRESSIONS="${PROJECT_SOURCE_DIR}/fuzz/regressions"
  ILLUM_BINARY="$<TARGET_FILE:illum_cli>")
# The compressed seed models of the glTF fuzzer, corrupted by the tests.
target_compile_definitions(test_gltf_compression PRIVATE
  ILLUM_GLTF_SEEDS="${PROJECT_SOURCE_DIR}/fuzz/seeds/gltf")
# Hostile inputs that could hang or crash run through the command line under `timeout`.
add_dependencies(test_robustness illum_cli)
# --confine, file names, messages and the memory budget: the command line too.
add_executable(test_paths test_paths.cpp)
target_include_directories(test_paths PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(test_paths PRIVATE illum illum_test_warnings GTest::gtest_main)
target_compile_definitions(test_paths PRIVATE
  ILLUM_BINARY="$<TARGET_FILE:illum_cli>"
  ILLUM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
add_dependencies(test_paths illum_cli)
gtest_discover_tests(test_paths DISCOVERY_TIMEOUT 60 PROPERTIES LABELS robustness)
find_package(PNG REQUIRED)
target_link_libraries(test_texture PRIVATE PNG::PNG)
# Tests that write their own image maps: stb's headers; libstb comes with
# illum, ahead of libdraco (src/CMakeLists.txt).
foreach(name test_texture test_emission test_alpha_mask test_transparency test_environment)
  target_include_directories(${name} SYSTEM PRIVATE ${STB_INCLUDE_DIRS})
endforeach()

# The command line, run as a user would: exit codes, messages, output files.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE illum illum_test_warnings GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE
  ILLUM_BINARY="$<TARGET_FILE:illum_cli>"
  ILLUM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
add_dependencies(test_cli illum_cli)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60)

# How a model given alone is framed (spec, "Additions: framing a model"),
# and `--stats`: through the command line, on real and written models.
add_executable(test_framing test_framing.cpp)
target_link_libraries(test_framing PRIVATE illum illum_test_warnings GTest::gtest_main)
target_compile_definitions(test_framing PRIVATE
  ILLUM_BINARY="$<TARGET_FILE:illum_cli>"
  ILLUM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output"
  ILLUM_REALWORLD_MODELS="${ILLUM_REALWORLD_MODELS}")
add_dependencies(test_framing illum_cli)
gtest_discover_tests(test_framing DISCOVERY_TIMEOUT 60)

# The robustness suite's hostile file systems: outputs through links, onto
# FIFOs and devices, under `ulimit -f`, several at once (OutputSet).
add_executable(test_outputs test_outputs.cpp)
target_link_libraries(test_outputs PRIVATE illum illum_test_warnings GTest::gtest_main)
target_compile_definitions(test_outputs PRIVATE
  ILLUM_BINARY="$<TARGET_FILE:illum_cli>"
  ILLUM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
add_dependencies(test_outputs illum_cli)
gtest_discover_tests(test_outputs DISCOVERY_TIMEOUT 60 PROPERTIES LABELS robustness)

# The output formats: EXR, 16-bit PNG, JPEG, by extension; read_exr. Through
# the library and the command line; OpenEXR's own writer and exrheader
# (Debian openexr) as a second opinion.
add_executable(test_image_formats test_image_formats.cpp)
target_include_directories(test_image_formats PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(test_image_formats SYSTEM PRIVATE ${STB_INCLUDE_DIRS})
target_link_libraries(test_image_formats PRIVATE illum illum_test_warnings GTest::gtest_main
                      PkgConfig::OPENEXR)
target_compile_definitions(test_image_formats PRIVATE
  ILLUM_BINARY="$<TARGET_FILE:illum_cli>"
  ILLUM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
add_dependencies(test_image_formats illum_cli)
gtest_discover_tests(test_image_formats DISCOVERY_TIMEOUT 60)

# Conformance against Mesa's OpenGL through OSMesa (Debian libosmesa6-dev).
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
add_executable(test_conformance test_conformance.cpp gl_reference.cpp)
target_include_directories(test_conformance PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(test_conformance PRIVATE illum illum_test_warnings GTest::gtest_main ${OSMESA_LIBRARY})
target_compile_definitions(test_conformance PRIVATE
  ILLUM_CONFORMANCE_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/conformance"
  ILLUM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
# llvmpipe spreads its rasterization over threads of its own: keep it to one
# so that two test processes do not fight for the two cores.
gtest_discover_tests(test_conformance DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT "LP_NUM_THREADS=1")

# The lecture's gallery: what each plate demonstrates, measured.
add_executable(test_gallery test_gallery.cpp)
target_link_libraries(test_gallery PRIVATE illum_gallery illum_test_warnings GTest::gtest_main)
gtest_discover_tests(test_gallery DISCOVERY_TIMEOUT 60)

# The viewer in a real window under Xvfb (Debian xvfb, xdotool, x11-apps):
# keys sent with xdotool, the window captured with xwd.
add_test(NAME Viewer.KeysChangeTheWindowAsTheySayUnderXvfb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_test.sh $<TARGET_FILE:illum_cli>
                 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/scene.json ${PROJECT_BINARY_DIR}/test-output/viewer)
set_tests_properties(Viewer.KeysChangeTheWindowAsTheySayUnderXvfb PROPERTIES TIMEOUT 600)

# The stb the command line runs is Debian's libstb (tests/link/stb_binding.sh).
add_test(NAME Link.StbComesFromDebiansLibstb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link/stb_binding.sh $<TARGET_FILE:illum_cli>)

# What the viewer decides without a window: the orbit, the keys, the scene.
add_executable(test_viewer test_viewer.cpp)
target_link_libraries(test_viewer PRIVATE illum_viewer illum_test_warnings GTest::gtest_main)
target_compile_definitions(test_viewer PRIVATE ILLUM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
gtest_discover_tests(test_viewer DISCOVERY_TIMEOUT 60)

# A light type added as the registry says, by its own files and the
# registration alone (tests/added_light/): the library is built again with
# that folder's two registration headers in front of the project's, and a
# test renders with the new type. Were a light type to need a change
# anywhere else, this would not build.
option(ILLUM_TEST_ADDED_LIGHT "Build the library again with a test-only light type" ON)
if(ILLUM_TEST_ADDED_LIGHT)
  get_target_property(illum_sources illum SOURCES)
  list(TRANSFORM illum_sources PREPEND ${PROJECT_SOURCE_DIR}/src/)
  get_target_property(illum_links illum LINK_LIBRARIES)
  get_target_property(illum_options illum COMPILE_OPTIONS)
  add_library(illum_with_beam STATIC ${illum_sources} added_light/beam.cpp)
  target_include_directories(illum_with_beam BEFORE
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/added_light/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/added_light/src)
  target_include_directories(illum_with_beam
    PUBLIC ${PROJECT_SOURCE_DIR}/include
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(illum_with_beam PRIVATE ${illum_links})
  target_link_libraries(illum_with_beam PUBLIC Threads::Threads)
  target_compile_options(illum_with_beam PRIVATE ${illum_options})
  target_compile_definitions(illum_with_beam PUBLIC ILLUM_VERSION="${PROJECT_VERSION}")
  add_executable(test_added_light added_light/test_added_light.cpp)
  target_include_directories(test_added_light BEFORE PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/added_light/src)
  target_include_directories(test_added_light PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(test_added_light PRIVATE illum_with_beam illum_test_warnings GTest::gtest_main)
  target_compile_definitions(test_added_light PRIVATE
    ILLUM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
  gtest_discover_tests(test_added_light DISCOVERY_TIMEOUT 60)
endif()

# The installed package (cmake/packaging.cmake), from a prefix in the build
# tree: a program built with find_package(illum), and one with pkg-config.
set(ILLUM_PACKAGE_TEST_DIR ${PROJECT_BINARY_DIR}/test-output/package)
foreach(step install cmake pkg-config)
  add_test(NAME Package.${step}
           COMMAND ${CMAKE_COMMAND} -DSTEP=${step} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DPREFIX=${ILLUM_PACKAGE_TEST_DIR}/prefix -DWORK_DIR=${ILLUM_PACKAGE_TEST_DIR}
                   -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/package/consumer
                   -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DVERSION=${PROJECT_VERSION}
                   -DCXX=${CMAKE_CXX_COMPILER} "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                   -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DGENERATOR=${CMAKE_GENERATOR}
                   -DPKG_CONFIG=${PKG_CONFIG_EXECUTABLE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check_package.cmake)
endforeach()
set_tests_properties(Package.install PROPERTIES FIXTURES_SETUP illum_installed)
set_tests_properties(Package.cmake Package.pkg-config PROPERTIES FIXTURES_REQUIRED illum_installed)

# Every public header compiles alone, twice in a row (its include guard), in
# a translation unit of its own under the library's warnings and -Werror
# (whatever ILLUM_WERROR says): one generated .cpp per header, so that a
# header leaning on another's includes breaks the build.
file(GLOB_RECURSE ILLUM_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/illum/*.h)
set(ILLUM_HEADER_UNITS "")
foreach(header ${ILLUM_PUBLIC_HEADERS})
  set(unit ${CMAKE_CURRENT_BINARY_DIR}/header_alone/${header}.cpp)
  # Rewritten only when it changes, so that configuring again rebuilds nothing.
  file(CONFIGURE OUTPUT ${unit} CONTENT "#include \"${header}\"\n#include \"${header}\"\n")
  list(APPEND ILLUM_HEADER_UNITS ${unit})
endforeach()
add_library(illum_header_alone OBJECT ${ILLUM_HEADER_UNITS})
target_link_libraries(illum_header_alone PRIVATE illum illum_warnings)
target_compile_options(illum_header_alone PRIVATE -Werror)

# No public header includes an intrinsics header (<emmintrin.h>, ...).
add_test(NAME Headers.NoneIncludesIntrinsics
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include/illum
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/headers/no_intrinsics.cmake)

# The house rule: no function over 100 lines in src/ and apps/ (universal
# ctags measures them).
add_test(NAME Source.NoFunctionOver100Lines COMMAND ${PROJECT_SOURCE_DIR}/scripts/long_functions.sh)

# Commit messages since the convention began: "area: subject" of at most 72
# characters, a blank line, the body (skipped outside a git checkout).
add_test(NAME Source.CommitMessagesFollowTheConvention
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_commit_messages.sh)
set_tests_properties(Source.CommitMessagesFollowTheConvention PROPERTIES SKIP_RETURN_CODE 77)

# The Python module (python/, tests/python/), with Debian's pytest: its API,
# the same bytes as the command line, the GIL and memory; the lecture
# notebook run headless; `pip install .` offline into a venv (a build of
# its own, the slowest: label "pip").
if(ILLUM_PYTHON)
  set(ILLUM_PYTHON_TEST_ENV
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "ILLUM_BINARY=$<TARGET_FILE:illum_cli>"
    "ILLUM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "PYTHONDONTWRITEBYTECODE=1")
  foreach(file module cli_parity threads_memory notebook pip_install)
    add_test(NAME Python.${file}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     --basetemp=${PROJECT_BINARY_DIR}/pytest-${file}
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${file}.py)
    set_tests_properties(Python.${file} PROPERTIES ENVIRONMENT "${ILLUM_PYTHON_TEST_ENV}"
                         TIMEOUT 1200)
  endforeach()
  set_tests_properties(Python.pip_install PROPERTIES LABELS pip)
endif()

# Frame sequences through the command line: the same bytes however split,
# resumed runs, failures, the turntable, `illum encode` (Debian ffmpeg).
add_executable(test_sequence test_sequence.cpp)
target_link_libraries(test_sequence PRIVATE illum illum_test_warnings GTest::gtest_main)
target_compile_definitions(test_sequence PRIVATE
  ILLUM_BINARY="$<TARGET_FILE:illum_cli>"
  ILLUM_REALWORLD_MODELS="${ILLUM_REALWORLD_MODELS}"
  ILLUM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
add_dependencies(test_sequence illum_cli)
gtest_discover_tests(test_sequence DISCOVERY_TIMEOUT 60)

# A real single-node Slurm (Debian slurmctld, slurmd, munge) renders a
# sequence as a job array (scripts/slurm/render-array.sh); skipped, saying
# why, only where the daemons cannot start.
add_test(NAME Slurm.ArrayOf4TasksRendersTheLocalRunsBytes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_array_test.sh $<TARGET_FILE:illum_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Slurm.ArrayOf4TasksRendersTheLocalRunsBytes PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL TRUE)
