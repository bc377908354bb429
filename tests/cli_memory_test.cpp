// Bounded resources through the CLI: a render that would not fit in memory
// is refused before anything large is allocated (core/memory.h), with one
// line that names what takes the room and the limit it exceeds.

#include "cli_fixture.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

using namespace rb_cli_test;

namespace {

TEST_F(CliTest, AnImageTooLargeForMemoryIsRefusedWithWhatTakesTheRoom) {
    // 16384² × 64 item-buffer samples of 40 B: 640 GiB.
    expectInputError("render cornell --resolution 16384x16384 --eye-samples 64 -q -o " + (dir / "a.exr").string(),
                     {"item buffer", "available to this process"});
}

TEST_F(CliTest, MaxMemoryRefusesARenderThatWouldExceedIt) {
    // The Cornell box at 512², 10k patches: about 210 MiB, most of it the item buffer.
    expectInputError("render cornell --max-memory 0.05 -q -o " + (dir / "a.exr").string(),
                     {"cornell", "the render needs about", "item buffer", "--max-memory allows"});
    expectInputError("render cornell --max-memory nan -q -o " + (dir / "a.exr").string(), {"--max-memory", "nan"});
    RunResult fits = runCli("render cornell --max-memory 4 --iterations 1 --resolution 32x32 -q -o " +
                            (dir / "b.exr").string());
    EXPECT_EQ(fits.exitCode, 0) << fits.err;
}

TEST_F(CliTest, CoincidentTrianglesAreRefusedForTheirDepthComplexity) {
    // Every global line crosses all 10,000 triangles: the exact engine would
    // keep 10,000 fragments per line, over 100 GiB for one direction.
    std::ofstream obj(dir / "stack.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (int i = 0; i < 10000; ++i) obj << "f 1 2 3\n";
    obj.close();
    expectInputError("render " + (dir / "stack.obj").string() + " -q -o " + (dir / "a.exr").string(),
                     {"stack.obj", "visibility map", "fragments"});
    // The path tracer keeps nothing per line and renders it.
    RunResult path = runCli("render " + (dir / "stack.obj").string() +
                            " --method path --spp 1 --resolution 16x16 -q -o " + (dir / "p.exr").string());
    EXPECT_EQ(path.exitCode, 0) << path.err;
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RB_ADDRESS_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define RB_ADDRESS_SANITIZER 1
#endif

TEST_F(CliTest, AnAddressSpaceLimitIsTheMemoryAvailable) {
#ifdef RB_ADDRESS_SANITIZER
    GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space for its shadow: ulimit -v kills it";
#endif
    // ulimit -v caps the address space; 2048² × 16 samples needs about 3 GiB.
    const std::string cmd = "ulimit -v 1500000 && " + std::string(RB_CLI_PATH) +
                            " render cornell --resolution 2048x2048 -q -o " + (dir / "a.exr").string() + " 2>" +
                            (dir / "err.txt").string();
    const int status = std::system(("sh -c '" + cmd + "'").c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    std::ifstream in(dir / "err.txt");
    const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(lineCount(err), 1) << err;
    EXPECT_NE(err.find("available to this process"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir / "a.exr"));
}

}  // namespace
