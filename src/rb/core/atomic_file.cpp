#include "rb/core/atomic_file.h"

#include "rb/core/error.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace rb {

namespace fs = std::filesystem;

AtomicFileSet::AtomicFileSet() { m_holdSignals.emplace(m_signal); }

AtomicFileSet::~AtomicFileSet() {
    std::error_code ec;
    for (const auto& staged : m_staged) fs::remove(staged.first, ec);
    m_holdSignals.reset();
    if (const int signal = m_signal.load()) std::raise(signal);
}

void AtomicFileSet::stage(const std::string& path, const std::function<void(const std::string&)>& write) {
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
    m_staged.emplace_back(std::move(tmp), path);
}

void AtomicFileSet::commit() {
    while (!m_staged.empty()) {
        const auto [tmp, path] = m_staged.front();
        m_staged.erase(m_staged.begin());
        if (std::rename(tmp.c_str(), path.c_str()) != 0) {
            const int err = errno;
            std::error_code ec;
            fs::remove(tmp, ec);
            throw InputError(FileLoc{path}, std::string("cannot write output: ") + std::strerror(err));
        }
    }
}

void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write) {
    AtomicFileSet one;
    one.stage(path, write);
    one.commit();
}

void writeStreamAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                           AtomicFileSet* together) {
    const auto toFile = [&](const std::string& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        write(out);
        out.close();
        if (!out) throw InputError(FileLoc{path}, std::string("cannot write output: ") + std::strerror(errno));
    };
    if (together) together->stage(path, toFile);
    else writeAtomically(path, toFile);
}

void writeTextAtomically(const std::string& path, const std::string& text, AtomicFileSet* together) {
    writeStreamAtomically(path, [&](std::ostream& out) { out << text; }, together);
}

}  // namespace rb
