// shadelab/error.h — the errors shadelab reports to people.
//
// InputError: the user's input is wrong (scene file, mesh file, --set, option values); the CLI
// exits 2. IoError: something else failed (writing the output); the CLI exits 1. Both carry a
// complete, one-line message: where (file:line:column, key path) and what was expected.
#pragma once

#include <stdexcept>
#include <string>

namespace shadelab {

class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class IoError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A frame given up because its RenderOptions::cancel became true (the viewer's stale work):
/// nothing anyone is told about.
class Cancelled : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace shadelab
