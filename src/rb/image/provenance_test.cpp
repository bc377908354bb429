// Provenance in an EXR header: written with the pixels, read back whole;
// images without it, or with a broken one, say so.
#include "rb/image/provenance.h"

#include "rb/core/error.h"
#include "rb/image/image_io.h"
#include "rb/testing/errors.h"
#include "rb/testing/temp_dir.h"

#include <gtest/gtest.h>

namespace rb {
namespace {

Provenance sample() {
    Provenance p;
    p.version = "0.1.0";
    p.method = "bundle";
    p.scene = "cornell";
    p.sceneHash = "0123456789abcdef";
    p.commandLine = "raybundle render cornell --seed 5 -o 'a b.exr'";
    p.parameters = R"({"seed":"5"})";
    p.seconds = 1.25;
    p.chains = {{5, 0, 100, 90}, {5, 1, 100, 90}};
    return p;
}

TEST(Provenance, TravelsInTheExrHeaderWithThePixels) {
    test::TempDir dir("provenance");
    Film film(3, 2);
    film[4] = Rgb(1.5f, 2, 3);
    const Provenance p = sample();
    writeExr(dir.path("a.exr"), film, nullptr, provenanceAttributes(p));
    ImageAttributes attributes;
    const Film back = readImage(dir.path("a.exr"), &attributes);
    EXPECT_EQ(back.pixels(), film.pixels());
    EXPECT_EQ(attributes.at("raybundle:estimates"), "180");
    EXPECT_EQ(attributes.at("raybundle:ranks"), "2");
    EXPECT_EQ(attributes.at("raybundle:seed"), "5");
    EXPECT_EQ(attributes.count("raybundle:rank"), 0u) << "two chains have no one rank";
    const std::optional<Provenance> r = readProvenance(attributes, "a.exr");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->version, p.version);
    EXPECT_EQ(r->method, p.method);
    EXPECT_EQ(r->sceneHash, p.sceneHash);
    EXPECT_EQ(r->commandLine, p.commandLine);
    EXPECT_EQ(r->parameters, p.parameters);
    EXPECT_DOUBLE_EQ(r->seconds, 1.25);
    EXPECT_EQ(r->chains, p.chains);
    EXPECT_EQ(r->estimates(), 180);
    EXPECT_EQ(r->iterations(), 200);
    EXPECT_TRUE(r->parts.empty());
}

TEST(Provenance, AnImageWithoutItHasNoneAndABrokenOneIsAnInputError) {
    EXPECT_FALSE(readProvenance({}, "plain.exr"));
    ImageAttributes a = provenanceAttributes(sample());
    a["raybundle:chains"] = R"([{"seed": 5, "rank": -1, "iterations": 1, "estimates": 1}])";
    EXPECT_EQ(test::inputErrorMessage([&] { readProvenance(a, "x.exr"); }),
              "x.exr: error: provenance: raybundle:chains is malformed");
    a = provenanceAttributes(sample());
    a.erase("raybundle:sceneHash");
    EXPECT_NE(test::inputErrorMessage([&] { readProvenance(a, "x.exr"); }).find("lacks raybundle:sceneHash"),
              std::string::npos);
}

}  // namespace
}  // namespace rb
