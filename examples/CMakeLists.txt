# Builds hello.cpp against an installed shadelab:
#   cmake --install build --prefix /tmp/shadelab
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=/tmp/shadelab && cmake --build build-example
#   build-example/hello    # writes hello.png and explains its centre pixel
cmake_minimum_required(VERSION 3.25)
project(shadelab_example LANGUAGES CXX)
find_package(shadelab 0.2 REQUIRED)
add_executable(hello hello.cpp)
target_link_libraries(hello PRIVATE shadelab::backends shadelab::io)
