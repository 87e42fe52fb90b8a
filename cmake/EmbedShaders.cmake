# Turns GLSL files into one C++ source of raw string literals, so shaders stay real files in
# shaders/ and are embedded at build time. Run as:
#   cmake -DOUTPUT=out.cpp -DINPUTS="a.glsl|b.glsl" -P EmbedShaders.cmake
# Each file becomes `extern const char* const kGlsl_<stem>_<ext>` in namespace shadelab::gl.
string(REPLACE "|" ";" INPUTS "${INPUTS}")
set(body "// Generated from shaders/*.glsl by cmake/EmbedShaders.cmake; do not edit.\nnamespace shadelab::gl {\n")
foreach(file IN LISTS INPUTS)
    get_filename_component(name "${file}" NAME)
    string(MAKE_C_IDENTIFIER "${name}" id)
    file(READ "${file}" text)
    string(APPEND body "extern const char* const kGlsl_${id};\nconst char* const kGlsl_${id} = R\"glsl_src(${text})glsl_src\";\n")
endforeach()
string(APPEND body "}  // namespace shadelab::gl\n")
file(WRITE "${OUTPUT}.tmp" "${body}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
