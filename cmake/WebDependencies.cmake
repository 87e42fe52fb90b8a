# The browser build's dependencies (make web; docs/web.md). Emscripten's sysroot has no Debian
# libraries, so the header-only ones are taken from Debian's headers through a folder of links
# (adding /usr/include itself would mix glibc's headers into the WebAssembly build), under the
# same target names as the native build's find_package gives; their implementations are compiled
# once in web/third_party.cpp. Images: PNG through stb_image and stb_image_write (libpng and
# libjpeg are compiled Debian libraries; JPEG is refused in the browser, src/io/texture_io.cpp).
set(SHADELAB_DEBIAN_INCLUDE /usr/include CACHE PATH "Where Debian's header-only libraries are (glm, nlohmann, fmt, stb, tinyobjloader, tinygltf)")
set(web_include ${CMAKE_BINARY_DIR}/debian-include)
file(MAKE_DIRECTORY ${web_include})
foreach(entry glm nlohmann fmt stb tiny_obj_loader.h tiny_gltf.h)
    if(NOT EXISTS ${SHADELAB_DEBIAN_INCLUDE}/${entry})
        message(FATAL_ERROR "make web: ${SHADELAB_DEBIAN_INCLUDE}/${entry} is missing (scripts/install-deps.sh installs it)")
    endif()
    file(CREATE_LINK ${SHADELAB_DEBIAN_INCLUDE}/${entry} ${web_include}/${entry} SYMBOLIC)
endforeach()

function(shadelab_web_headers name)
    add_library(${name} INTERFACE IMPORTED)
    set_target_properties(${name} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${web_include} ${ARGN})
endfunction()
shadelab_web_headers(glm::glm)
shadelab_web_headers(nlohmann_json::nlohmann_json)
shadelab_web_headers(fmt::fmt INTERFACE_COMPILE_DEFINITIONS FMT_HEADER_ONLY)
shadelab_web_headers(tinyobjloader::tinyobjloader)
# Without tinygltf's own image decoding: shadelab's glTF reader installs its own image callback
# (every file that includes tiny_gltf.h must agree on this).
shadelab_web_headers(TinyGLTF::TinyGLTF)
set_property(TARGET TinyGLTF::TinyGLTF PROPERTY INTERFACE_COMPILE_DEFINITIONS TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE)
shadelab_web_headers(PNG::PNG INTERFACE_COMPILE_DEFINITIONS SHADELAB_IMAGES_STB)
shadelab_web_headers(JPEG::JPEG)
add_library(Threads::Threads INTERFACE IMPORTED)  # single-threaded: no -pthread (docs/web.md)

# Every throw must reach its catch (emscripten's default turns throw into an abort).
add_compile_options(-fexceptions)
add_link_options(-fexceptions)
