# The browser build's page (make web; docs/web.md): shadelab-view's App on a WebGL 2 canvas,
# built into <build>/site: index.html, shadelab.js, shadelab.wasm and shadelab.data (the page's
# file system: the scenes, the tours, the fonts, the drawn figures, mounted at /share/shadelab).
set(SHADELAB_IMGUI_SOURCE "" CACHE PATH "Dear ImGui's source tree (Debian's source package imgui; scripts/install-deps.sh web fetches it)")
set(SHADELAB_NATIVE_BUILD "" CACHE PATH "A native build folder: its shadelab draws the figures that have no scene")
if(NOT EXISTS ${SHADELAB_IMGUI_SOURCE}/imgui.cpp)
    message(FATAL_ERROR "make web: no Dear ImGui source in '${SHADELAB_IMGUI_SOURCE}' (scripts/install-deps.sh web fetches it)")
endif()
find_program(PYFTSUBSET pyftsubset REQUIRED)  # Debian's fonttools

set(site ${CMAKE_BINARY_DIR}/site)
set(stage ${CMAKE_BINARY_DIR}/stage)
set(latin_font /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf)
set(cjk_font /usr/share/fonts/opentype/noto/NotoSansCJK-Regular.ttc)

# The fonts: the glyphs the native viewer asks of DejaVu Sans (apps/view/fonts.cpp's FontAtlas::build:
# Latin-1, Greek, punctuation, super- and subscripts, arrows, maths, shapes, and U+FFFD: without it
# ImGui's fallback glyph would be '?', and every question mark would read as a missing glyph), and of Noto Sans
# CJK KR every character of the catalogue (po/ko.po: all the Korean the viewer can say, which is
# what its atlas asks for) and of the gallery's manifest (the figures' Korean titles, captions,
# labels and what to look for in them).
set(latin_ranges U+0020-00FF,U+0370-03FF,U+2000-206F,U+2070-209F,U+2190-21FF,U+2200-22FF,U+25A0-25FF,U+FFFD)
file(GLOB tour_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tours/*.json)
set(korean_sources ${PROJECT_SOURCE_DIR}/po/ko.po ${PROJECT_SOURCE_DIR}/scenes/gallery/figures.json ${tour_files})
# DejaVu also gets every character of the catalogue and the manifest that it has (a symbol such
# as the subscript ᵢ outside the ranges above: the viewer's atlas asks for it, and Noto CJK lacks it).
add_custom_command(OUTPUT ${stage}/fonts/latin.ttf
    COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/fonts
    COMMAND ${CMAKE_COMMAND} -E cat ${korean_sources} > ${CMAKE_BINARY_DIR}/latin-text.txt
    COMMAND ${PYFTSUBSET} ${latin_font} --unicodes=${latin_ranges} --text-file=${CMAKE_BINARY_DIR}/latin-text.txt
            --output-file=${stage}/fonts/latin.ttf
    DEPENDS ${latin_font} ${korean_sources} COMMENT "Subsetting DejaVu Sans for the page")
add_custom_command(OUTPUT ${stage}/fonts/korean.otf
    COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/fonts
    COMMAND ${CMAKE_COMMAND} -E cat ${korean_sources} > ${CMAKE_BINARY_DIR}/korean-text.txt
    COMMAND ${PYFTSUBSET} ${cjk_font} --font-number=1 --text-file=${CMAKE_BINARY_DIR}/korean-text.txt
            --output-file=${stage}/fonts/korean.otf
    DEPENDS ${cjk_font} ${korean_sources} COMMENT "Subsetting Noto Sans CJK KR for the page")

# The scenes, as they are.
file(GLOB_RECURSE scene_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*)
add_custom_command(OUTPUT ${stage}/scenes.stamp
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}/scenes
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/scenes ${stage}/scenes
    COMMAND ${CMAKE_COMMAND} -E touch ${stage}/scenes.stamp
    DEPENDS ${scene_files} COMMENT "Copying the scenes for the page" VERBATIM)
# The tours (docs/tour.md): ?tour=chapter10.
add_custom_command(OUTPUT ${stage}/tours.stamp
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}/tours
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/tours ${stage}/tours
    COMMAND ${CMAKE_COMMAND} -E touch ${stage}/tours.stamp
    DEPENDS ${tour_files} COMMENT "Copying the tours for the page" VERBATIM)
set(page_data ${stage}/fonts/latin.ttf ${stage}/fonts/korean.otf ${stage}/scenes.stamp ${stage}/tours.stamp)

# The figures without a scene (diagrams and plots, drawn with cairo), drawn by the native gallery
# now: the page shows them as the desktop viewer does.
if(SHADELAB_NATIVE_BUILD AND EXISTS ${SHADELAB_NATIVE_BUILD}/shadelab)
    file(READ ${PROJECT_SOURCE_DIR}/scenes/gallery/figures.json manifest)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/gallery/figures.json)
    string(JSON count LENGTH "${manifest}" figures)
    math(EXPR last "${count} - 1")
    set(drawn "")
    foreach(i RANGE ${last})
        string(JSON scene ERROR_VARIABLE none GET "${manifest}" figures ${i} scene)
        if(none)
            string(JSON n LENGTH "${manifest}" figures ${i} numbers)
            math(EXPR nl "${n} - 1")
            foreach(k RANGE ${nl})
                string(JSON number GET "${manifest}" figures ${i} numbers ${k})
                list(APPEND drawn ${number})
            endforeach()
        endif()
    endforeach()
    string(REPLACE ";" "," drawn "${drawn}")
    add_custom_command(OUTPUT ${stage}/drawings.stamp
        COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}/drawings
        COMMAND ${SHADELAB_NATIVE_BUILD}/shadelab gallery -o ${stage}/drawings --only ${drawn}
                --scenes ${PROJECT_SOURCE_DIR}/scenes/gallery
        COMMAND ${CMAKE_COMMAND} -E touch ${stage}/drawings.stamp
        DEPENDS ${PROJECT_SOURCE_DIR}/scenes/gallery/figures.json ${SHADELAB_NATIVE_BUILD}/shadelab
        COMMENT "Drawing figures ${drawn} for the page" VERBATIM)
    list(APPEND page_data ${stage}/drawings.stamp)
else()
    set(drawn "")
    message(STATUS "No SHADELAB_NATIVE_BUILD: the page will say the drawn figures are not in it")
endif()
add_custom_target(shadelab_page_data DEPENDS ${page_data})

set(preload "SHELL:--preload-file ${stage}/scenes@/share/shadelab/scenes" "SHELL:--preload-file ${stage}/fonts@/share/shadelab/fonts"
            "SHELL:--preload-file ${stage}/tours@/share/shadelab/tours")
if(drawn)
    list(APPEND preload "SHELL:--preload-file ${stage}/drawings@/share/shadelab/drawings")
endif()

set(imgui ${SHADELAB_IMGUI_SOURCE})
add_executable(shadelab_page apps/view/main_web.cpp ${SHADELAB_VIEW_SOURCES} src/gallery/manifest.cpp
               ${imgui}/imgui.cpp ${imgui}/imgui_draw.cpp ${imgui}/imgui_widgets.cpp ${imgui}/imgui_tables.cpp
               ${imgui}/backends/imgui_impl_glfw.cpp ${imgui}/backends/imgui_impl_opengl3.cpp)
target_include_directories(shadelab_page PRIVATE ${PROJECT_SOURCE_DIR}/apps/view ${PROJECT_SOURCE_DIR}/apps/common)
# The gallery's manifest reader is the library's own code, compiled here without the gallery
# (cairo): it alone sees src/.
set_source_files_properties(src/gallery/manifest.cpp PROPERTIES INCLUDE_DIRECTORIES ${PROJECT_SOURCE_DIR}/src)
target_include_directories(shadelab_page SYSTEM PRIVATE ${imgui})
target_link_libraries(shadelab_page PRIVATE shadelab::io shadelab::backends fmt::fmt)
add_dependencies(shadelab_page shadelab_page_data)
target_link_options(shadelab_page PRIVATE -sUSE_WEBGL2=1 -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2 -sUSE_GLFW=3
                    -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2GB -sEXPORTED_RUNTIME_METHODS=UTF8ToString,FS,ccall
                    ${preload})
set_target_properties(shadelab_page PROPERTIES OUTPUT_NAME shadelab SUFFIX .js RUNTIME_OUTPUT_DIRECTORY ${site}
                                               LINK_DEPENDS "${page_data}")
add_custom_command(OUTPUT ${site}/index.html
    COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/web/index.html ${site}/index.html
    DEPENDS ${PROJECT_SOURCE_DIR}/web/index.html VERBATIM)
add_custom_target(shadelab_page_html ALL DEPENDS ${site}/index.html)
