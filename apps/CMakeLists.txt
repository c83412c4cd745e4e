add_executable(illum_cli illum_main.cpp)
set_target_properties(illum_cli PROPERTIES OUTPUT_NAME illum RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(illum_cli PRIVATE illum illum_warnings CLI11::CLI11)
