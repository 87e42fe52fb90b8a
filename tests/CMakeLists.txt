find_package(GTest REQUIRED)
include(GoogleTest)

# Each executable is one tier (see docs/testing.md); CTest labels select them.
# Extra CTest properties for one executable's tests: set SHADELAB_TEST_PROPERTIES_<name>.
function(shadelab_test name label)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE shadelab::io GTest::gtest_main shadelab::warnings)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_compile_definitions(${name} PRIVATE
        SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        $<$<TARGET_EXISTS:shadelab>:SHADELAB_BINARY="$<TARGET_FILE:shadelab>">
        SHADELAB_TESTS_WITH_GL=$<BOOL:${SHADELAB_WITH_GL}>
        SHADELAB_TESTS_WITH_EMBREE=$<BOOL:${SHADELAB_WITH_EMBREE}>)
    if(SHADELAB_TEST_WHOLE_${name})
        # One process for the whole executable (Mesa initialised once; each test its own context): 7 CPU-s
        # where a process per test case took 35.
        add_test(NAME ${name} COMMAND ${name})
        set_tests_properties(${name} PROPERTIES LABELS ${label} ${SHADELAB_TEST_PROPERTIES_${name}})
    else()
        gtest_discover_tests(${name} PROPERTIES LABELS ${label} ${SHADELAB_TEST_PROPERTIES_${name}} DISCOVERY_TIMEOUT 60)
    endif()
endfunction()

shadelab_test(unit_tests unit
    unit/terms_test.cpp
    unit/shapes_test.cpp
    unit/scene_json_test.cpp
    unit/obj_test.cpp
    unit/model_test.cpp
    unit/raster_test.cpp
    unit/microfacet_test.cpp
    unit/bsdf_test.cpp
    unit/fastmath_test.cpp
    unit/names_test.cpp
    unit/scene_document_test.cpp
    unit/texture_test.cpp
    unit/scene_check_test.cpp
    unit/i18n_test.cpp
    unit/supersample_test.cpp
    unit/tour_test.cpp)
target_link_libraries(unit_tests PRIVATE $<TARGET_NAME_IF_EXISTS:TBB::tbb> fmt::fmt)  # fastmath_test reads the kernel tables

# Shadow rays and the path tracer: through Embree, or without it (SHADELAB_WITH_EMBREE=OFF, the
# page's build) through src/render/bvh.cpp — the same tests either way.
shadelab_test(render_tests render
    render/analytic_sphere_test.cpp
    render/render_test.cpp
    render/probe_test.cpp
    render/fastpath_test.cpp
    render/bvh_test.cpp
    render/occlusion_test.cpp
    render/shadow_test.cpp
    render/pathtrace_test.cpp)
target_link_libraries(render_tests PRIVATE $<TARGET_NAME_IF_EXISTS:TBB::tbb>  # the tests read the renderer's internal frame
                                           shadelab::backends)  # Renderer::render, which supersamples

if(SHADELAB_WITH_GL)
    set(SHADELAB_TEST_WHOLE_gl_tests ON)
    shadelab_test(gl_tests gl
        gl/parity_test.cpp
        gl/shader_function_test.cpp
        gl/shadow_map_test.cpp)
    target_link_libraries(gl_tests PRIVATE shadelab::backends)
    if(TARGET shadelab_gallery)
        # `shadelab export`: each program compiled with the system's cc, run headless, compared.
        shadelab_test(export_tests export
            gl/export_test.cpp)
        target_link_libraries(export_tests PRIVATE shadelab::backends shadelab::gallery PkgConfig::STB fmt::fmt)
    endif()
endif()

# Third-party models (scripts/fetch-test-models.sh fills the cache; `make test` runs it).
set(SHADELAB_MODELS ${PROJECT_SOURCE_DIR}/.cache/models CACHE PATH "the test-model cache (scripts/fetch-test-models.sh)")
set(SHADELAB_TEST_PROPERTIES_model_tests ENVIRONMENT SHADELAB_MODELS=${SHADELAB_MODELS})
shadelab_test(model_tests models
    models/models_test.cpp)

if(TARGET shadelab AND TARGET shadelab_gallery)
    # The gallery is rendered once per test run (the fixture Gallery.Render), and every gallery test
    # reads it: one render of the figures (a path-traced panel among them), not one per test.
    set(gallery_dir ${CMAKE_CURRENT_BINARY_DIR}/gallery-fixture)
    add_test(NAME Gallery.Render COMMAND shadelab gallery -o ${gallery_dir} --scenes ${PROJECT_SOURCE_DIR}/scenes/gallery --panels)
    set_tests_properties(Gallery.Render PROPERTIES LABELS gallery FIXTURES_SETUP gallery_render)
    set(SHADELAB_TEST_PROPERTIES_gallery_tests FIXTURES_REQUIRED gallery_render ENVIRONMENT SHADELAB_GALLERY_DIR=${gallery_dir})
    shadelab_test(gallery_tests gallery
        gallery/gallery_test.cpp)
    target_link_libraries(gallery_tests PRIVATE shadelab::gallery PkgConfig::STB PkgConfig::PANGOCAIRO)  # the canvas, for the glyph test
    # Every panel's reproduce-it command, run as printed (two at a time), writes the panel's bytes.
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    add_test(NAME Gallery.PanelCommandsReproduceThePanels
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gallery/panel_commands.py ${gallery_dir})
    set_tests_properties(Gallery.PanelCommandsReproduceThePanels PROPERTIES LABELS gallery FIXTURES_REQUIRED gallery_render
                         PROCESSORS 2 TIMEOUT 300)
    # index.html in headless Chromium: every image decodes (skips without Chromium unless
    # SHADELAB_REQUIRE_BROWSER is set; .ci/run installs Chromium and sets it).
    add_test(NAME Gallery.BrowserDecodesEveryImage
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gallery/browser_check.sh $<TARGET_FILE:shadelab> ${PROJECT_SOURCE_DIR})
    set_tests_properties(Gallery.BrowserDecodesEveryImage PROPERTIES LABELS gallery SKIP_RETURN_CODE 77)
    # Without a font that has Hangul: the default leaves the Korean out with a warning,
    # --language ko fails naming the font to install.
    add_test(NAME Gallery.WithoutAKoreanFont
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gallery/no_korean_font.sh $<TARGET_FILE:shadelab> ${PROJECT_SOURCE_DIR})
    set_tests_properties(Gallery.WithoutAKoreanFont PROPERTIES LABELS gallery SKIP_RETURN_CODE 77)
endif()

if(TARGET shadelab)
    shadelab_test(cli_tests cli
        cli/cli_test.cpp)
    add_dependencies(cli_tests shadelab)
    target_link_libraries(cli_tests PRIVATE PkgConfig::STB)

    # probe --json validates against docs/probe.schema.json (Debian's python3-jsonschema).
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    add_test(NAME ProbeJson.ValidatesAgainstSchema
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/validate_probe.py $<TARGET_FILE:shadelab> ${PROJECT_SOURCE_DIR})
    set_tests_properties(ProbeJson.ValidatesAgainstSchema PROPERTIES LABELS cli)
endif()

# The catalogue and the chapter's terms (docs/i18n.md): po/ko.po covers every string the sources
# mark, with the msgids' arguments; no Korean text uses a form i18n/glossary.json avoids; the
# glossary's page is printed from the current glossary.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME I18n.CatalogueCoversTheSources COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/i18n/check_catalogue.py ${PROJECT_SOURCE_DIR})
add_test(NAME I18n.TheChaptersTermsEverywhere COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/i18n/check_terms.py ${PROJECT_SOURCE_DIR})
add_test(NAME I18n.GlossaryPageIsCurrent
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DPYTHON=${Python3_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/i18n/glossary_current.cmake)
set_tests_properties(I18n.CatalogueCoversTheSources I18n.TheChaptersTermsEverywhere I18n.GlossaryPageIsCurrent PROPERTIES LABELS i18n)

# Every command of the Korean pages (README.ko.md, docs/ko/) runs as printed, the viewer's under Xvfb.
if(TARGET shadelab)
    add_test(NAME Docs.KoreanCommandsRunAsPrinted
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_commands.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                     $<BOOL:${SHADELAB_WITH_GL}>)
    set_tests_properties(Docs.KoreanCommandsRunAsPrinted PROPERTIES LABELS docs TIMEOUT 900)
endif()

# shadelab-view under Xvfb (skips without Xvfb unless SHADELAB_REQUIRE_VIEWER is set; .ci/run sets it).
if(SHADELAB_BUILD_VIEWER AND TARGET shadelab)
    add_executable(view_tests view/view_test.cpp)
    target_link_libraries(view_tests PRIVATE GTest::gtest GTest::gmock nlohmann_json::nlohmann_json PkgConfig::STB shadelab::warnings)
    target_include_directories(view_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_compile_definitions(view_tests PRIVATE SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  SHADELAB_BINARY="$<TARGET_FILE:shadelab>"
                                                  SHADELAB_VIEW_BINARY="$<TARGET_FILE:shadelab-view>"
                                                  SHADELAB_TESTS_WITH_GALLERY=$<TARGET_EXISTS:shadelab_gallery>)
    add_dependencies(view_tests shadelab shadelab-view)
    # Alone: two of them drive the window with real input (xdotool), whose timing a loaded machine
    # (the gallery's path-traced panel, the GL tests) upset.
    gtest_discover_tests(view_tests PROPERTIES LABELS view RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
endif()

# The browser build (make web) driven in headless Chromium by playwright-core, checked against the
# native CLI (skips without the web build unless SHADELAB_REQUIRE_WEB is set; make test-web).
if(TARGET shadelab)
    set(SHADELAB_WEB_SITE ${PROJECT_SOURCE_DIR}/build-web/site CACHE PATH "The browser build's page (make web) that tests/web drives")
    set(SHADELAB_NODE_MODULES ${PROJECT_SOURCE_DIR}/.cache/node/node_modules CACHE PATH "Where playwright-core is (make web)")
    add_executable(web_tests web/web_test.cpp)
    target_link_libraries(web_tests PRIVATE GTest::gtest nlohmann_json::nlohmann_json PkgConfig::STB shadelab::warnings)
    target_include_directories(web_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_compile_definitions(web_tests PRIVATE SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SHADELAB_BINARY="$<TARGET_FILE:shadelab>"
                                                 SHADELAB_WEB_SITE="${SHADELAB_WEB_SITE}" SHADELAB_NODE_MODULES="${SHADELAB_NODE_MODULES}"
                                                 SHADELAB_TESTS_WITH_GL=$<BOOL:${SHADELAB_WITH_GL}>)
    add_dependencies(web_tests shadelab)
    if(TARGET shadelab-view)  # the tour's steps in the page against the native viewer's
        target_compile_definitions(web_tests PRIVATE SHADELAB_VIEW_BINARY="$<TARGET_FILE:shadelab-view>")
        add_dependencies(web_tests shadelab-view)
    endif()
    # One run of the page for all its checks (the driver takes about a minute).
    add_test(NAME Web.ThePageInChromium COMMAND web_tests)
    set_tests_properties(Web.ThePageInChromium PROPERTIES LABELS web SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)
endif()

# The installed package, built against from a separate tree (examples/; docs/building.md).
if(PROJECT_IS_TOP_LEVEL AND NOT SHADELAB_SANITIZE)  # an instrumented library needs an instrumented program
    add_test(NAME Package.InstalledExampleBuildsAndRuns
             COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR} -DCXX=${CMAKE_CXX_COMPILER}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package-test -P ${CMAKE_CURRENT_SOURCE_DIR}/package/install_and_build.cmake)
    set_tests_properties(Package.InstalledExampleBuildsAndRuns PROPERTIES LABELS package TIMEOUT 600)
    find_program(DPKG_DEB dpkg-deb)
    if(DPKG_DEB AND TARGET shadelab AND TARGET shadelab_gallery)
        add_test(NAME Package.DebUnpacksAndRendersTheGallery
                 COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/deb-test
                         -P ${CMAKE_CURRENT_SOURCE_DIR}/package/deb.cmake)
        set_tests_properties(Package.DebUnpacksAndRendersTheGallery PROPERTIES LABELS package TIMEOUT 600)
    endif()
endif()
