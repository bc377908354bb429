// `raybundle merge`'s rules: runs of one render differing in seed, rank,
// iterations, time or threads combine, weighted by their estimates; another
// scene, method, size or parameter, or the same chain twice, is refused with
// one line naming the file.
#include "rb/render/merge.h"

#include "rb/core/error.h"
#include "rb/core/version.h"
#include "rb/sampling/streams.h"
#include "rb/testing/errors.h"

#include <gtest/gtest.h>

namespace rb {
namespace {

MergePart part(const std::string& path, uint64_t seed, int64_t rank, int64_t estimates, float value,
               const std::string& parameters = R"({"gather-radius":"2","seed":"1"})") {
    MergePart m;
    m.path = path;
    m.image = Film(2, 2);
    for (Rgb& p : m.image.pixels()) p = Rgb(value);
    m.provenance.version = "0.1.0";
    m.provenance.method = "bundle";
    m.provenance.scene = "cornell";
    m.provenance.sceneHash = "00000000000000aa";
    m.provenance.parameters = parameters;
    m.provenance.seconds = 2;
    m.provenance.chains = {{seed, rank, estimates + 10, estimates}};
    return m;
}

std::string refusal(const MergePart& second) {
    RunMerge merge("raybundle merge");
    merge.add(part("a.exr", 1, 0, 100, 1.0f));
    return test::inputErrorMessage([&] { merge.add(second); });
}

TEST(Merge, RunsOfOneRenderCombineByTheirEstimates) {
    RunMerge merge("raybundle merge a.exr b.exr c.exr -o m.exr");
    merge.add(part("a.exr", 1, 0, 100, 1.0f));
    // Another rank, another seed with other iterations, time and threads: all one render.
    merge.add(part("b.exr", 1, 1, 300, 2.0f, R"({"gather-radius":"2","seed":"1","rank":"1"})"));
    merge.add(part("c.exr", 9, 0, 600, 4.0f, R"({"gather-radius":"2","seed":"9","iterations":"7","time":"3","threads":"1"})"));
    const Merged m = merge.result();
    EXPECT_EQ(m.image[0].r, float((100.0 * 1 + 300.0 * 2 + 600.0 * 4) / 1000.0));
    const Provenance& p = m.provenance;
    EXPECT_EQ(p.estimates(), 1000);
    EXPECT_EQ(p.chains.size(), 3u);
    EXPECT_EQ(p.chains[1].rank, 1);
    EXPECT_EQ(p.parts, (std::vector<std::string>{"a.exr", "b.exr", "c.exr"}));
    EXPECT_DOUBLE_EQ(p.seconds, 6);
    EXPECT_EQ(p.version, projectVersion());
    EXPECT_EQ(p.commandLine, "raybundle merge a.exr b.exr c.exr -o m.exr");
    EXPECT_EQ(p.parameters, R"({"gather-radius":"2"})") << "what every part shares";
    EXPECT_EQ(p.sceneHash, "00000000000000aa");
}

TEST(Merge, RefusesAnotherRenderNamingTheFileAndWhatDiffers) {
    MergePart other = part("b.exr", 2, 0, 100, 1.0f);
    other.provenance.sceneHash = "00000000000000bb";
    EXPECT_EQ(refusal(other), "b.exr: error: another scene (hash 00000000000000bb) than a.exr (hash "
                              "00000000000000aa); merge combines runs of one render");
    other = part("b.exr", 2, 0, 100, 1.0f);
    other.provenance.method = "path";
    EXPECT_EQ(refusal(other), "b.exr: error: method path, but a.exr's is bundle; merge combines runs of one render");
    other = part("b.exr", 2, 0, 100, 1.0f);
    other.image = Film(3, 2);
    EXPECT_EQ(refusal(other), "b.exr: error: image is 3x2, but a.exr is 2x2; merge combines runs of one render");
    other = part("b.exr", 2, 0, 100, 1.0f, R"({"gather-radius":"3","seed":"2"})");
    EXPECT_EQ(refusal(other),
              "b.exr: error: parameter gather-radius is \"3\", but a.exr's is \"2\"; merge combines runs of one render");
    other = part("b.exr", 2, 0, 100, 1.0f, R"({"seed":"2","burn-in":"5","gather-radius":"2"})");
    EXPECT_EQ(refusal(other),
              "b.exr: error: parameter burn-in is \"5\", but a.exr's is not given; merge combines runs of one render");
}

TEST(Merge, RefusesTheSameChainTwice) {
    EXPECT_EQ(refusal(part("b.exr", 1, 0, 50, 1.0f)),
              "b.exr: error: the chain of seed 1 rank 0 is also in a.exr; the same chain twice is not an independent run");
    // Another name of one generator: rank 0 of the seed that rank 1 of seed 1 draws from.
    RunMerge merge("raybundle merge");
    merge.add(part("a.exr", 1, 1, 100, 1.0f));
    const MergePart alias = part("b.exr", streams::rankSeed(1, 1), 0, 100, 1.0f);
    EXPECT_NE(test::inputErrorMessage([&] { merge.add(alias); }).find("also in a.exr"), std::string::npos);
}

}  // namespace
}  // namespace rb
