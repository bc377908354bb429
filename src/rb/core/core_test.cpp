#include "rb/core/atomic_file.h"
#include "rb/core/error.h"
#include "rb/core/frame.h"
#include "rb/core/memory.h"
#include "rb/core/stop_signals.h"
#include "rb/testing/temp_dir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace rb {

TEST(InputError, MessageNamesFileLineAndColumn) {
    InputError e(FileLoc{"scenes/a.json", 14, 9}, "/materials/2/reflectance: 1.3 is above 1");
    EXPECT_STREQ(e.what(), "scenes/a.json:14:9: error: /materials/2/reflectance: 1.3 is above 1");
    EXPECT_EQ(e.loc().line, 14);
    InputError noLine(FileLoc{"x.obj"}, "bad");
    EXPECT_STREQ(noLine.what(), "x.obj: error: bad");
}

TEST(Frame, IsOrthonormalForAnyNormal) {
    for (Vec3 n : {Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1, 0, 0), normalize(Vec3(1, -2, 3)),
                   normalize(Vec3(0, 1e-4f, -1))}) {
        Frame f(n);
        EXPECT_NEAR(dot(f.s, f.t), 0, 1e-5);
        EXPECT_NEAR(dot(f.s, f.n), 0, 1e-5);
        EXPECT_NEAR(dot(f.t, f.n), 0, 1e-5);
        EXPECT_NEAR(length(f.s), 1, 1e-5);
        EXPECT_NEAR(length(f.t), 1, 1e-5);
        Vec3 v = normalize(Vec3(0.3f, -0.5f, 0.8f));
        Vec3 back = f.toWorld(f.toLocal(v));
        EXPECT_NEAR(length(back - v), 0, 1e-5);
    }
}

TEST(WriteAtomically, LeavesNoFileWhenWriterThrows) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / "rb_atomic_test";
    fs::create_directories(dir);
    std::string target = (dir / "out.txt").string();
    fs::remove(target);
    EXPECT_THROW(writeAtomically(target, [](const std::string&) { throw InputError("boom"); }), InputError);
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(fs::is_empty(dir));
    writeAtomically(target, [](const std::string& tmp) { std::ofstream(tmp) << "ok"; });
    EXPECT_TRUE(fs::exists(target));
    fs::remove_all(dir);
}

// Outputs of one command appear together: when a later one fails, the
// earlier one staged with it does not appear either, and no temporary stays.
TEST(AtomicFileSet, AFailedOutputKeepsTheOthersFromAppearing) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / "rb_atomic_set_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string a = (dir / "a.exr").string(), b = (dir / "b.png").string();
    EXPECT_THROW(
        {
            AtomicFileSet set;
            writeTextAtomically(a, "image", &set);
            set.stage(b, [](const std::string&) { throw InputError("disk full"); });
            set.commit();
        },
        InputError);
    EXPECT_TRUE(fs::is_empty(dir));
    {
        AtomicFileSet set;
        writeTextAtomically(a, "image", &set);
        writeTextAtomically(b, "png", &set);
        EXPECT_FALSE(fs::exists(a)) << "nothing appears before commit";
        set.commit();
    }
    EXPECT_TRUE(fs::exists(a));
    EXPECT_TRUE(fs::exists(b));
    fs::remove_all(dir);
}

// A stop signal that comes while an output is written is held until the
// output is renamed (or removed, when its writer fails); only then does it
// act, so it never leaves a temporary or a half-written target.
namespace {
/// A folder of a fixed name, not test::TempDir's per-process one: a death
/// test's child process runs the test's body again and must find the same folder.
std::filesystem::path freshFolder(const char* name) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}
std::string contents(const std::filesystem::path& file) {
    std::ifstream in(file);
    return std::string(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST(AtomicFileSetDeathTest, ASignalWhileWritingActsOnlyAfterTheRename) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    namespace fs = std::filesystem;
    const fs::path dir = freshFolder("rb_atomic_signal_test");
    const std::string target = (dir / "out.exr").string();
    EXPECT_EXIT(
        {
            std::signal(SIGTERM, SIG_DFL);
            writeAtomically(target, [](const std::string& tmp) {
                std::raise(SIGTERM);
                std::ofstream(tmp) << "whole";
            });
            std::_Exit(0);  // not reached: the held signal ends the process first
        },
        testing::KilledBySignal(SIGTERM), "");
    EXPECT_EQ(contents(target), "whole");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "a temporary stayed";
    fs::remove_all(dir);
}

// The writer fails after the signal: the temporary goes, then the signal acts.
// (Each death test has a folder of its own: the child process runs the test's
// body again up to its death statement.)
TEST(AtomicFileSetDeathTest, ASignalWhileAWriteFailsActsOnlyAfterTheTemporaryIsRemoved) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    namespace fs = std::filesystem;
    const fs::path dir = freshFolder("rb_atomic_signal_failed_test");
    EXPECT_EXIT(
        {
            std::signal(SIGINT, SIG_DFL);
            writeAtomically((dir / "failed.png").string(), [](const std::string& tmp) {
                std::ofstream(tmp) << "half";
                std::raise(SIGINT);
                throw InputError("disk full");
            });
            std::_Exit(0);
        },
        testing::KilledBySignal(SIGINT), "");
    EXPECT_TRUE(fs::is_empty(dir)) << "a temporary stayed";
    fs::remove_all(dir);
}

// Inside a catch of its own (the render loop's InterruptGuard), the held
// signal reaches that catch when the outputs are in place, not before.
TEST(AtomicFileSet, ASignalWhileWritingReachesTheCatchAroundItAfterTheRename) {
    const test::TempDir dir("atomic_catch");
    const std::string target = dir.path("out.exr");
    std::atomic<int> seen{0};
    {
        const StopSignalCatch outer(seen);
        writeAtomically(target, [&](const std::string& tmp) {
            std::raise(SIGINT);
            EXPECT_EQ(seen.load(), 0) << "held while the output is written";
            std::ofstream(tmp) << "whole";
        });
        EXPECT_EQ(seen.load(), SIGINT);
        EXPECT_EQ(contents(target), "whole");
    }
}

TEST(WriteAtomically, MissingFolderIsAnInputError) {
    try {
        writeAtomically("/nonexistent-folder-rb/out.exr", [](const std::string&) {});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.loc().file, "/nonexistent-folder-rb/out.exr");
    }
}

}  // namespace rb

TEST(Memory, EstimateNamesItsPartsLargestFirstAndShortfallOnlyWhenOver) {
    EXPECT_EQ(rb::formatBytes(512), "512 B");
    EXPECT_EQ(rb::formatBytes(3.5 * 1024 * 1024), "3.5 MiB");
    EXPECT_EQ(rb::formatBytes(2.0 * 1024 * 1024 * 1024), "2.0 GiB");
    rb::MemoryEstimate m;
    m.add("small", 1024);
    m.add("large", 4 * 1024 * 1024);
    EXPECT_DOUBLE_EQ(m.total(), 1024 + 4 * 1024 * 1024);
    EXPECT_EQ(m.describe(), "4.0 MiB: large 4.0 MiB, small 1.0 KiB");
    EXPECT_EQ(rb::memoryShortfall(m, 8 * 1024 * 1024, "allowed", "it"), "");
    EXPECT_EQ(rb::memoryShortfall(m, 1024 * 1024, "allowed", "it"),
              "it needs about 4.0 MiB: large 4.0 MiB, small 1.0 KiB; more than the 1.0 MiB allowed");
    EXPECT_DOUBLE_EQ(rb::memoryLimitBytes(2), 2.0 * 1024 * 1024 * 1024);
    // This process has some memory left, and /proc says how much.
    EXPECT_GT(rb::availableMemoryBytes(), 1024.0 * 1024);
    EXPECT_TRUE(std::isfinite(rb::memoryLimitBytes(0)));
}
