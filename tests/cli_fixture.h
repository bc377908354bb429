#pragma once
// The raybundle binary as the end-to-end tests run it (cli_test.cpp,
// merge_test.cpp, mpi_test.cpp): its exit code and stderr, and a fresh
// output folder per test.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace rb_cli_test {

namespace fs = std::filesystem;

struct RunResult {
    int exitCode;
    std::string err;
};

/// `raybundle args`, started by `launcher` when given (mpirun and its flags).
inline RunResult runCli(const std::string& args, const std::string& launcher = "") {
    fs::path errFile = fs::temp_directory_path() / ("rb_cli_err_" + std::to_string(::getpid()));
    std::string cmd = (launcher.empty() ? "" : launcher + " ") + std::string(RB_CLI_PATH) + " " + args + " 2>" +
                      errFile.string() + " >/dev/null";
    int status = std::system(cmd.c_str());
    std::ifstream in(errFile);
    std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    fs::remove(errFile);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}

inline int lineCount(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

class CliTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir = fs::temp_directory_path() / ("rb_cli_" + std::to_string(::getpid()) + "_" +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }
    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    }
    /// Runs, expects exit 2 with a single error line containing every `needle`,
    /// and no file left in the output folder.
    void expectInputError(const std::string& args, std::initializer_list<std::string> needles) {
        size_t before = std::distance(fs::directory_iterator(dir), fs::directory_iterator{});
        RunResult r = runCli(args);
        EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "missing '" << n << "' in: " << r.err;
        size_t after = std::distance(fs::directory_iterator(dir), fs::directory_iterator{});
        EXPECT_EQ(before, after) << "a partial output was left in " << dir;
    }
    fs::path dir;
};

}  // namespace rb_cli_test
