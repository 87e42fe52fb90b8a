# The installed package, used as another project would: `cmake --install` into a fresh prefix,
# examples/ configured against it with find_package(shadelab 0.2) in a build tree of its own,
# built, and run (it renders a scene and checks that the probe equals the rendered pixel).
# cmake -DBUILD=<build tree> -DSOURCE=<source tree> -DWORK=<scratch folder> -DCXX=<compiler> -P install_and_build.cmake
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
step(${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
set(expected include/shadelab/scene.h lib/cmake/shadelab/shadelabConfig.cmake lib/cmake/shadelab/shadelabConfigVersion.cmake
    lib/pkgconfig/shadelab.pc)
if(EXISTS ${WORK}/prefix/bin/shadelab)  # the tools come with the data they read and their man pages
    list(APPEND expected share/shadelab/scenes/gallery/figures.json share/shadelab/shaders/lighting.glsl
         share/man/man1/shadelab.1 share/man/man1/shadelab-render.1)
endif()
foreach(f ${expected})
    if(NOT EXISTS ${WORK}/prefix/${f})
        message(FATAL_ERROR "the install has no ${f}")
    endif()
endforeach()
step(${CMAKE_COMMAND} -S ${SOURCE}/examples -B ${WORK}/build -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release)
step(${CMAKE_COMMAND} --build ${WORK}/build)
step(${WORK}/build/hello)
message(STATUS "${last_output}")
if(EXISTS ${WORK}/prefix/lib/libshadelab.so)
    if(NOT EXISTS ${WORK}/build/hello-shared)
        message(FATAL_ERROR "the package has libshadelab.so but no shadelab::shared")
    endif()
    file(RENAME ${WORK}/hello.png ${WORK}/hello-static.png)
    step(${WORK}/build/hello-shared)
    file(READ ${WORK}/hello.png a HEX)
    file(READ ${WORK}/hello-static.png b HEX)
    if(NOT a STREQUAL b)
        message(FATAL_ERROR "hello-shared's image differs from hello's")
    endif()
endif()
if(NOT last_output MATCHES "ruby" OR NOT EXISTS ${WORK}/hello.png)
    message(FATAL_ERROR "hello did not render its sphere: ${last_output}")
endif()
# The same program through shadelab.pc (relocatable: found from the .pc file's own folder).
set(ENV{PKG_CONFIG_PATH} ${WORK}/prefix/lib/pkgconfig)
execute_process(COMMAND pkg-config --cflags --libs --static shadelab OUTPUT_VARIABLE flags RESULT_VARIABLE rc
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config does not know shadelab")
endif()
separate_arguments(flags UNIX_COMMAND "${flags}")
step(${CXX} -std=c++20 -O1 ${SOURCE}/examples/hello.cpp ${flags} -o ${WORK}/hello-pc)
step(${WORK}/hello-pc)
