# Man pages from the tools' own --help (help2man): shadelab(1), one page per subcommand
# (shadelab-render(1), …) and shadelab-view(1). Run as a script after the tools are built:
#   cmake -DHELP2MAN=… -DBIN=<folder of the tools> -DOUT=<folder> -DVERSION=… -DTOOLS="shadelab;shadelab-view"
#         -DSUBCOMMANDS="render;probe;…" -P ManPages.cmake
file(MAKE_DIRECTORY ${OUT})
function(page program output name)
    # The pages are English: the tools speak the language of LANGUAGE, LC_ALL, LC_MESSAGES or LANG
    # (docs/i18n.md), and a build machine set to Korean would give Korean pages under English names.
    execute_process(COMMAND ${CMAKE_COMMAND} -E env LANGUAGE=en LC_ALL=C.UTF-8 LC_MESSAGES=C.UTF-8 LANG=C.UTF-8
                            ${HELP2MAN} -N -L C.UTF-8 --version-string=${VERSION} "--name=${name}" -o ${output} ${program}
                    RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "help2man ${program}: ${err}")
    endif()
endfunction()
set(name_shadelab "the lighting and shading of the classic OpenGL chapter, exactly")
set(name_shadelab-view "the chapter's lighting and shading, live, with the probe under the mouse")
set(name_render "render a scene to a PNG image")
set(name_probe "explain one pixel: the illumination equation, term by term")
set(name_gallery "render a gallery of labelled figures (the chapter's, or your own slides) with a page")
set(name_check "read a scene and report plausible mistakes, without rendering")
set(name_export "write the OpenGL program that draws a scene, as C source that builds by itself")
set(name_bench "time the rendering of a scene, or a suite side by side with llvmpipe")
set(name_info "what this build and machine have: backends, SIMD targets, GL")
foreach(tool ${TOOLS})
    page(${BIN}/${tool} ${OUT}/${tool}.1 "${name_${tool}}")
endforeach()
# A subcommand's page: help2man runs a two-line wrapper that passes the subcommand on.
foreach(sub ${SUBCOMMANDS})
    set(wrapper ${OUT}/wrappers/shadelab-${sub})
    file(WRITE ${wrapper} "#!/bin/sh\nexec \"${BIN}/shadelab\" ${sub} \"$@\"\n")
    file(CHMOD ${wrapper} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
    page(${wrapper} ${OUT}/shadelab-${sub}.1 "${name_${sub}}")
endforeach()
file(REMOVE_RECURSE ${OUT}/wrappers)
