#include "rb/core/atomic_file.h"

#include "rb/core/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace rb {

void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write) {
    namespace fs = std::filesystem;
    fs::path target(path);
    fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError(FileLoc{path}, "cannot write output: folder '" + dir.string() + "' does not exist");
    if (fs::is_directory(target, ec))
        throw InputError(FileLoc{path}, "cannot write output: it is a folder");
    // The pid keeps two processes writing the same target from sharing a temporary.
    std::string tmp = (dir / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
    {
        std::ofstream probe(tmp, std::ios::binary);
        if (!probe)
            throw InputError(FileLoc{path}, std::string("cannot write output: ") + std::strerror(errno));
    }
    try {
        write(tmp);
    } catch (...) {
        fs::remove(tmp, ec);
        throw;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        int err = errno;
        fs::remove(tmp, ec);
        throw InputError(FileLoc{path}, std::string("cannot write output: ") + std::strerror(err));
    }
}

}  // namespace rb
