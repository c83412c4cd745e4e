# A program built against an installed illum, as its users would build one.
cmake_minimum_required(VERSION 3.25)
project(illum_consumer LANGUAGES CXX)
find_package(illum REQUIRED)
message(STATUS "illum ${illum_VERSION} from ${illum_DIR}")
add_executable(app main.cpp)
target_link_libraries(app illum::illum)
