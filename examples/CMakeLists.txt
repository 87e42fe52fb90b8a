# Builds hello.cpp against an installed shadelab:
#   cmake --install build --prefix /tmp/shadelab
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=/tmp/shadelab && cmake --build build-example
#   build-example/hello    # writes hello.png and explains its centre pixel (hello-shared: the same on libshadelab.so)
cmake_minimum_required(VERSION 3.25)
project(shadelab_example LANGUAGES CXX)
find_package(shadelab 0.2 REQUIRED)
add_executable(hello hello.cpp)
target_link_libraries(hello PRIVATE shadelab::backends shadelab::io)
# The same program on the shared library, libshadelab.so, where the package has it.
if(TARGET shadelab::shared)
    add_executable(hello-shared hello.cpp)
    target_link_libraries(hello-shared PRIVATE shadelab::shared)
endif()
