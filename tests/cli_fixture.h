#pragma once
// The CLI tests' shared fixture: runs the raybundle binary with a command
// line, captures stderr and the exit code, and checks the one-line error
// form every input error takes (exit code 2, nothing left behind).

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace rb::test {

namespace fs = std::filesystem;

struct RunResult {
    int exitCode;
    std::string err;
};

inline RunResult runCli(const std::string& args) {
    fs::path errFile = fs::temp_directory_path() / ("rb_cli_err_" + std::to_string(::getpid()));
    std::string cmd = std::string(RB_CLI_PATH) + " " + args + " 2>" + errFile.string() + " >/dev/null";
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

}  // namespace rb::test
