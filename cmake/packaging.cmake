# Installing libillum, its public headers and the illum command line, with
# the two ways a program finds an installed library: find_package(illum)
# (illumConfig.cmake, target illum::illum) and pkg-config (illum.pc). Both are
# relocatable: they locate the prefix from where they were installed, so
# `cmake --install build --prefix anywhere` works (tests/package/ does that).
include(CMakePackageConfigHelpers)

set(ILLUM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/illum)
get_target_property(ILLUM_LIBRARY_TYPE illum TYPE)

install(TARGETS illum EXPORT illumTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/illum
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(TARGETS illum_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(EXPORT illumTargets NAMESPACE illum:: DESTINATION ${ILLUM_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/illumConfig.cmake.in
  ${PROJECT_BINARY_DIR}/illumConfig.cmake
  INSTALL_DESTINATION ${ILLUM_CMAKE_DIR})
# Before 1.0 a minor version may break the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/illumConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/illumConfig.cmake ${PROJECT_BINARY_DIR}/illumConfigVersion.cmake
  DESTINATION ${ILLUM_CMAKE_DIR})

# The .pc file finds the prefix from its own folder (${pcfiledir}), as the
# CMake package does, unless the install folders were given as absolute paths.
file(RELATIVE_PATH ILLUM_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" ILLUM_PC_TO_PREFIX "${ILLUM_PC_TO_PREFIX}")
foreach(dir LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
    set(ILLUM_PC_${dir} "${CMAKE_INSTALL_${dir}}")
  else()
    set(ILLUM_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
  endif()
endforeach()
# A static archive leaves its own dependencies to the program that links it:
# `pkg-config --static` adds them.
if(ILLUM_LIBRARY_TYPE STREQUAL "STATIC_LIBRARY")
  # meshoptimizer installs no .pc file: its library is named directly.
  set(ILLUM_PC_PRIVATE "Requires.private: stb tinyobjloader tinygltf draco libpng OpenEXR\nLibs.private: -lmeshoptimizer -pthread")
else()
  set(ILLUM_PC_PRIVATE "")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/illum.pc.in ${PROJECT_BINARY_DIR}/illum.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/illum.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
