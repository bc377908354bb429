// The CLI as a user meets it: bad input gives one line naming the file, line
// and field, exit code 2, and leaves no output behind.

#include "cli_fixture.h"

#include "rb/image/image_io.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

using namespace rb_cli_test;

namespace {

TEST_F(CliTest, UnknownSceneFileIsOneLineWithExitCode2) {
    expectInputError("render " + (dir / "missing.json").string() + " -q -o " + (dir / "a.exr").string(),
                     {"missing.json"});
}

TEST_F(CliTest, MalformedJsonNamesLineAndColumn) {
    std::string scene = write("bad.json", "{\n  \"camera\": {\n    \"position\": [0, 0, ]\n  }\n}\n");
    expectInputError("render " + scene + " -q -o " + (dir / "a.exr").string(), {"bad.json:3:"});
}

TEST_F(CliTest, NanTimeIsRejected) {
    expectInputError("render furnace --time nan -q -o " + (dir / "a.exr").string(), {"--time", "nan"});
}

TEST_F(CliTest, NegativeIterationsAreRejected) {
    expectInputError("render furnace --iterations -5 -q -o " + (dir / "a.exr").string(), {"--iterations"});
}

TEST_F(CliTest, UnknownMethodListsTheMethods) {
    expectInputError("render furnace --method raytrace -q -o " + (dir / "a.exr").string(), {"raytrace", "bundle", "path"});
}

TEST_F(CliTest, UnknownFlagIsExitCode2) {
    RunResult r = runCli("render furnace --frobnicate 3");
    EXPECT_EQ(r.exitCode, 2) << r.err;
}

TEST_F(CliTest, UnwritableOutputFolderFailsBeforeRendering) {
    expectInputError("render furnace -q -o " + (dir / "no" / "such" / "folder.exr").string(), {"folder.exr", "does not exist"});
}

TEST_F(CliTest, BadResolutionIsRejected) {
    expectInputError("render furnace --resolution 12xq -q -o " + (dir / "a.exr").string(), {"--resolution"});
}

TEST_F(CliTest, UnknownBuiltinSceneListsTheBuiltins) {
    expectInputError("render cornel -q -o " + (dir / "a.exr").string(), {"cornel", "cornell"});
}

TEST_F(CliTest, CompareOfMissingImageNamesIt) {
    expectInputError("compare " + (dir / "x.exr").string() + " " + (dir / "y.exr").string(), {"x.exr"});
}

TEST_F(CliTest, RenderWritesExrAndPngAndSameSeedReproduces) {
    std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string(), p = (dir / "a.png").string();
    std::string common = " --method path --spp 2 --resolution 16x16 -q --seed 7 ";
    ASSERT_EQ(runCli("render furnace" + common + "-o " + a + " --png " + p).exitCode, 0);
    ASSERT_EQ(runCli("render furnace" + common + "-o " + b).exitCode, 0);
    EXPECT_TRUE(fs::exists(p));
    rb::Film fa = rb::readImage(a), fb = rb::readImage(b);
    ASSERT_EQ(fa.width(), 16);
    EXPECT_EQ(fa.pixels(), fb.pixels());
    // No temporary files are left beside the outputs.
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(CliTest, InfoPrintsPatchCountAndPower) {
    fs::path out = dir / "info.txt";
    int status = std::system((std::string(RB_CLI_PATH) + " info cornell > " + out.string()).c_str());
    ASSERT_EQ(WEXITSTATUS(status), 0);
    std::ifstream in(out);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("patches"), std::string::npos) << text;
    EXPECT_NE(text.find("power"), std::string::npos) << text;
}

TEST_F(CliTest, ConvergeRejectsUnknownSequence) {
    expectInputError("converge furnace --sequences pcg,sobol2 -q -o " + (dir / "c").string(), {"sobol2", "halton"});
}

TEST_F(CliTest, ConvergeWritesCsvWithOneRowPerScheduledPointAndAnSvg) {
    std::string prefix = (dir / "c").string();
    RunResult r = runCli("converge furnace --resolution 8x8 --sequences pcg,halton --iterations 10 "
                         "--reference-iterations 20 -q -o " + prefix);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream csv(prefix + ".csv");
    std::string line;
    int rows = 0;
    std::getline(csv, line);
    EXPECT_EQ(line, "sequence,iterations,seconds,relative_l1");
    while (std::getline(csv, line)) ++rows;
    // round(10^(k/10)) for k = 0..10, deduplicated: 1 2 3 4 5 6 8 10.
    EXPECT_EQ(rows, 2 * 8);
    EXPECT_TRUE(fs::exists(prefix + ".svg"));
    EXPECT_TRUE(fs::exists(prefix + "-reference.exr"));
}

TEST_F(CliTest, SchemeFlagsNameTheProblem) {
    const std::string out = " -q -o " + (dir / "s.exr").string();
    expectInputError("render furnace --resolution 8x8 --iterations 2 --scheme semi-iteration" + out,
                     {"--scheme", "semi-iteration", "dstep"});
    expectInputError("render cornell-glossy --resolution 8x8 --iterations 2 --scheme semi" + out,
                     {"--scheme", "diffuse", "\""});
    expectInputError("render furnace --resolution 8x8 --method path --iterations 2 --scheme dstep" + out,
                     {"--scheme", "bundle"});
    expectInputError("render furnace --resolution 8x8 --method light --iterations 2 --scheme semi" + out,
                     {"--scheme", "bundle"});
    EXPECT_EQ(runCli("render furnace --resolution 8x8 --method light --iterations 2 --scheme dstep" + out).exitCode, 0);
    fs::remove(dir / "s.exr");
    expectInputError("render furnace --resolution 8x8 --iterations 2 --scheme dstep --walk-length 0" + out,
                     {"--walk-length"});
    expectInputError("converge cornell-glossy --resolution 8x8 --iterations 2 --schemes normal,semi -o " +
                         (dir / "c").string(), {"--scheme", "diffuse"});
}

TEST_F(CliTest, RenderTakesASequenceForBundleAndLightOnly) {
    const std::string out = " -q -o " + (dir / "s.exr").string();
    EXPECT_EQ(runCli("render furnace --resolution 8x8 --iterations 3 --sequence halton" + out).exitCode, 0);
    EXPECT_EQ(runCli("render furnace --resolution 8x8 --method light --iterations 3 --sequence sobol-owen" + out)
                  .exitCode, 0);
    fs::remove(dir / "s.exr");
    expectInputError("render furnace --resolution 8x8 --iterations 3 --sequence sobol3" + out, {"sobol3", "halton-cp"});
    expectInputError("render furnace --resolution 8x8 --method path --iterations 3 --sequence halton" + out,
                     {"--sequence", "path"});
    expectInputError("converge furnace --resolution 8x8 --iterations 3 --sequence halton -o " + (dir / "c").string(),
                     {"--sequence", "--sequences"});
}

TEST_F(CliTest, ConvergeComparesSchemesOnOnePlot) {
    std::string prefix = (dir / "c").string();
    RunResult r = runCli("converge furnace --resolution 8x8 --sequences pcg --schemes normal,semi,dstep "
                         "--walk-length 2 --burn-in 4 --iterations 10 --reference-iterations 20 -q -o " + prefix);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream csv(prefix + ".csv");
    std::string text((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
    for (const char* label : {"\npcg/normal,", "\npcg/semi,", "\npcg/dstep:2,"})
        EXPECT_NE(text.find(label), std::string::npos) << label << " in\n" << text;
}

TEST_F(CliTest, ConvergeRunsTheLightMethodFromSequences) {
    std::string prefix = (dir / "c").string();
    RunResult r = runCli("converge furnace --method light --resolution 8x8 --sequences pcg,halton --iterations 10 "
                         "--reference-iterations 20 -q -o " + prefix);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream csv(prefix + ".csv");
    std::string text((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
    for (const char* label : {"\npcg,", "\nhalton,"}) EXPECT_NE(text.find(label), std::string::npos) << text;
    expectInputError("converge furnace --method path --iterations 2 -o " + prefix, {"--method", "path"});
    expectInputError("converge furnace --method light --schemes normal,semi --iterations 2 -o " + prefix,
                     {"--schemes", "bundle"});
}

// The scene's render block is one more origin of parameters: it sets the
// method and its options, the command line wins where both give a value, and
// a key no one takes is an error at its line.
TEST_F(CliTest, SceneRenderBlockFeedsTheParametersAndTheCommandLineWins) {
    const std::string scene = write("r.json", R"({
  "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "vfov": 40, "resolution": [8, 8]},
  "materials": [{"name": "m", "type": "lambert", "reflectance": 0.5, "emission": 1}],
  "objects": [{"type": "quad", "material": "m"}],
  "render": {"method": "path", "iterations": 3, "max-depth": 2}
})");
    const std::string out = " -o " + (dir / "r.exr").string();
    RunResult r = runCli("render " + scene + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("method=path iterations=3"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("maxDepth=2"), std::string::npos) << r.err;
    r = runCli("render " + scene + " --max-depth 5 --spp 2" + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("method=path iterations=2"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("maxDepth=5"), std::string::npos) << r.err;
    fs::remove(dir / "r.exr");
    // Under --method bundle the scene's max-depth is nobody's: an error at its line.
    expectInputError("render " + scene + " --method bundle" + out, {"r.json:5:", "render.max-depth", "path"});
    const std::string typo = write("t.json", R"({
  "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "vfov": 40, "resolution": [8, 8]},
  "materials": [{"name": "m", "type": "lambert", "reflectance": 0.5, "emission": 1}],
  "objects": [{"type": "quad", "material": "m"}],
  "render": {"gather-radius": 99}
})");
    expectInputError("render " + typo + out, {"t.json:5:", "render.gather-radius", "16"});
}

TEST_F(CliTest, AFlagOfAnotherMethodIsAnErrorThatNamesItsMethod) {
    const std::string out = " -q -o " + (dir / "a.exr").string();
    expectInputError("render furnace --resolution 8x8 --max-depth 3" + out, {"--max-depth", "bundle", "path"});
    expectInputError("render furnace --resolution 8x8 --method path --gather-radius 1" + out,
                     {"--gather-radius", "bundle"});
    expectInputError("render --help-method raytrace", {"--help-method", "raytrace", "lighttrace"});
}

TEST_F(CliTest, HelpMethodListsTheParametersOfTheMethodTable) {
    const fs::path listing = dir / "help.txt";
    const int status = std::system((std::string(RB_CLI_PATH) + " render --help-method bundle > " + listing.string()).c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    std::ifstream in(listing);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* line : {"--gather-radius FLOAT (default 0.5)", "--engine exact|painter (default exact)",
                             "--average-direct on|off (default on)", "--sequence ", "(default strata)"})
        EXPECT_NE(text.find(line), std::string::npos) << line << " in\n" << text;
}

// Issue 17's silent wrap-arounds and defaults, each now one located line.
TEST_F(CliTest, ValuesThatWrappedOrDefaultedSilentlyAreErrors) {
    const std::string out = " -q -o " + (dir / "a.exr").string();
    expectInputError("render furnace --resolution 4294967328x32" + out, {"--resolution", "4294967328x32"});
    expectInputError("render furnace --iterations 99999999999999999999" + out, {"--iterations", "not an integer"});
    expectInputError("render furnace --seed -1" + out, {"--seed", "-1"});
    expectInputError("render furnace --iterations 0" + out, {"--iterations", "got 0"});
    expectInputError("render furnace --spp 0" + out, {"--spp", "got 0"});
    expectInputError("render furnace --burn-in 10 --iterations 2" + out, {"--burn-in", "2 iterations"});
    expectInputError("render furnace:albedo=0.99999999" + out, {"albedo", "below 1"});
    expectInputError("render furnace -q -o ''", {"--output", "empty"});
    expectInputError("compare /dev/zero " + (dir / "x.exr").string(), {"/dev/zero", "not a regular file"});
    expectInputError("compare " + dir.string() + " " + (dir / "x.exr").string(), {"not a regular file"});
}

TEST_F(CliTest, ParseErrorsAreOneLineWithTheCommonPrefix) {
    for (const char* args : {"render furnace --frobnicate 3", "render", "render furnace --seed abc"}) {
        RunResult r = runCli(args);
        EXPECT_EQ(r.exitCode, 2) << args;
        EXPECT_EQ(lineCount(r.err), 1) << args << ": " << r.err;
        EXPECT_EQ(r.err.rfind("raybundle: error: ", 0), 0u) << args << ": " << r.err;
    }
}

// SIGINT or SIGTERM ends the run between iterations: exit 128 + signal, the
// image so far when progressive output was asked for, and no temporary file
// (a progressive write interrupted by SIGINT used to leave one).
TEST_F(CliTest, InterruptStopsBetweenIterationsAndLeavesNoTemporaryFile) {
    for (const char* signal : {"INT", "TERM"}) {
        for (const bool progressive : {true, false}) {
            fs::remove_all(dir);
            fs::create_directories(dir);
            const std::string out = (dir / "a.exr").string(), err = (dir / "err.txt").string();
            // The signal goes after the log line that precedes the render loop
            // (a signal during loading is not caught: the default action).
            const std::string cmd = std::string(RB_CLI_PATH) + " render cornell --method path --resolution 32x32 --time 60" +
                                    (progressive ? " --write-every-seconds 0.05" : "") + " -o " + out + " 2>" + err +
                                    " & pid=$!; for i in $(seq 300); do grep -q \"path tracer\" " + err +
                                    " && break; sleep 0.1; done; sleep 0.5; kill -" + signal +
                                    " $pid; wait $pid; exit $?";
            const int status = std::system(("sh -c '" + cmd + "'").c_str());
            ASSERT_TRUE(WIFEXITED(status));
            EXPECT_EQ(WEXITSTATUS(status), std::string(signal) == "INT" ? 130 : 143) << signal;
            EXPECT_EQ(fs::exists(out), progressive) << signal << " progressive " << progressive;
            if (progressive) {
                EXPECT_GT(rb::readImage(out).width(), 0);
            }
            for (const auto& e : fs::directory_iterator(dir))
                EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
        }
    }
}

// converge stops on SIGINT or SIGTERM too, in its reference run or in the
// measured ones, and then writes no CSV or plot: a cut experiment has no
// complete curve. The reference, written before the runs, stays.
TEST_F(CliTest, InterruptStopsConvergeWithNothingHalfWritten) {
    for (const char* signal : {"INT", "TERM"}) {
        for (const char* phase : {"reference: ", "reference took"}) {
            fs::remove_all(dir);
            fs::create_directories(dir);
            const std::string prefix = (dir / "c").string(), err = (dir / "err.txt").string();
            const std::string cmd = std::string(RB_CLI_PATH) +
                                    " converge cornell --resolution 16x16 --iterations 1000000 "
                                    "--reference-iterations " + (std::string(phase) == "reference: " ? "1000000" : "5") +
                                    " --sequences pcg,halton -o " + prefix + " 2>" + err +
                                    " & pid=$!; for i in $(seq 300); do grep -q \"" + phase + "\" " + err +
                                    " && break; sleep 0.1; done; sleep 0.5; kill -" + signal +
                                    " $pid; for i in $(seq 100); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done;"
                                    " kill -KILL $pid 2>/dev/null; wait $pid; exit $?";  // ignored: 137, not a hang
            const int status = std::system(("sh -c '" + cmd + "'").c_str());
            ASSERT_TRUE(WIFEXITED(status));
            EXPECT_EQ(WEXITSTATUS(status), std::string(signal) == "INT" ? 130 : 143) << signal << " " << phase;
            EXPECT_FALSE(fs::exists(prefix + ".csv")) << signal << " " << phase;
            EXPECT_FALSE(fs::exists(prefix + ".svg")) << signal << " " << phase;
            EXPECT_EQ(fs::exists(prefix + "-reference.exr"), std::string(phase) != "reference: ") << phase;
            for (const auto& e : fs::directory_iterator(dir))
                EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
        }
    }
}

// --checkpoint and --resume: a run cut in two gives the image of one run, bit
// for bit, with every method; the resumed run needs only the scene, its
// flags and the budget, and --time counts the checkpoint's time.
TEST_F(CliTest, ACheckpointedRunResumedGivesTheImageOfOneRun) {
    const std::string ckpt = (dir / "c.rbck").string();
    for (const char* method : {"bundle", "path", "light", "lighttrace"}) {
        const std::string scene = "render cornell --resolution 16x16 -q ";
        const std::string flags = scene + "--seed 5 --method " + method;
        const std::string straight = (dir / "straight.exr").string(), half = (dir / "half.exr").string(),
                          resumed = (dir / "resumed.exr").string(), again = (dir / "again.exr").string();
        ASSERT_EQ(runCli(flags + " --iterations 6 -o " + straight).exitCode, 0) << method;
        RunResult first = runCli(flags + " --iterations 3 -o " + half + " --checkpoint " + ckpt);
        ASSERT_EQ(first.exitCode, 0) << method << ": " << first.err;
        // The budget spent already (the checkpoint's time is more than 1 ns): no iteration, its image.
        RunResult spent = runCli(scene + "--resume " + ckpt + " --time 0.000000001 -o " + again);
        ASSERT_EQ(spent.exitCode, 0) << method << ": " << spent.err;
        EXPECT_EQ(rb::readImage(again).pixels(), rb::readImage(half).pixels()) << method;
        RunResult second = runCli(scene + "--resume " + ckpt + " --iterations 6 -o " + resumed + " --checkpoint " + ckpt);
        ASSERT_EQ(second.exitCode, 0) << method << ": " << second.err;
        EXPECT_EQ(rb::readImage(resumed).pixels(), rb::readImage(straight).pixels()) << method;
        EXPECT_NE(rb::readImage(half).pixels(), rb::readImage(straight).pixels()) << method;
    }
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// SIGTERM with --checkpoint: the image so far, the checkpoint of the same
// iteration, no temporary; resuming it to N iterations gives the image of an
// uninterrupted run of N.
TEST_F(CliTest, SigtermLeavesAValidImageAndCheckpointThatResume) {
    const std::string out = (dir / "a.exr").string(), ckpt = (dir / "a.rbck").string(), err = (dir / "err.txt").string();
    const std::string scene = " render cornell --method path --resolution 32x32";
    const std::string cmd = std::string(RB_CLI_PATH) + scene + " --time 60 --write-every-seconds 0.05 --checkpoint " +
                            ckpt + " -o " + out + " 2>" + err + " & pid=$!; for i in $(seq 300); do grep -q \"path tracer\" " +
                            err + " && break; sleep 0.1; done; sleep 0.5; kill -TERM $pid; wait $pid; exit $?";
    const int status = std::system(("sh -c '" + cmd + "'").c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 143);
    std::ifstream in(err);
    const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = log.find("interrupted by SIGTERM after ");
    ASSERT_NE(at, std::string::npos) << log;
    const long long done = std::stoll(log.substr(at + std::strlen("interrupted by SIGTERM after ")));
    EXPECT_NE(log.find("spp; wrote " + out + " and " + ckpt), std::string::npos) << log;
    fs::remove(err);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    const rb::Film partial = rb::readImage(out);
    EXPECT_EQ(partial.width(), 32);

    const std::string n = std::to_string(done + 2), resumed = (dir / "r.exr").string(), straight = (dir / "s.exr").string();
    RunResult r = runCli(scene + " -q --resume " + ckpt + " --iterations " + n + " -o " + resumed);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ASSERT_EQ(runCli(scene + " -q --iterations " + n + " -o " + straight).exitCode, 0);
    EXPECT_EQ(rb::readImage(resumed).pixels(), rb::readImage(straight).pixels()) << done << " + 2 spp";
    // The image written at the signal is the checkpoint's.
    const std::string spent = (dir / "spent.exr").string();
    ASSERT_EQ(runCli(scene + " -q --resume " + ckpt + " --time 0.000000001 -o " + spent).exitCode, 0);
    EXPECT_EQ(rb::readImage(spent).pixels(), partial.pixels());
}

// A checkpoint that cannot be written (here its name is taken by a folder)
// is one warning; the render and its image go on without it.
TEST_F(CliTest, ACheckpointThatCannotBeWrittenIsOneWarningAndTheImageIsWritten) {
    const fs::path ckpt = dir / "c.rbck";
    fs::create_directories(ckpt);
    const std::string out = (dir / "a.exr").string();
    RunResult r = runCli("render furnace --method path --spp 2 --resolution 8x8 -q --checkpoint " + ckpt.string() +
                         " -o " + out);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("raybundle: warning: --checkpoint " + ckpt.string() + ": cannot write output: it is a folder; "
                          "the render goes on without this checkpoint", 0),
              0u)
        << r.err;
    EXPECT_EQ(rb::readImage(out).width(), 8);
}

TEST_F(CliTest, AResumeFromAnotherSceneOrWithOtherSettingsOrFromABadFileIsRefused) {
    const std::string ckpt = (dir / "c.rbck").string(), out = " -o " + (dir / "b.exr").string();
    const std::string first = (dir / "a.exr").string();
    ASSERT_EQ(runCli("render furnace --method path --spp 2 --resolution 8x8 -q --checkpoint " + ckpt + " -o " + first).exitCode, 0);
    const std::string resume = " --resume " + ckpt + out;
    expectInputError("render cornell --resolution 8x8" + resume, {ckpt, "the scene differs from the checkpoint's"});
    expectInputError("render furnace --resolution 16x16" + resume, {ckpt, "the scene differs"});
    expectInputError("render furnace --resolution 8x8 --seed 2" + resume, {ckpt, "--seed: 2 differs from the checkpoint's 1"});
    expectInputError("render furnace --resolution 8x8 --method light" + resume,
                     {ckpt, "--method: light differs from the checkpoint's path"});
    expectInputError("render furnace --resolution 8x8 --max-depth 4" + resume, {"--max-depth: 4 differs from the checkpoint's 0"});
    expectInputError("render furnace --resolution 8x8 --iterations 1" + resume,
                     {"--iterations: 1 is fewer than the 2 iterations of the checkpoint"});

    std::ifstream in(ckpt, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string cut = write("cut.rbck", bytes.substr(0, bytes.size() / 2));
    expectInputError("render furnace --resolution 8x8 --resume " + cut + out, {cut, "checkpoint is truncated"});
    std::string flipped = bytes;
    flipped[flipped.size() - 5] ^= 0x10;
    const std::string damaged = write("damaged.rbck", flipped);
    expectInputError("render furnace --resolution 8x8 --resume " + damaged + out, {damaged, "checkpoint is damaged"});
    expectInputError("render furnace --resolution 8x8 --resume " + first + out, {first, "not a raybundle checkpoint"});
    const std::string missing = (dir / "missing.rbck").string();
    expectInputError("render furnace --resolution 8x8 --resume " + missing + out, {missing, "cannot read checkpoint"});
    expectInputError("render furnace --resolution 8x8 --checkpoint " + (dir / "c.exr").string() + out,
                     {"--checkpoint", "must end in .rbck"});
    expectInputError("render furnace --resolution 8x8 --checkpoint-every-seconds 5" + out,
                     {"--checkpoint-every-seconds: needs --checkpoint"});
}

TEST_F(CliTest, PlotNamesAMissingColumnAndWritesOnePolylinePerGroup) {
    std::string csv = write("t.csv", "method,seconds,rel_l1\na,1,0.5\na,10,0.1\nb,1,0.4\nb,10,0.2\n");
    expectInputError("plot " + csv + " --x seconds --y l1 --group method -o " + (dir / "p.svg").string(),
                     {"t.csv:1", "l1", "rel_l1"});
    ASSERT_EQ(runCli("plot " + csv + " --y rel_l1 --group method -o " + (dir / "p.svg").string()).exitCode, 0);
    std::ifstream in(dir / "p.svg");
    std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t lines = 0;
    for (size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++lines;
    EXPECT_EQ(lines, 2u);
}

}  // namespace

// `convert` writes a JSON scene that renders; bad input leaves no file.
TEST_F(CliTest, ConvertWritesAJsonSceneAndFailsCleanly) {
    const std::string out = (dir / "box.json").string();
    RunResult r = runCli("convert " + std::string(RB_SOURCE_DIR) + "/data/cornell-box.gltf " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const std::string exr = (dir / "box.exr").string();
    ASSERT_EQ(runCli("render " + out + " --method path --spp 1 --resolution 8x8 -q -o " + exr).exitCode, 0);
    fs::remove(out);
    fs::remove(exr);
    expectInputError("convert " + (dir / "missing.gltf").string() + " " + out, {"missing.gltf", "file not found"});
    expectInputError("convert cornell " + (dir / "box.exr").string(), {"box.exr", ".json"});
    const std::string bad = write("bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"mesh\": 3}]}");
    expectInputError("convert " + bad + " " + out, {"bad.gltf:1:", "/nodes/0/mesh", "does not exist"});
    expectInputError("render " + bad + " -q -o " + exr, {"bad.gltf:1:", "/nodes/0/mesh"});
}

// Each importer's bad input is one located line, exit 2, and no output.
TEST_F(CliTest, ImporterErrorsAreOneLocatedLineAndLeaveNoOutput) {
    const std::string exr = (dir / "out.exr").string();
    const std::string pbrt = write("bad.pbrt", "WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1]\n");
    expectInputError("render " + pbrt + " -q -o " + exr, {"bad.pbrt:2:", "Shape \"trianglemesh\"", "\"point3 P\""});
    const std::string glb = write("bad.glb", "glTF\x02");
    expectInputError("render " + glb + " -q -o " + exr, {"bad.glb", "not a binary glTF file"});
    const std::string warned = write("warned.pbrt", "Sampler \"halton\"\nWorldBegin\nShape \"sphere\"\n");
    RunResult r = runCli("render " + warned + " --method path --spp 1 --resolution 4x4 -q -o " + exr);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("warned.pbrt:1:1: warning: Sampler"), std::string::npos) << r.err;
}

// With stderr not a terminal (here a file), progress is plain lines: at
// least the final one, with the count, rate and elapsed time; --quiet prints
// nothing at all.
TEST_F(CliTest, ProgressIsPlainLinesWhenStderrIsNotATerminal) {
    const std::string exr = (dir / "p.exr").string();
    RunResult r = runCli("render furnace --method path --spp 3 --resolution 8x8 -o " + exr);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("raybundle: 3/3 spp"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(" elapsed "), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no in-place redraws in a log";
    r = runCli("render furnace --method path --spp 3 --resolution 8x8 -q -o " + exr);
    EXPECT_EQ(r.err, "");
}

// `compare`: --json, --error-image, PNG and HDR references, and agreement
// with OpenImageIO's idiff (docs/compare.md).
#include <nlohmann/json.hpp>

namespace {

struct CompareRun {
    int exitCode;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// `command` through sh, with stdout and stderr captured.
CompareRun runShell(const std::string& command) {
    const fs::path base = fs::temp_directory_path() / ("rb_cli_cmp_" + std::to_string(::getpid()));
    const std::string out = base.string() + ".out", err = base.string() + ".err";
    const int status = std::system((command + " >" + out + " 2>" + err).c_str());
    CompareRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
    fs::remove(out);
    fs::remove(err);
    return r;
}

CompareRun runCompare(const std::string& args) { return runShell(std::string(RB_CLI_PATH) + " compare " + args); }

rb::Film film2x2(rb::Rgb a, rb::Rgb b, rb::Rgb c, rb::Rgb d) {
    rb::Film f(2, 2);
    f.at(0, 0) = a;
    f.at(1, 0) = b;
    f.at(0, 1) = c;
    f.at(1, 1) = d;
    return f;
}

}  // namespace

TEST_F(CliTest, CompareJsonHasTheDocumentedKeysAndValues) {
    // Mean |B| = 1, so ε = 0.01; differences 0.5, 0, -0.5 | 0, 1, -1 | 0.02, 0, 0 | 0, -0.5, 1.5.
    const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string(), err = (dir / "err.exr").string();
    rb::writeExr(a, film2x2({1.5f, 1, 0.5f}, {2, 3, 1}, {0.02f, 0, 0}, {0.5f, 0.5f, 3}));
    rb::writeExr(b, film2x2({1, 1, 1}, {2, 2, 2}, {0, 0, 0}, {0.5f, 1, 1.5f}));
    CompareRun r = runCompare(a + " " + b + " --json --blocks 1 --error-image " + err + " --error signed");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const char* key : {"test", "reference", "width", "height", "relative_l1", "rmse", "rel_mse", "mean_abs_error",
                            "max_abs_error", "blocks", "error_image"})
        EXPECT_TRUE(j.contains(key)) << key << " in " << r.out;
    EXPECT_EQ(j["width"], 2);
    EXPECT_EQ(j["height"], 2);
    EXPECT_NEAR(j["relative_l1"].get<double>(), 5.02 / 12.0, 1e-7);
    EXPECT_NEAR(j["rmse"].get<double>(), std::sqrt((0.25 * 3 + 1 + 1 + 0.0004 + 2.25) / 12.0), 1e-7);
    EXPECT_NEAR(j["mean_abs_error"].get<double>(), 5.02 / 12.0, 1e-7);
    EXPECT_NEAR(j["max_abs_error"].get<double>(), 1.5, 1e-7);
    // 1x1 blocks, Σ(A - B) / ΣB: the black one is skipped; (0, 0) and (1, 0) are 0, (1, 1) is +1/3.
    const nlohmann::json& blocks = j["blocks"];
    EXPECT_EQ(blocks["size"], 1);
    EXPECT_EQ(blocks["count"], 3);
    EXPECT_EQ(blocks["worst"]["x"], 1);
    EXPECT_EQ(blocks["worst"]["y"], 1);
    EXPECT_NEAR(blocks["worst"]["relative"].get<double>(), 1.0 / 3.0, 1e-7);
    EXPECT_EQ(blocks["over_1_percent"], 1);
    EXPECT_EQ(blocks["over_2_percent"], 1);
    EXPECT_EQ(j["error_image"]["mode"], "signed");
    EXPECT_NEAR(j["error_image"]["epsilon"].get<double>(), 0.01, 1e-9);
    // The signed error image: (A - B) / max(|B|, ε).
    const rb::Film e = rb::readImage(err);
    const rb::Film expected = film2x2({0.5f, 0, -0.5f}, {0, 0.5f, -0.5f}, {2, 0, 0}, {0, -0.5f, 1});
    for (size_t i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[i][c], expected[i][c], 1e-6) << i << " " << c;
    // Without --blocks and --error-image both keys are null; absolute is the default.
    r = runCompare(a + " " + b + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(nlohmann::json::parse(r.out)["blocks"].is_null()) << r.out;
    EXPECT_TRUE(nlohmann::json::parse(r.out)["error_image"].is_null()) << r.out;
    ASSERT_EQ(runCompare(a + " " + b + " --error-image " + err).exitCode, 0);
    EXPECT_NEAR(rb::readImage(err).at(0, 0).b, 0.5f, 1e-6);
    for (const auto& f : fs::directory_iterator(dir))
        EXPECT_EQ(f.path().filename().string().find(".tmp"), std::string::npos) << f.path();
}

TEST_F(CliTest, CompareTextKeepsItsFirstThreeLines) {
    const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
    rb::writeExr(a, film2x2({1.5f, 1, 0.5f}, {2, 3, 1}, {0.02f, 0, 0}, {0.5f, 0.5f, 3}));
    rb::writeExr(b, film2x2({1, 1, 1}, {2, 2, 2}, {0, 0, 0}, {0.5f, 1, 1.5f}));
    CompareRun r = runCompare(a + " " + b);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out, "relative L1  0.418333\nRMSE         0.645523\nrelMSE       0.189742\n");
    r = runCompare(a + " " + b + " --blocks 1");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out.rfind("relative L1  0.418333\nRMSE         0.645523\nrelMSE       0.189742\nblocks       3 of 1x1\n"
                          "worst block  +0.3333 at (1, 1)\nover 1%      1\nover 2%      1\n", 0), 0u) << r.out;
}

TEST_F(CliTest, CompareReadsPngAndHdrReferences) {
    rb::Film film(8, 8);
    for (size_t i = 0; i < film.size(); ++i) film[i] = rb::Rgb(float(i) / 64.0f, 0.25f, 0.75f);
    const std::string exr = (dir / "a.exr").string(), png = (dir / "a.png").string();
    rb::writeExr(exr, film);
    rb::writePng(png, film);
    CompareRun r = runCompare(exr + " " + png + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // 8-bit quantisation only: under half a code, in linear terms well below 1%.
    EXPECT_LT(nlohmann::json::parse(r.out)["relative_l1"].get<double>(), 0.01) << r.out;
    std::string hdr = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n";
    hdr += std::string("\x80\x40\x20\x81\x80\x80\x80\x81", 8);  // (1, 0.5, 0.25) and (1, 1, 1)
    const std::string h = write("b.hdr", hdr);
    const std::string one = (dir / "one.exr").string();
    rb::Film pair(2, 1);
    pair.at(0, 0) = rb::Rgb(1, 0.5f, 0.25f);
    pair.at(1, 0) = rb::Rgb(1);
    rb::writeExr(one, pair);
    r = runCompare(one + " " + h + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["rmse"].get<double>(), 0.0) << r.out;
}

TEST_F(CliTest, CompareBadInputsAreOneNamedLine) {
    const std::string a = (dir / "a.exr").string(), small = (dir / "small.exr").string();
    rb::writeExr(a, rb::Film(4, 4));
    rb::writeExr(small, rb::Film(2, 2));
    expectInputError("compare " + a + " " + (dir / "missing.exr").string(), {"missing.exr"});
    expectInputError("compare " + a + " " + small, {"a.exr", "small.exr", "4x4", "2x2"});
    expectInputError("compare " + a + " " + write("garbage.hdr", "#?RADIANCE\nnot a header"), {"garbage.hdr"});
    expectInputError("compare " + a + " " + write("cut.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16)),
                     {"cut.png", "PNG"});
    expectInputError("compare " + a + " " + write("x.txt", "hello"), {"x.txt", "PNG or Radiance HDR"});
    expectInputError("compare " + a + " /dev/zero", {"/dev/zero", "not a regular file"});
    expectInputError("compare " + a + " " + a + " --error signed", {"--error"});
    expectInputError("compare " + a + " " + a + " --error-image " + (dir / "e.exr").string() + " --error relative",
                     {"--error"});
    expectInputError("compare " + a + " " + a + " --error-image " + (dir / "e.png").string(), {"e.png", ".exr"});
    expectInputError("compare " + a + " " + a + " --error-image " + (dir / "no" / "e.exr").string(), {"e.exr"});
    expectInputError("compare " + a + " " + a + " --blocks -1", {"--blocks"});
}

// RMSE, mean and max absolute error agree with OpenImageIO's idiff, which
// averages |A - B| and (A - B)^2 over all pixels and channels as we do.
TEST_F(CliTest, CompareAgreesWithIdiff) {
    if (std::system("command -v idiff >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "idiff (Debian openimageio-tools, a test-only dependency in scripts/setup.sh) is not installed";
    const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
    for (const auto& [out, seed] : {std::pair{a, 1}, std::pair{b, 2}}) {
        const RunResult r = runCli("render cornell --method path --spp 4 --resolution 24x16 -q --seed " +
                                   std::to_string(seed) + " -o " + out);
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    const CompareRun ours = runCompare(a + " " + b + " --json");
    ASSERT_EQ(ours.exitCode, 0) << ours.err;
    const nlohmann::json j = nlohmann::json::parse(ours.out);
    // idiff exits non-zero when the images differ; only its report matters.
    const CompareRun theirs = runShell("idiff " + a + " " + b);
    auto figure = [&](const std::string& label) {
        const size_t at = theirs.out.find(label);
        if (at == std::string::npos) return double(NAN);
        return std::stod(theirs.out.substr(at + label.size()));
    };
    const double mean = figure("Mean error = "), rms = figure("RMS error = "), peak = figure("Max error  = ");
    ASSERT_FALSE(std::isnan(mean) || std::isnan(rms) || std::isnan(peak)) << theirs.out << theirs.err;
    ASSERT_GT(rms, 0.0) << theirs.out;
    // idiff prints six significant digits: up to 5e-6 relative of rounding.
    EXPECT_NEAR(j["rmse"].get<double>() / rms, 1.0, 1e-5) << theirs.out << ours.out;
    EXPECT_NEAR(j["mean_abs_error"].get<double>() / mean, 1.0, 1e-5) << theirs.out << ours.out;
    EXPECT_NEAR(j["max_abs_error"].get<double>() / peak, 1.0, 1e-5) << theirs.out << ours.out;
}

// --display-server: a viewer that is missing or goes away is one warning
// line; the render goes on, exits 0 and writes the same image as without it.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdexcept>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace {

/// Listens on 127.0.0.1 (any free port) and, in a thread, accepts one
/// connection, reads until one whole tev packet (uint32 little-endian length
/// first, tev src/Ipc.cpp) has arrived, and closes: a viewer quitting
/// mid-render.
class ClosingViewer {
public:
    ClosingViewer() {
        m_listen = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (::bind(m_listen, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(m_listen, 1) != 0)
            throw std::runtime_error("cannot listen");
        socklen_t len = sizeof addr;
        ::getsockname(m_listen, reinterpret_cast<sockaddr*>(&addr), &len);
        port = ntohs(addr.sin_port);
        m_thread = std::thread([this] {
            const int fd = ::accept(m_listen, nullptr, nullptr);
            if (fd < 0) return;
            std::vector<unsigned char> got;
            unsigned char chunk[4096];
            while (got.size() < 4 || got.size() < (uint32_t(got[0]) | uint32_t(got[1]) << 8 |
                                                   uint32_t(got[2]) << 16 | uint32_t(got[3]) << 24)) {
                const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
                if (n <= 0) break;
                got.insert(got.end(), chunk, chunk + n);
            }
            firstType = got.size() > 4 ? got[4] : -1;
            ::close(fd);
        });
    }
    ~ClosingViewer() {
        ::shutdown(m_listen, SHUT_RDWR);  // wakes an accept() nobody came to
        if (m_thread.joinable()) m_thread.join();
        ::close(m_listen);
    }
    int port = 0;
    int firstType = -2;  ///< the first packet's type byte; written by the thread
    void join() {
        ::shutdown(m_listen, SHUT_RDWR);
        if (m_thread.joinable()) m_thread.join();
    }

private:
    int m_listen = -1;
    std::thread m_thread;
};

/// A loopback port just freed, where nobody listens.
int freePort() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    socklen_t len = sizeof addr;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
    ::close(fd);
    return ntohs(addr.sin_port);
}

}  // namespace

TEST_F(CliTest, DisplayServerThatClosesMidRenderIsOneWarningAndTheSameImage) {
    const std::string out = (dir / "out.exr").string(), ref = (dir / "ref.exr").string();
    const std::string common = "render furnace --method path --spp 20 --resolution 16x16 --seed 3 -q ";
    ClosingViewer viewer;
    const std::string address = "127.0.0.1:" + std::to_string(viewer.port);
    RunResult r = runCli(common + "--display-server " + address + " -o " + out);
    viewer.join();
    EXPECT_EQ(viewer.firstType, 4) << "the first packet is tev's CreateImage";
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("raybundle: warning: --display-server " + address + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("rendering goes on without it"), std::string::npos) << r.err;
    ASSERT_EQ(runCli(common + "-o " + ref).exitCode, 0);
    EXPECT_EQ(rb::readImage(out).pixels(), rb::readImage(ref).pixels());
}

TEST_F(CliTest, DisplayServerRefusedIsOneWarningAndTheRenderIsWritten) {
    const std::string out = (dir / "out.exr").string();
    const std::string address = "127.0.0.1:" + std::to_string(freePort());
    RunResult r = runCli("render furnace --method path --spp 4 --resolution 8x8 -q --display-server " + address +
                         " -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("raybundle: warning: --display-server " + address + ": cannot connect: ", 0), 0u) << r.err;
    EXPECT_GT(rb::readImage(out).width(), 0);
}

TEST_F(CliTest, DisplayServerBadValueIsAnInputError) {
    const std::string out = " -q -o " + (dir / "a.exr").string();
    for (const char* bad : {"localhost", "localhost:abc", "localhost:0", "localhost:65536", ":14158"})
        expectInputError("render furnace --resolution 8x8 --spp 1 --display-server " + std::string(bad) + out,
                         {"--display-server", bad, "HOST:PORT"});
}
