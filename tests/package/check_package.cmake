# The installed package, used as a program outside this build would use it.
#   cmake -DSTEP=install|cmake|pkg-config -DBUILD_DIR=... -DPREFIX=... \
#         -DWORK_DIR=... -DCONSUMER=... -DLIBDIR=... -DVERSION=... \
#         -DCXX=... "-DCXX_FLAGS=..." -DBUILD_TYPE=... -DGENERATOR=... \
#         -DPKG_CONFIG=... -P check_package.cmake
# install: cmake --install of BUILD_DIR into a fresh PREFIX (nothing is
# rebuilt). cmake: configures and builds CONSUMER with find_package(illum)
# seeing only PREFIX, and runs it. pkg-config: compiles CONSUMER's main.cpp
# with `pkg-config --static --cflags --libs illum` from PREFIX, and runs it.
# The compiler flags are the build's, so that a sanitized libillum is linked
# into a sanitized program.
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "failed (${rc}): ${command}\n${out}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

# The consumer prints "32x18, centre r g b" and exits 0 when that pixel is
# not the background.
function(check_app app)
  run(${app})
  if(NOT out MATCHES "^32x18, centre ")
    message(FATAL_ERROR "${app} printed an unexpected line:\n${out}")
  endif()
  message(STATUS "${app}: ${out}")
endfunction()

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE ${PREFIX})
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
  foreach(file include/illum/render.h include/illum/brdf/lambert.h ${LIBDIR}/cmake/illum/illumConfig.cmake
               ${LIBDIR}/cmake/illum/illumConfigVersion.cmake ${LIBDIR}/pkgconfig/illum.pc bin/illum)
    if(NOT EXISTS ${PREFIX}/${file})
      message(FATAL_ERROR "not installed: ${PREFIX}/${file}")
    endif()
  endforeach()
elseif(STEP STREQUAL "cmake")
  set(build ${WORK_DIR}/cmake-consumer)
  file(REMOVE_RECURSE ${build})
  # Only PREFIX: neither the package registry nor this build's tree may
  # stand in for the installed package.
  run(${CMAKE_COMMAND} -S ${CONSUMER} -B ${build} -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${PREFIX}
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
      "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
  string(FIND "${out}" "illum ${VERSION} from ${PREFIX}/" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "find_package(illum) did not find version ${VERSION} in ${PREFIX}:\n${out}")
  endif()
  run(${CMAKE_COMMAND} --build ${build})
  check_app(${build}/app)
elseif(STEP STREQUAL "pkg-config")
  set(ENV{PKG_CONFIG_PATH} ${PREFIX}/${LIBDIR}/pkgconfig)
  run(${PKG_CONFIG} --modversion illum)
  string(STRIP "${out}" version)
  if(NOT version STREQUAL VERSION)
    message(FATAL_ERROR "pkg-config says illum ${version}, the build is ${VERSION}")
  endif()
  execute_process(COMMAND ${PKG_CONFIG} --static --cflags --libs illum RESULT_VARIABLE rc
                  OUTPUT_VARIABLE flags ERROR_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config --static --cflags --libs illum failed:\n${flags}")
  endif()
  message(STATUS "pkg-config: ${flags}")
  separate_arguments(flags UNIX_COMMAND "${flags}")
  separate_arguments(cxx_flags UNIX_COMMAND "${CXX_FLAGS}")
  file(MAKE_DIRECTORY ${WORK_DIR})
  run(${CXX} ${cxx_flags} -std=c++20 ${CONSUMER}/main.cpp ${flags} -o ${WORK_DIR}/pkg-config-app)
  check_app(${WORK_DIR}/pkg-config-app)
else()
  message(FATAL_ERROR "STEP must be install, cmake or pkg-config, not '${STEP}'")
endif()
