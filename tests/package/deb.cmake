# The Debian package: `cpack -G DEB` in the build tree, its control fields read back (the
# libraries dpkg-shlibdeps found, the fonts and Mesa named), its files unpacked into a scratch
# root, and the unpacked shadelab renders figures of the gallery from the data beside it.
# cmake -DBUILD=<build tree> -DWORK=<scratch folder> -P deb.cmake
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
step(cpack -G DEB -B ${WORK}/cpack --config ${BUILD}/CPackConfig.cmake)
file(GLOB deb ${WORK}/cpack/shadelab_*.deb)
if(NOT deb)
    message(FATAL_ERROR "cpack wrote no .deb")
endif()
step(dpkg-deb -f ${deb} Package Version Depends)
message(STATUS "${last_output}")
foreach(dep "libc6 " "libstdc++6 " "libpng16-16 " fonts-noto-cjk)
    string(FIND "${last_output}" "${dep}" at)
    if(at EQUAL -1)
        message(FATAL_ERROR "the package does not depend on ${dep}: ${last_output}")
    endif()
endforeach()
step(dpkg-deb -x ${deb} ${WORK}/root)
foreach(f usr/bin/shadelab usr/share/shadelab/scenes/gallery/figures.json usr/share/man/man1/shadelab.1
          usr/include/shadelab/scene.h usr/lib/cmake/shadelab/shadelabConfig.cmake)
    if(NOT EXISTS ${WORK}/root/${f})
        message(FATAL_ERROR "the package has no /${f}")
    endif()
endforeach()
# Run from the unpacked tree (elsewhere than the source): it finds its data under ../share.
step(${WORK}/root/usr/bin/shadelab gallery -o ${WORK}/gallery --only 10-1,10-29)
foreach(f fig10-01.png fig10-29.png index.html)
    if(NOT EXISTS ${WORK}/gallery/${f})
        message(FATAL_ERROR "shadelab gallery from the package wrote no ${f}")
    endif()
endforeach()
# The worked example of a gallery of one's own, as installed: one slide of it.
step(${WORK}/root/usr/bin/shadelab gallery --scenes ${WORK}/root/usr/share/shadelab/examples/slides -o ${WORK}/slides --only 7-1)
if(NOT EXISTS ${WORK}/slides/fig7-01.png)
    message(FATAL_ERROR "shadelab gallery wrote no fig7-01.png from the installed examples/slides")
endif()
