// Runs that split one render (--rank pieces, other seeds) and `raybundle
// merge` as a user meets them: every EXR carries its provenance, a merge is
// the estimate-weighted mean of its parts bit for bit, and mismatched parts
// are one line and exit code 2 (docs/cluster.md).

#include "cli_fixture.h"

#include "rb/image/image_io.h"
#include "rb/image/provenance.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

using namespace rb_cli_test;

namespace {

struct Read {
    rb::Film image;
    rb::Provenance provenance;
};

Read readRun(const std::string& path) {
    rb::ImageAttributes attributes;
    Read r;
    r.image = rb::readImage(path, &attributes);
    std::optional<rb::Provenance> p = rb::readProvenance(attributes, path);
    EXPECT_TRUE(p) << path << " has no provenance";
    if (p) r.provenance = *p;
    return r;
}

class MergeTest : public CliTest {
protected:
    /// Renders `args` into dir/name and returns its path.
    std::string render(const std::string& name, const std::string& args) {
        const std::string path = (dir / name).string();
        const RunResult r = runCli("render " + args + " -q -o " + path);
        EXPECT_EQ(r.exitCode, 0) << args << "\n" << r.err;
        return path;
    }
};

constexpr const char* kPath = "furnace --method path --resolution 12x10 --threads 1";
constexpr const char* kBundle = "furnace --resolution 12x10 --burn-in 2";

TEST_F(MergeTest, RankZeroIsThePlainRunAndOtherRanksAreOtherChains) {
    const Read plain = readRun(render("plain.exr", std::string(kPath) + " --spp 3 --seed 4"));
    const Read r0 = readRun(render("r0.exr", std::string(kPath) + " --spp 3 --seed 4 --rank 0"));
    const Read r1 = readRun(render("r1.exr", std::string(kPath) + " --spp 3 --seed 4 --rank 1"));
    EXPECT_EQ(r0.image.pixels(), plain.image.pixels());
    EXPECT_NE(r1.image.pixels(), plain.image.pixels());
    EXPECT_EQ(r1.provenance.chains, (std::vector<rb::ChainRecord>{{4, 1, 3, 3}}));
}

TEST_F(MergeTest, EveryExrCarriesItsProvenance) {
    const std::string path = render("a.exr", std::string(kBundle) + " --iterations 5 --seed 7");
    rb::ImageAttributes a;
    rb::readImage(path, &a);
    EXPECT_EQ(a.at("raybundle:method"), "bundle");
    EXPECT_EQ(a.at("raybundle:seed"), "7");
    EXPECT_EQ(a.at("raybundle:rank"), "0");
    EXPECT_EQ(a.at("raybundle:ranks"), "1");
    EXPECT_EQ(a.at("raybundle:iterations"), "5");
    EXPECT_EQ(a.at("raybundle:estimates"), "3") << "5 iterations, 2 burnt in";
    EXPECT_EQ(a.at("raybundle:sceneHash").size(), 16u);
    EXPECT_FALSE(a.at("raybundle:version").empty());
    EXPECT_NE(a.at("raybundle:commandLine").find("render furnace --resolution 12x10 --burn-in 2"), std::string::npos);
    const nlohmann::json parameters = nlohmann::json::parse(a.at("raybundle:parameters"));
    EXPECT_EQ(parameters.at("burn-in"), "2");
    EXPECT_EQ(parameters.at("seed"), "7");
    EXPECT_GT(std::stod(a.at("raybundle:seconds")), 0);
}

TEST_F(MergeTest, AMergeIsTheEstimateWeightedMeanOfItsPartsExactly) {
    // Unequal estimate counts, so that the weights matter: pieces of one
    // seed's ranks and a run of another seed.
    const std::vector<std::string> paths = {
        render("a.exr", std::string(kBundle) + " --iterations 4 --rank 0"),
        render("b.exr", std::string(kBundle) + " --iterations 9 --rank 1"),
        render("c.exr", std::string(kBundle) + " --iterations 6 --seed 3 --threads 1"),
    };
    const std::string out = (dir / "m.exr").string();
    const RunResult r = runCli("merge " + paths[0] + " " + paths[1] + " " + paths[2] + " -q -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::vector<Read> parts;
    for (const std::string& p : paths) parts.push_back(readRun(p));
    const Read m = readRun(out);
    int64_t total = 0;
    for (const Read& p : parts) total += p.provenance.estimates();
    EXPECT_EQ(total, 2 + 7 + 4);
    for (size_t i = 0; i < m.image.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            double sum = 0;
            for (const Read& p : parts) sum += double(p.provenance.estimates()) * double(p.image[i][c]);
            ASSERT_EQ(m.image[i][c], float(sum / double(total))) << i;
        }
    EXPECT_EQ(m.provenance.estimates(), total);
    EXPECT_EQ(m.provenance.chains.size(), 3u);
    EXPECT_EQ(m.provenance.parts, paths);
    EXPECT_EQ(m.provenance.sceneHash, parts[0].provenance.sceneHash);
    // `info` shows a merge's chains and parts.
    const fs::path listing = dir / "info.txt";
    ASSERT_EQ(std::system((std::string(RB_CLI_PATH) + " info " + out + " > " + listing.string()).c_str()), 0);
    std::ifstream in(listing);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("estimates   13 in 3 chains"), std::string::npos) << text;
    EXPECT_NE(text.find("chain     seed 1 rank 1: 9 iterations, 7 estimates"), std::string::npos) << text;
    EXPECT_NE(text.find("part      " + paths[2]), std::string::npos) << text;
    fs::remove(listing);
    // A merge merges again, and knows the chains it holds.
    const std::string d = render("d.exr", std::string(kBundle) + " --iterations 4 --rank 2");
    EXPECT_EQ(runCli("merge " + out + " " + d + " -q -o " + (dir / "n.exr").string()).exitCode, 0);
    expectInputError("merge " + out + " " + paths[1] + " -o " + (dir / "x.exr").string(),
                     {"b.exr", "seed 1 rank 1", "also in", "m.exr"});
}

TEST_F(MergeTest, RefusesPartsOfAnotherRenderInOneLine) {
    const std::string a = render("a.exr", std::string(kBundle) + " --iterations 3");
    const std::string out = " -o " + (dir / "m.exr").string();
    const std::string grey = render("grey.exr", "furnace:albedo=0.3 --resolution 12x10 --burn-in 2 --iterations 3 --rank 1");
    expectInputError("merge " + a + " " + grey + out, {"grey.exr", "another scene"});
    const std::string path = render("path.exr", "furnace --method path --resolution 12x10 --spp 2 --rank 1");
    expectInputError("merge " + a + " " + path + out, {"path.exr", "method path", "bundle"});
    const std::string small = render("small.exr", "furnace --resolution 8x8 --burn-in 2 --iterations 3 --rank 1");
    expectInputError("merge " + a + " " + small + out, {"small.exr", "8x8", "12x10"});
    const std::string other = render("other.exr", "furnace --resolution 12x10 --burn-in 1 --iterations 3 --rank 1");
    expectInputError("merge " + a + " " + other + out, {"other.exr", "parameter burn-in", "\"1\"", "\"2\""});
    const std::string same = render("same.exr", std::string(kBundle) + " --iterations 5");
    expectInputError("merge " + a + " " + same + out, {"same.exr", "seed 1 rank 0", "not an independent run"});
    expectInputError("merge " + a + " " + a + out, {"a.exr", "also in"});
    const std::string png = (dir / "plain.png").string();
    ASSERT_EQ(runCli("render " + std::string(kBundle) + " --iterations 3 -q -o " + (dir / "p.exr").string() +
                     " --png " + png).exitCode, 0);
    expectInputError("merge " + a + " " + png + out, {"plain.png", "no raybundle provenance"});
}

}  // namespace
