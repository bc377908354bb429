// MPI ranks end to end (label mpi): `mpirun -np 2 raybundle render` is one
// chain per rank, combined on rank 0, and equals, byte for byte in its
// pixels, the merge of the same ranks run one by one with --rank; -np 1 is a
// plain run (docs/cluster.md).

#include "cli_fixture.h"

#include "rb/image/image_io.h"
#include "rb/image/provenance.h"

#include <gtest/gtest.h>

#include <cstdlib>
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

}  // namespace
