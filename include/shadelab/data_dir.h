// Where the tools find the data they read at run time (the demo scenes, the gallery's figures):
// share/shadelab beside the executable's folder once installed (<prefix>/bin/../share/shadelab),
// or inside it in a build tree (<build>/share/shadelab, a link CMake makes to the source's
// scenes). No source path is compiled into the binaries.
#pragma once

#include <string>

namespace shadelab::detail {

/// The folder `relative` (e.g. "scenes/gallery") under the first share/shadelab that has it;
/// empty when none does.
std::string findDataDir(const std::string& relative);

}  // namespace shadelab::detail
