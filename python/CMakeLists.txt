# The Python package `illum`: the extension illum._illum (pybind11, Debian
# pybind11-dev) over the same libillum, and python/illum/__init__.py. The
# build leaves both in ${PROJECT_BINARY_DIR}/python/illum/, so that
# PYTHONPATH=build/release/python imports it (tests/python/ do); `pip
# install .` (setup.py) builds the same target.
pybind11_add_module(illum_python MODULE NO_EXTRAS module.cpp images.cpp scene.cpp renderer.cpp)
set_target_properties(illum_python PROPERTIES
  OUTPUT_NAME _illum
  CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/illum)
target_include_directories(illum_python PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(illum_python PRIVATE illum illum_test_warnings)
add_custom_command(TARGET illum_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/illum/__init__.py
          ${PROJECT_BINARY_DIR}/python/illum/__init__.py)
