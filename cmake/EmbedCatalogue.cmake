# Turns the .mo file msgfmt made from po/ko.po into one C++ source, so the catalogue is part of
# shadelab::core (src/core/i18n.cpp reads it; no installed locale or data file is needed).
# Run as:
#   cmake -DINPUT=ko.mo -DOUTPUT=catalogue_ko.cpp -P EmbedCatalogue.cmake
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" length)
math(EXPR size "${length} / 2")
# Sixteen bytes a line.
string(REGEX REPLACE "([0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f])" "\\1\n" hex "${hex}")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
file(WRITE "${OUTPUT}.tmp"
    "// Generated from po/ko.po (msgfmt, then cmake/EmbedCatalogue.cmake); do not edit.\n"
    "#include <cstddef>\n"
    "namespace shadelab::i18n::detail {\n"
    "extern const unsigned char kCatalogueKo[];\n"
    "extern const std::size_t kCatalogueKoSize;\n"
    "const unsigned char kCatalogueKo[] = {\n${bytes}0};\n"
    "const std::size_t kCatalogueKoSize = ${size};\n"
    "}  // namespace shadelab::i18n::detail\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
