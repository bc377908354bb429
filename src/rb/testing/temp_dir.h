#pragma once
// Test helper: a fresh temporary directory to write input files into (scenes, images).

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace rb::test {

class TempDir {
public:
    explicit TempDir(const std::string& tag) {
        static int counter = 0;
        m_dir = std::filesystem::temp_directory_path() /
                ("rb_test_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        std::filesystem::remove_all(m_dir);
        std::filesystem::create_directories(m_dir);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(m_dir, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    /// Writes `text` to dir/name and returns the full path.
    std::string write(const std::string& name, const std::string& text) const {
        const std::filesystem::path p = m_dir / name;
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string path(const std::string& name) const { return (m_dir / name).string(); }

private:
    std::filesystem::path m_dir;
};

}  // namespace rb::test
