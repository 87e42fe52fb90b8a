#include <shadelab/data_dir.h>

#include <filesystem>
#include <system_error>

namespace shadelab::detail {

std::string findDataDir(const std::string& relative) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    const fs::path bin = exe.parent_path();
    for (const fs::path& share : {bin / "share" / "shadelab", bin.parent_path() / "share" / "shadelab"}) {
        const fs::path dir = share / relative;
        if (fs::is_directory(dir, ec)) return dir.string();
    }
    return {};
}

}  // namespace shadelab::detail
