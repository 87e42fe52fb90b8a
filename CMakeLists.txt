cmake_minimum_required(VERSION 3.25)
project(shadelab VERSION 0.2.0 DESCRIPTION "Lighting and shading, exactly" LANGUAGES CXX)

# C++20 comes from the targets (target_compile_features); a project that includes this one with
# add_subdirectory keeps its own build type and flags.
if(PROJECT_IS_TOP_LEVEL)
    set(CMAKE_CXX_EXTENSIONS OFF)
    set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
    if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
        set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
    endif()
endif()

# What to build (docs/building.md). The libraries always; the tools, by default, only at the top.
option(SHADELAB_WITH_GL "Build the OpenGL backends (gl, gl-fixed; needs libepoxy)" ON)
# The CPU renderer's accelerators; without all three shadelab::core needs only GLM.
option(SHADELAB_WITH_TBB "The CPU renderer's worker pool on oneTBB (OFF: every loop on the calling thread)" ON)
option(SHADELAB_WITH_HIGHWAY "The CPU renderer's SIMD kernels through Google Highway (OFF: the scalar reference alone)" ON)
option(SHADELAB_WITH_EMBREE "Shadow rays and the path tracer through Embree 3 (OFF: through the library's own BVH)" ON)
option(SHADELAB_BUILD_CLI "Build the shadelab command-line tool (needs CLI11)" ${PROJECT_IS_TOP_LEVEL})
option(SHADELAB_BUILD_GALLERY "Build shadelab::gallery, the chapter's figures (needs pango and cairo)" ${PROJECT_IS_TOP_LEVEL})
option(SHADELAB_BUILD_VIEWER "Build shadelab-view (needs GLFW 3 and Dear ImGui, and the GL backends)" ${PROJECT_IS_TOP_LEVEL})
option(SHADELAB_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(SHADELAB_BUILD_SHARED "Also build libshadelab.so: core, io and backends in one shared library (shadelab::shared)"
       ${PROJECT_IS_TOP_LEVEL})
option(SHADELAB_WERROR "Treat warnings as errors" OFF)
option(SHADELAB_WCONVERSION "Warn about implicit conversions that may change a value (-Wconversion -Wsign-conversion)" OFF)
set(SHADELAB_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (make test-asan)")
option(SHADELAB_FUZZ "Build the libFuzzer targets fuzz/fuzz_* (clang; make fuzz)" OFF)

if(EMSCRIPTEN)
    # The browser build (make web, docs/web.md): the libraries and the viewer's page, nothing else;
    # single-threaded, so none of the CPU renderer's accelerators.
    foreach(o SHADELAB_WITH_TBB SHADELAB_WITH_HIGHWAY SHADELAB_WITH_EMBREE SHADELAB_BUILD_CLI SHADELAB_BUILD_GALLERY
              SHADELAB_BUILD_TESTS SHADELAB_BUILD_SHARED)
        set(${o} OFF CACHE BOOL "" FORCE)
    endforeach()
endif()

if(SHADELAB_SANITIZE)
    add_compile_options(-fsanitize=${SHADELAB_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=${SHADELAB_SANITIZE})
endif()
if(SHADELAB_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        message(FATAL_ERROR "SHADELAB_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
if(EMSCRIPTEN)
    include(cmake/WebDependencies.cmake)
else()
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
if(SHADELAB_WITH_TBB)
    find_package(TBB REQUIRED)
endif()
if(SHADELAB_WITH_HIGHWAY)
    find_package(hwy REQUIRED)
endif()
if(SHADELAB_WITH_EMBREE)
    find_package(embree 3 REQUIRED)
endif()
find_package(nlohmann_json 3.11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
if(SHADELAB_BUILD_CLI OR SHADELAB_BUILD_VIEWER)
    find_package(CLI11 REQUIRED)
endif()
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
if(SHADELAB_WITH_GL)
    pkg_check_modules(EPOXY IMPORTED_TARGET epoxy)
    if(NOT EPOXY_FOUND)
        message(WARNING "libepoxy not found: building without the OpenGL backends (scripts/install-deps.sh installs it)")
        set(SHADELAB_WITH_GL OFF)
    endif()
endif()
endif()  # EMSCRIPTEN

# Warnings live in an interface target, not in global flags.
add_library(shadelab_warnings INTERFACE)
add_library(shadelab::warnings ALIAS shadelab_warnings)
target_compile_options(shadelab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
    $<$<BOOL:${SHADELAB_WCONVERSION}>:-Wconversion -Wsign-conversion>
    $<$<BOOL:${SHADELAB_WERROR}>:-Werror>)

# shadelab::core — the chapter's equations, shapes, scene model, CPU rasterizer. No I/O.
add_library(shadelab_core STATIC
    src/core/light.cpp
    src/core/material.cpp
    src/core/shade.cpp
    src/core/microfacet.cpp
    src/core/bsdf.cpp
    src/core/camera.cpp
    src/core/texture.cpp
    src/geometry/mesh.cpp
    src/geometry/shapes.cpp
    src/geometry/teapot.cpp
    src/raster/clip.cpp
    src/raster/setup.cpp
    src/render/frame.cpp
    src/render/kernels_ref.cpp
    $<$<BOOL:${SHADELAB_WITH_HIGHWAY}>:src/render/kernels_simd.cpp>
    src/render/render.cpp
    src/render/probe.cpp
    src/render/occlusion.cpp
    src/render/bvh.cpp
    src/render/pathtrace.cpp
    src/render/supersample.cpp
    src/util/buffer.cpp
    src/util/parallel.cpp
    src/core/i18n.cpp
)
add_library(shadelab::core ALIAS shadelab_core)
# The message catalogue (po/ko.po, docs/i18n.md): msgfmt checks and compiles it, and the .mo is
# embedded in the library, so Korean needs no installed locale or data file (the page too).
find_program(SHADELAB_MSGFMT msgfmt)
if(NOT SHADELAB_MSGFMT)
    message(FATAL_ERROR "msgfmt not found (Debian package gettext; scripts/install-deps.sh installs it): it compiles po/ko.po")
endif()
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/generated)
set(SHADELAB_CATALOGUE ${CMAKE_BINARY_DIR}/generated/catalogue_ko.cpp)
add_custom_command(OUTPUT ${SHADELAB_CATALOGUE}
    COMMAND ${SHADELAB_MSGFMT} --check -o ${CMAKE_BINARY_DIR}/generated/ko.mo ${PROJECT_SOURCE_DIR}/po/ko.po
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_BINARY_DIR}/generated/ko.mo -DOUTPUT=${SHADELAB_CATALOGUE}
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedCatalogue.cmake
    VERBATIM
    DEPENDS ${PROJECT_SOURCE_DIR}/po/ko.po ${PROJECT_SOURCE_DIR}/cmake/EmbedCatalogue.cmake
    COMMENT "Compiling po/ko.po")
target_sources(shadelab_core PRIVATE ${SHADELAB_CATALOGUE})
target_include_directories(shadelab_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                         PRIVATE ${PROJECT_SOURCE_DIR}/src)
# GLM is a system include so its headers don't trip our warnings.
target_link_libraries(shadelab_core PUBLIC glm::glm Threads::Threads
                                    PRIVATE $<$<BOOL:${SHADELAB_WITH_TBB}>:TBB::tbb> $<$<BOOL:${SHADELAB_WITH_HIGHWAY}>:hwy::hwy>
                                            $<$<BOOL:${SHADELAB_WITH_EMBREE}>:embree> $<BUILD_INTERFACE:shadelab::warnings>)
# Public: the internal headers the tests read (util/parallel.h) depend on them too.
target_compile_definitions(shadelab_core PUBLIC SHADELAB_WITH_TBB=$<BOOL:${SHADELAB_WITH_TBB}>
                                                 SHADELAB_WITH_HIGHWAY=$<BOOL:${SHADELAB_WITH_HIGHWAY}>
                                                 SHADELAB_WITH_EMBREE=$<BOOL:${SHADELAB_WITH_EMBREE}>)
target_compile_features(shadelab_core PUBLIC cxx_std_20)
target_compile_definitions(shadelab_core PUBLIC GLM_ENABLE_EXPERIMENTAL)
# Every path computes coverage, depth, weights and colours with the same float operations in the
# same order (the SIMD kernels mirror the scalar reference): no implicit fused multiply-adds.
target_compile_options(shadelab_core PRIVATE -ffp-contract=off)
# The SIMD kernels: Highway compiles src/render/kernels_simd.cpp once per x86 target (AVX-512,
# AVX2, SSE4, and a scalar fallback) and picks one at run time.
set_source_files_properties(src/render/kernels_simd.cpp PROPERTIES COMPILE_DEFINITIONS "HWY_DISABLED_TARGETS=HWY_SSSE3")
# Instrumented builds: the kernels (one file, four SIMD targets of deeply inlined code) take tens
# of minutes to compile with debug information and a sanitizer; they build without debug
# information (sanitized still, under SHADELAB_SANITIZE), and without instrumentation for
# fuzzing, whose targets are the readers.
if(SHADELAB_SANITIZE OR SHADELAB_FUZZ)
    set_property(SOURCE src/render/kernels_simd.cpp APPEND PROPERTY COMPILE_OPTIONS -g0)
endif()
if(SHADELAB_FUZZ)
    # Not ASan or UBSan (their instrumentation of the kernels takes too long to compile), but
    # libFuzzer's coverage: it guides the grammar target into the SIMD paths.
    set_property(SOURCE src/render/kernels_simd.cpp APPEND PROPERTY COMPILE_OPTIONS -fno-sanitize=address,undefined)
endif()

# shadelab::io — scene JSON (line:column errors), models (OBJ/MTL, glTF, PLY, STL), PNG.
add_library(shadelab_io STATIC
    src/io/json_locate.cpp
    src/io/json_reader.cpp
    src/io/scene_json.cpp
    src/io/scene_check.cpp
    src/io/probe_text.cpp
    src/io/obj.cpp
    src/io/model.cpp
    src/io/gltf.cpp
    src/io/gltf_validate.cpp
    src/io/ply.cpp
    src/io/stl.cpp
    src/io/texture_io.cpp
    src/io/png.cpp
    src/io/probe_json.cpp
    src/io/scene_document.cpp
    src/io/tour.cpp
    src/util/data_dir.cpp
)
add_library(shadelab::io ALIAS shadelab_io)
if(EMSCRIPTEN)
    target_sources(shadelab_io PRIVATE web/third_party.cpp)
endif()
target_include_directories(shadelab_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                       PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shadelab_io PUBLIC shadelab::core nlohmann_json::nlohmann_json
                                  PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF PNG::PNG JPEG::JPEG fmt::fmt
                                          $<BUILD_INTERFACE:shadelab::warnings>)

# shadelab::backends — the renderers behind --backend: cpu, and with GL, gl and gl-fixed.
set(SHADELAB_SHADERS ${PROJECT_SOURCE_DIR}/shaders/common.glsl ${PROJECT_SOURCE_DIR}/shaders/lighting.glsl
    ${PROJECT_SOURCE_DIR}/shaders/reflection.glsl ${PROJECT_SOURCE_DIR}/shaders/shade.vert
    ${PROJECT_SOURCE_DIR}/shaders/shade.frag ${PROJECT_SOURCE_DIR}/shaders/shadow.vert
    ${PROJECT_SOURCE_DIR}/shaders/shadow.frag)
add_library(shadelab_backends STATIC src/render/backend.cpp)
add_library(shadelab::backends ALIAS shadelab_backends)
target_include_directories(shadelab_backends PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shadelab_backends PUBLIC shadelab::core PRIVATE fmt::fmt $<BUILD_INTERFACE:shadelab::warnings>)
if(SHADELAB_WITH_GL)
    # Shaders are real files in shaders/, embedded as string literals at build time.
    set(embedded ${CMAKE_BINARY_DIR}/generated/shaders_embedded.cpp)
    string(REPLACE ";" "|" shader_list "${SHADELAB_SHADERS}")
    add_custom_command(OUTPUT ${embedded}
        COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${embedded}" "-DINPUTS=${shader_list}"
                -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
        VERBATIM
        DEPENDS ${SHADELAB_SHADERS} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
        COMMENT "Embedding shaders/*.glsl")
    target_sources(shadelab_backends PRIVATE src/gl/context.cpp src/gl/program.cpp src/gl/backend_gl.cpp
                                             src/gl/shadow_maps.cpp src/gl/export_program.cpp $<$<NOT:$<BOOL:${EMSCRIPTEN}>>:src/gl/backend_gl_fixed.cpp> ${embedded})
    target_compile_definitions(shadelab_backends PUBLIC SHADELAB_WITH_GL)
    if(NOT EMSCRIPTEN)  # the browser's WebGL 2 comes with emscripten's link options (cmake/WebPage.cmake)
        target_link_libraries(shadelab_backends PUBLIC PkgConfig::EPOXY)
    endif()
endif()

# shadelab::shared — the same three libraries as one shared library, libshadelab.so, from the same
# objects (compiled position-independent for it; calls within a library stay direct).
if(SHADELAB_BUILD_SHARED)
    set_target_properties(shadelab_core shadelab_io shadelab_backends PROPERTIES POSITION_INDEPENDENT_CODE ON)
    foreach(t shadelab_core shadelab_io shadelab_backends)
        target_compile_options(${t} PRIVATE -fno-semantic-interposition)
    endforeach()
    add_library(shadelab_shared SHARED $<TARGET_OBJECTS:shadelab_core> $<TARGET_OBJECTS:shadelab_io>
                                       $<TARGET_OBJECTS:shadelab_backends>)
    add_library(shadelab::shared ALIAS shadelab_shared)
    set_target_properties(shadelab_shared PROPERTIES OUTPUT_NAME shadelab EXPORT_NAME shared VERSION ${PROJECT_VERSION}
                                                     SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
    target_include_directories(shadelab_shared PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_compile_features(shadelab_shared PUBLIC cxx_std_20)
    target_compile_definitions(shadelab_shared PUBLIC GLM_ENABLE_EXPERIMENTAL SHADELAB_WITH_TBB=$<BOOL:${SHADELAB_WITH_TBB}>
                                                      SHADELAB_WITH_HIGHWAY=$<BOOL:${SHADELAB_WITH_HIGHWAY}>
                                                      SHADELAB_WITH_EMBREE=$<BOOL:${SHADELAB_WITH_EMBREE}>
                                                      $<$<BOOL:${SHADELAB_WITH_GL}>:SHADELAB_WITH_GL>)
    target_link_libraries(shadelab_shared PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads
        PRIVATE fmt::fmt $<TARGET_NAME_IF_EXISTS:TBB::tbb> $<TARGET_NAME_IF_EXISTS:hwy::hwy> $<TARGET_NAME_IF_EXISTS:embree>
                tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF PNG::PNG JPEG::JPEG $<TARGET_NAME_IF_EXISTS:PkgConfig::EPOXY>)
endif()

# shadelab::gallery — the chapter's figures: panels, plots and captions (cairo + pango). Figures
# 10-5 and others are path traced and shadowed, and their checks are of Embree's rays.
if(SHADELAB_BUILD_GALLERY AND NOT SHADELAB_WITH_EMBREE)
    message(WARNING "SHADELAB_BUILD_GALLERY needs SHADELAB_WITH_EMBREE (path-traced and shadowed figures): building without the gallery")
    set(SHADELAB_BUILD_GALLERY OFF)
endif()
if(SHADELAB_BUILD_GALLERY)
    pkg_check_modules(PANGOCAIRO REQUIRED IMPORTED_TARGET pangocairo)
    add_library(shadelab_gallery STATIC src/gallery/canvas.cpp src/gallery/gallery.cpp src/gallery/manifest.cpp
                src/gallery/plots.cpp src/gallery/profile.cpp src/gallery/diagrams.cpp src/gallery/page.cpp
                src/gallery/tour_page.cpp)
    add_library(shadelab::gallery ALIAS shadelab_gallery)
    target_include_directories(shadelab_gallery PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(shadelab_gallery PUBLIC shadelab::io shadelab::backends
                                           PRIVATE PkgConfig::PANGOCAIRO fmt::fmt shadelab::warnings)
    target_compile_definitions(shadelab_gallery PUBLIC SHADELAB_WITH_GALLERY)
endif()

# The data the tools read at run time (the demo and gallery scenes) is found beside the
# executable: <bin>/../share/shadelab once installed, <build>/share/shadelab (a link to the
# source tree's) in a build tree; no source path is compiled in.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/shadelab)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scenes ${CMAKE_BINARY_DIR}/share/shadelab/scenes SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/tours ${CMAKE_BINARY_DIR}/share/shadelab/tours SYMBOLIC)

# The command-line tool: build/shadelab
if(SHADELAB_BUILD_CLI)
    add_executable(shadelab
        apps/cli/main.cpp
        apps/cli/cmd_render.cpp
        apps/cli/cmd_bench.cpp
        apps/cli/cmd_info.cpp
        apps/cli/cmd_probe.cpp
        apps/cli/cmd_check.cpp
        apps/cli/cmd_export.cpp
        apps/common/cli_words.cpp
        $<$<BOOL:${SHADELAB_BUILD_GALLERY}>:apps/cli/cmd_gallery.cpp>
    )
    # The tools see the installed headers (include/shadelab) and their own, never src/.
    target_include_directories(shadelab PRIVATE ${PROJECT_SOURCE_DIR}/apps/cli ${PROJECT_SOURCE_DIR}/apps/common)
    target_link_libraries(shadelab PRIVATE shadelab::io shadelab::backends $<TARGET_NAME_IF_EXISTS:shadelab::gallery>
                                           CLI11::CLI11 fmt::fmt shadelab::warnings)
    target_compile_definitions(shadelab PRIVATE SHADELAB_VERSION="${PROJECT_VERSION}")
    set_target_properties(shadelab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

# The interactive viewer: build/shadelab-view (GLFW 3 + Dear ImGui over the renderers), or in the
# browser build the page (cmake/WebPage.cmake). Its parts (docs/viewer.md), for both:
set(SHADELAB_VIEW_SOURCES apps/view/app.cpp apps/view/panels.cpp apps/view/scene_panels.cpp apps/view/script.cpp apps/view/panes.cpp
                          apps/view/input.cpp apps/view/fonts.cpp apps/view/presets.cpp apps/view/text.cpp
                          apps/view/tour.cpp apps/view/code.cpp)
if(EMSCRIPTEN)
    include(cmake/WebPage.cmake)
elseif(SHADELAB_BUILD_VIEWER AND SHADELAB_WITH_GL)
    find_package(glfw3 3.3 QUIET)
    pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
    if(glfw3_FOUND AND IMGUI_FOUND)
        add_executable(shadelab-view apps/view/main.cpp ${SHADELAB_VIEW_SOURCES} apps/common/cli_words.cpp)
        target_link_libraries(shadelab-view PRIVATE shadelab::io shadelab::backends $<TARGET_NAME_IF_EXISTS:shadelab::gallery>
                                                    PkgConfig::IMGUI glfw PkgConfig::EPOXY CLI11::CLI11 fmt::fmt ${CMAKE_DL_LIBS}
                                                    shadelab::warnings)
        target_include_directories(shadelab-view PRIVATE ${PROJECT_SOURCE_DIR}/apps/common)
        set_target_properties(shadelab-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
    else()
        message(WARNING "GLFW 3 or Dear ImGui not found: building without shadelab-view (scripts/install-deps.sh installs them)")
        set(SHADELAB_BUILD_VIEWER OFF)
    endif()
else()
    set(SHADELAB_BUILD_VIEWER OFF)
endif()

if(EMSCRIPTEN)
    return()  # the page is the browser build's only product: no package, no tests (tests/web drives it)
endif()

# The package: `cmake --install build --prefix P` puts the headers, the libraries, the tools, the
# data they read and shadelabConfig.cmake + shadelab.pc under P; find_package(shadelab 0.2)
# then gives shadelab::core, shadelab::io and shadelab::backends (docs/building.md).
include(CMakePackageConfigHelpers)
set_target_properties(shadelab_core PROPERTIES EXPORT_NAME core)
set_target_properties(shadelab_io PROPERTIES EXPORT_NAME io)
set_target_properties(shadelab_backends PROPERTIES EXPORT_NAME backends)
set(SHADELAB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/shadelab)
set(SHADELAB_EXPORTED shadelab_core shadelab_io shadelab_backends)
if(TARGET shadelab_shared)
    list(APPEND SHADELAB_EXPORTED shadelab_shared)
endif()
if(SHADELAB_WITH_GL)
    # shadelab::gl: what a program that draws with the GL backends links (they are in backends).
    add_library(shadelab_gl INTERFACE)
    add_library(shadelab::gl ALIAS shadelab_gl)
    target_link_libraries(shadelab_gl INTERFACE shadelab_backends)
    set_target_properties(shadelab_gl PROPERTIES EXPORT_NAME gl)
    list(APPEND SHADELAB_EXPORTED shadelab_gl)
endif()
install(TARGETS ${SHADELAB_EXPORTED} EXPORT shadelabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/shadelab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT shadelabTargets NAMESPACE shadelab:: DESTINATION ${SHADELAB_CMAKE_DIR})
configure_package_config_file(cmake/shadelabConfig.cmake.in ${CMAKE_BINARY_DIR}/shadelabConfig.cmake
                              INSTALL_DESTINATION ${SHADELAB_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/shadelabConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/shadelabConfig.cmake ${CMAKE_BINARY_DIR}/shadelabConfigVersion.cmake
        DESTINATION ${SHADELAB_CMAKE_DIR})
set(SHADELAB_PC_REQUIRES "fmt tinyobjloader libpng libjpeg")
set(SHADELAB_PC_LIBS "-lpthread")
if(SHADELAB_WITH_TBB)
    string(APPEND SHADELAB_PC_REQUIRES " tbb")
endif()
if(SHADELAB_WITH_HIGHWAY)
    string(APPEND SHADELAB_PC_REQUIRES " libhwy")
endif()
if(SHADELAB_WITH_EMBREE)
    string(PREPEND SHADELAB_PC_LIBS "-lembree3 ")
endif()
if(SHADELAB_WITH_GL)
    string(APPEND SHADELAB_PC_REQUIRES " epoxy")
endif()
# Relocatable: the prefix is found from the .pc file's own folder (pkg-config's pcfiledir).
file(RELATIVE_PATH SHADELAB_PC_UP /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" SHADELAB_PC_UP "${SHADELAB_PC_UP}")
configure_file(cmake/shadelab.pc.in ${CMAKE_BINARY_DIR}/shadelab.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/shadelab.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
set(SHADELAB_TOOLS "")
foreach(tool shadelab shadelab-view)
    if(TARGET ${tool})
        install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
        list(APPEND SHADELAB_TOOLS ${tool})
    endif()
endforeach()
if(SHADELAB_TOOLS)
    install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shadelab/scenes)
    install(DIRECTORY tours/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shadelab/tours)
    install(DIRECTORY shaders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shadelab/shaders)  # for reading: the tools embed them
    # A gallery of one's own, worked: `shadelab gallery --scenes <datadir>/shadelab/examples/slides`.
    install(DIRECTORY examples/slides DESTINATION ${CMAKE_INSTALL_DATADIR}/shadelab/examples)
    install(DIRECTORY examples/tour DESTINATION ${CMAKE_INSTALL_DATADIR}/shadelab/examples)  # a tour of one's own (docs/tour.md)
    install(DIRECTORY examples/export DESTINATION ${CMAKE_INSTALL_DATADIR}/shadelab/examples)  # the scene docs/export.md exports
    # Man pages from each tool's --help (help2man; scripts/install-deps.sh installs it).
    find_program(HELP2MAN help2man)
    if(HELP2MAN AND NOT SHADELAB_SANITIZE AND NOT SHADELAB_FUZZ)  # instrumented tools: no pages
        set(subcommands render probe check export bench info)
        if(TARGET shadelab_gallery)
            list(APPEND subcommands gallery)
        endif()
        if(NOT TARGET shadelab)
            set(subcommands "")
        endif()
        set(man_dir ${CMAKE_BINARY_DIR}/man)
        set(man_pages "")
        foreach(t ${SHADELAB_TOOLS})
            list(APPEND man_pages ${man_dir}/${t}.1)
        endforeach()
        foreach(sub ${subcommands})
            list(APPEND man_pages ${man_dir}/shadelab-${sub}.1)
        endforeach()
        add_custom_command(OUTPUT ${man_pages}
            COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${HELP2MAN} -DBIN=${CMAKE_BINARY_DIR} -DOUT=${man_dir}
                    -DVERSION=${PROJECT_VERSION} "-DTOOLS=${SHADELAB_TOOLS}" "-DSUBCOMMANDS=${subcommands}"
                    -P ${PROJECT_SOURCE_DIR}/cmake/ManPages.cmake
            DEPENDS ${SHADELAB_TOOLS} ${PROJECT_SOURCE_DIR}/cmake/ManPages.cmake
            COMMENT "Man pages from --help" VERBATIM)
        add_custom_target(shadelab_man ALL DEPENDS ${man_pages})
        install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
    else()
        message(STATUS "help2man not found: no man pages (scripts/install-deps.sh installs it)")
    endif()
endif()

# A Debian package of the install (`cpack -G DEB` in the build tree, or `make deb`): the tools,
# the data, the man pages, the libraries and the CMake package, under /usr; dpkg-shlibdeps
# works out the libraries it depends on, and what it reads at run time (fonts, Mesa) is named.
set(CPACK_PACKAGE_NAME shadelab)
set(CPACK_PACKAGE_VENDOR shadelab)
set(CPACK_PACKAGE_CONTACT "shadelab <shadelab@users.noreply.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "the lighting and shading of the classic OpenGL chapter, exactly")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core, fonts-noto-cjk")
if(SHADELAB_WITH_GL)
    # libepoxy opens libEGL and libGL at run time (dpkg-shlibdeps cannot see them), and aborts
    # the process when they are not there; Mesa's EGL and its drivers (llvmpipe) do the drawing.
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", libegl1, libgl1, libegl-mesa0, libgl1-mesa-dri")
endif()
include(CPack)

if(SHADELAB_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
