# Fuzz targets (docs/fuzzing.md). Each target's entry point, LLVMFuzzerTestOneInput, is built
# two ways: with SHADELAB_FUZZ (clang), as a libFuzzer executable fuzz_NAME; in every build with
# tests, as fuzz_NAME_replay, which CTest runs on the target's seeds and on every input that
# once crashed it (fuzz/regressions/NAME/): the regression tests.
set(fuzz_names scene render grammar obj gltf ply stl texture)
set(fuzz_src_scene fuzz_scene.cpp)
set(fuzz_src_render fuzz_render.cpp)
set(fuzz_src_grammar fuzz_grammar.cpp)
foreach(f obj gltf ply stl texture)
    set(fuzz_src_${f} fuzz_models.cpp)
endforeach()
set(fuzz_format_obj 0)
set(fuzz_format_gltf 1)
set(fuzz_format_ply 2)
set(fuzz_format_stl 3)
set(fuzz_format_texture 4)
# Seeds: the repository's own files of each kind, and small ones under seeds/.
set(fuzz_seeds_scene ${PROJECT_SOURCE_DIR}/scenes)
set(fuzz_seeds_render ${PROJECT_SOURCE_DIR}/scenes)
set(fuzz_seeds_grammar ${CMAKE_CURRENT_SOURCE_DIR}/seeds/grammar)
set(fuzz_seeds_obj ${PROJECT_SOURCE_DIR}/scenes/models ${PROJECT_SOURCE_DIR}/scenes/gallery/models)
set(fuzz_seeds_gltf ${CMAKE_CURRENT_SOURCE_DIR}/seeds/gltf)
set(fuzz_seeds_ply ${CMAKE_CURRENT_SOURCE_DIR}/seeds/ply)
set(fuzz_seeds_stl ${CMAKE_CURRENT_SOURCE_DIR}/seeds/stl)
set(fuzz_seeds_texture ${CMAKE_CURRENT_SOURCE_DIR}/seeds/texture ${PROJECT_SOURCE_DIR}/scenes/textures)

function(shadelab_fuzz_executable target name)
    add_executable(${target} ${ARGN} ${fuzz_src_${name}})
    target_link_libraries(${target} PRIVATE shadelab::io shadelab::warnings)
    if(name STREQUAL "grammar")  # its scenes name the repository's models and textures
        target_compile_definitions(${target} PRIVATE SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endif()
    if(DEFINED fuzz_format_${name})
        target_compile_definitions(${target} PRIVATE SHADELAB_FUZZ_FORMAT=${fuzz_format_${name}})
    endif()
endfunction()

if(SHADELAB_FUZZ)
    add_custom_target(fuzz-all)
    add_library(fuzz_third_party OBJECT third_party.cpp)  # compiled once for all targets
    target_link_libraries(fuzz_third_party PRIVATE nlohmann_json::nlohmann_json)
    foreach(name ${fuzz_names})
        shadelab_fuzz_executable(fuzz_${name} ${name} $<TARGET_OBJECTS:fuzz_third_party>)
        target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
        set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
        add_dependencies(fuzz-all fuzz_${name})
        string(REPLACE ";" "\n" seed_lines "${fuzz_seeds_${name}}")
        file(WRITE ${CMAKE_BINARY_DIR}/fuzz/${name}.seeds "${seed_lines}\n${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}\n")
    endforeach()
endif()

if(SHADELAB_BUILD_TESTS AND NOT SHADELAB_FUZZ)
    foreach(name ${fuzz_names})
        shadelab_fuzz_executable(fuzz_${name}_replay ${name} replay_main.cpp)
        add_test(NAME Fuzz.${name}.SeedsAndRegressions
                 COMMAND fuzz_${name}_replay ${fuzz_seeds_${name}} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
        set_tests_properties(Fuzz.${name}.SeedsAndRegressions PROPERTIES LABELS unit TIMEOUT 120)  # a hang is a failure
    endforeach()
endif()
