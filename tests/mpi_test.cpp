// MPI ranks end to end (label mpi): `mpirun -np 2 raybundle render` is one
// chain per rank, combined on rank 0, and equals, byte for byte in its
// pixels, the merge of the same ranks run one by one with --rank; -np 1 is a
// plain run (docs/cluster.md). Checkpoints hold every rank's state and resume
// to the same image (docs/checkpoint.md).

#include "cli_fixture.h"

#include "rb/image/image_io.h"
#include "rb/image/provenance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

using namespace rb_cli_test;

namespace {

class MpiTest : public CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        // Open MPI refuses root without these, and CI runs as root; the
        // machine may have fewer cores than ranks.
        setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
        setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
    }
    static std::string mpirun(int ranks) {
        return std::string(RB_MPIEXEC) + " -np " + std::to_string(ranks) + " --oversubscribe";
    }
    std::string out(const std::string& name) const { return (dir / name).string(); }
    /// No temporary left in the output folder.
    void expectNoTemporary() const {
        for (const auto& e : fs::directory_iterator(dir))
            EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    }
    /// `raybundle args` under mpirun -np `ranks` in the background, sent
    /// SIGTERM half a second after rank 0's last line before the loop: to
    /// mpirun itself, or (`toRank1`) to the process of rank 1 alone. The exit
    /// status of mpirun, and the log in `log`.
    int terminated(const std::string& args, bool toRank1, std::string& log) {
        const std::string err = out("err.txt");
        const std::string target = toRank1 ? "$(pgrep -P $pid | sed -n 2p)" : "$pid";
        const std::string cmd = mpirun(2) + " " + RB_CLI_PATH + " " + args + " 2>" + err +
                                " & pid=$!; for i in $(seq 300); do grep -q \"MPI ranks\" " + err +
                                " && break; sleep 0.1; done; sleep 0.5; kill -TERM " + target + "; wait $pid; exit $?";
        const int status = std::system(("sh -c '" + cmd + "'").c_str());
        std::ifstream in(err);
        log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        in.close();
        fs::remove(err);
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    /// The pixels of `args` run under mpirun -np `ranks`, or without mpirun with 0.
    rb::Film render(const std::string& args, int ranks, const std::string& name) {
        const RunResult r = runCli("render " + args + " -q -o " + out(name), ranks > 0 ? mpirun(ranks) : "");
        EXPECT_EQ(r.exitCode, 0) << args << "\n" << r.err;
        return rb::readImage(out(name));
    }
};

constexpr const char* kMethods[] = {"bundle", "path", "light", "lighttrace"};

TEST_F(MpiTest, TwoRanksEqualTheMergeOfTheirRanksRunOneByOne) {
    for (const char* method : kMethods) {
        const std::string args = std::string("furnace --resolution 12x10 --iterations 4 --burn-in 1 --threads 1 "
                                             "--seed 3 --method ") + method;
        const rb::Film mpi = render(args, 2, std::string(method) + "-mpi.exr");
        render(args + " --rank 0", 0, "r0.exr");
        render(args + " --rank 1", 0, "r1.exr");
        const RunResult m = runCli("merge " + out("r0.exr") + " " + out("r1.exr") + " -q -o " + out("m.exr"));
        ASSERT_EQ(m.exitCode, 0) << m.err;
        EXPECT_EQ(mpi.pixels(), rb::readImage(out("m.exr")).pixels()) << method;
    }
}

TEST_F(MpiTest, OneRankIsAPlainRunAndThreadsPerRankKeepTheImage) {
    const std::string args = "cornell --resolution 16x16 --iterations 3 --threads 2";
    EXPECT_EQ(render(args, 1, "np1.exr").pixels(), render(args, 0, "plain.exr").pixels());
    const rb::Film a = render(args, 2, "a.exr"), b = render(args, 2, "b.exr");
    EXPECT_EQ(a.pixels(), b.pixels()) << "the same seed, ranks and threads";
}

TEST_F(MpiTest, RankZeroWritesAloneWithEveryChainInTheProvenance) {
    // Progressive writes are collective too; the time budget is rank 0's,
    // and each rank counts its own iterations and estimates.
    const RunResult r = runCli("render furnace --resolution 12x10 --time 0.5 --write-every 2 -q -o " + out("t.exr"),
                               mpirun(2));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
    EXPECT_EQ(files, 1u) << "one output, no temporaries";
    rb::ImageAttributes attributes;
    rb::readImage(out("t.exr"), &attributes);
    const std::optional<rb::Provenance> p = rb::readProvenance(attributes, out("t.exr"));
    ASSERT_TRUE(p);
    ASSERT_EQ(p->chains.size(), 2u);
    EXPECT_EQ(p->chains[0].rank, 0);
    EXPECT_EQ(p->chains[1].rank, 1);
    for (const rb::ChainRecord& c : p->chains) {
        EXPECT_GT(c.iterations, 0);
        EXPECT_EQ(c.estimates, c.iterations) << "bundle without burn-in";
    }
}

TEST_F(MpiTest, RankIsNotAFlagUnderMpirun) {
    const RunResult r = runCli("render furnace --resolution 8x8 --iterations 1 --rank 1 -q -o " + out("x.exr"),
                               mpirun(2));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("raybundle: error: --rank: not under mpirun"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out("x.exr")));
}

// A run of two ranks cut in two, its checkpoint written collectively every
// iteration and at the end, resumes to the image of one uninterrupted run,
// bit for bit, with every method: each rank gets its own state back.
TEST_F(MpiTest, ACheckpointOfTwoRanksResumesToTheImageOfOneRun) {
    for (const char* method : kMethods) {
        const std::string scene = "furnace --resolution 12x10 ";
        const std::string args = scene + "--burn-in 1 --threads 1 --seed 3 --method " + method;
        const rb::Film straight = render(args + " --iterations 6", 2, "straight.exr");
        const rb::Film half = render(args + " --iterations 3 --checkpoint " + out("c.rbck") +
                                         " --checkpoint-every-seconds 0.000001", 2, "half.exr");
        const rb::Film resumed = render(scene + "--resume " + out("c.rbck") + " --iterations 6", 2, "resumed.exr");
        EXPECT_EQ(resumed.pixels(), straight.pixels()) << method;
        EXPECT_NE(half.pixels(), straight.pixels()) << method;
        rb::ImageAttributes attributes;
        rb::readImage(out("resumed.exr"), &attributes);
        const std::optional<rb::Provenance> p = rb::readProvenance(attributes, out("resumed.exr"));
        ASSERT_TRUE(p);
        ASSERT_EQ(p->chains.size(), 2u);
        for (const rb::ChainRecord& c : p->chains) EXPECT_EQ(c.iterations, 6) << method;
    }
    expectNoTemporary();
}

// The checkpoint holds one state per rank: another rank count is refused by
// rank 0 alone in one line naming both counts, exit 2, nothing written
// (mpirun -q: without it mpirun adds its own lines about the exit code).
TEST_F(MpiTest, ACheckpointIsResumedOnlyByAsManyRanks) {
    const std::string scene = "render furnace --resolution 8x8 -q ";
    const std::string two = out("two.rbck"), one = out("one.rbck");
    ASSERT_EQ(runCli(scene + "--iterations 2 --checkpoint " + two + " -o " + out("a.exr"), mpirun(2)).exitCode, 0);
    ASSERT_EQ(runCli(scene + "--iterations 2 --checkpoint " + one + " -o " + out("b.exr")).exitCode, 0);
    const std::string x = " --iterations 4 -o " + out("x.exr");
    struct Case {
        std::string launcher, file, needle;
    };
    for (const Case& c : {Case{mpirun(3) + " -q", two, ": error: checkpoint of 2 ranks; this run has 3 (resume it with mpirun -np 2)"},
                          Case{"", two, ": error: checkpoint of 2 ranks; this run has 1 (resume it with mpirun -np 2)"},
                          Case{mpirun(2) + " -q", one, ": error: checkpoint of 1 rank; this run has 2 (resume it without mpirun)"}}) {
        const RunResult r = runCli(scene + "--resume " + c.file + x, c.launcher);
        EXPECT_EQ(r.exitCode, 2) << c.launcher << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << c.launcher << "\n" << r.err;
        EXPECT_EQ(r.err.rfind("raybundle: " + c.file + c.needle, 0), 0u) << r.err;
        EXPECT_FALSE(fs::exists(out("x.exr")));
    }
}

// Rank 0 reads the file for all ranks and checks each rank's part before it
// sends it: a cut or a damaged byte in rank 1's is rank 0's one line, exit 2.
TEST_F(MpiTest, ADamagedCheckpointOfTwoRanksIsRefusedByRankZeroInOneLine) {
    const std::string scene = "render furnace --resolution 8x8 -q ";
    const std::string good = out("good.rbck");
    ASSERT_EQ(runCli(scene + "--iterations 2 --checkpoint " + good + " -o " + out("a.exr"), mpirun(2)).exitCode, 0);
    std::ifstream in(good, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string cut = write("cut.rbck", bytes.substr(0, bytes.size() - 3));
    std::string flipped = bytes;
    flipped[flipped.size() - 5] ^= 0x10;
    const std::string damaged = write("damaged.rbck", flipped);
    for (const auto& [file, needle] : {std::pair{cut, ": error: checkpoint is truncated: the header of rank 1's state announces "},
                                       std::pair{damaged, ": error: checkpoint is damaged: its checksum does not match"}}) {
        const RunResult r = runCli(scene + "--resume " + file + " -o " + out("x.exr"), mpirun(2) + " -q");
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_EQ(r.err.rfind("raybundle: " + file + needle, 0), 0u) << r.err;
        EXPECT_FALSE(fs::exists(out("x.exr")));
    }
}

// SIGTERM to mpirun: Open MPI 4.1 sends the ranks SIGCONT, then SIGTERM a
// second later (--mca odls_base_sigkill_timeout) and SIGKILL a second after
// that; ranks whose iterations take milliseconds stop, rank 0 writes the
// image so far and every rank's state, and no temporary is left. The
// checkpoint resumes to the image of a run straight to the same budget, each
// rank from where it stopped (the ranks' counts are in the image's provenance).
TEST_F(MpiTest, SigtermToMpirunLeavesAValidImageAndCheckpointThatResume) {
    const std::string scene = "cornell --method path --resolution 16x16";
    std::string log;
    const int code = terminated("render " + scene + " --threads 1 --time 60 --write-every-seconds 0.05 --checkpoint " +
                                    out("a.rbck") + " -o " + out("a.exr"), false, log);
    EXPECT_EQ(code, 1) << "mpirun's own exit code after it forwarded the signal\n" << log;
    EXPECT_NE(log.find("raybundle: interrupted by SIGTERM after "), std::string::npos) << log;
    EXPECT_NE(log.find("; wrote " + out("a.exr") + " and " + out("a.rbck")), std::string::npos) << log;
    expectNoTemporary();
    rb::ImageAttributes attributes;
    const rb::Film partial = rb::readImage(out("a.exr"), &attributes);
    EXPECT_EQ(partial.width(), 16);
    const std::optional<rb::Provenance> p = rb::readProvenance(attributes, out("a.exr"));
    ASSERT_TRUE(p);
    ASSERT_EQ(p->chains.size(), 2u);
    const int64_t most = std::max(p->chains[0].iterations, p->chains[1].iterations);

    const std::string n = " --iterations " + std::to_string(most + 2);
    const rb::Film resumed = render(scene + " --resume " + out("a.rbck") + n, 2, "r.exr");
    const rb::Film straight = render(scene + " --threads 1" + n, 2, "s.exr");
    EXPECT_EQ(resumed.pixels(), straight.pixels()) << "ranks at " << p->chains[0].iterations << " and "
                                                   << p->chains[1].iterations << " spp, then to " << most + 2;
}

// SIGTERM to one rank's process stops them all (Ranks::agree) and the
// outputs are as above; mpirun passes on the exit code 143.
TEST_F(MpiTest, SigtermToOneRankStopsAllWithTheCheckpoint) {
    std::string log;
    const int code = terminated("render cornell --method path --resolution 16x16 --threads 1 --time 60 --checkpoint " +
                                    out("a.rbck") + " -o " + out("a.exr"), true, log);
    EXPECT_EQ(code, 143) << log;
    EXPECT_NE(log.find("; wrote " + out("a.rbck") + "; no image"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(out("a.exr"))) << "no progressive writes asked for";
    expectNoTemporary();
    const RunResult r = runCli("render cornell --resolution 16x16 -q --resume " + out("a.rbck") + " --time 0.000000001 -o " +
                                   out("b.exr"), mpirun(2));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(rb::readImage(out("b.exr")).width(), 16);
}

}  // namespace
