// Checkpoint and resume: k iterations, the state saved, a fresh integrator
// of the same scene and settings that loads it and runs the rest gives the
// image of an uninterrupted run bit for bit, and its whole state saves to
// the same bytes, for every method and every scheme and sequence the
// iterating methods offer.
#include "rb/sampling/sequences.h"
#include "rb/scene/loader.h"
#include "rb/transport/methods.h"

#include "rb/testing/errors.h"

#include <gtest/gtest.h>

#include <map>

namespace rb {
namespace {

using test::inputErrorMessage;

using Flags = std::map<std::string, std::string>;

ParameterSet parameters(const Flags& flags) {
    ParameterSet p;
    for (const auto& [name, value] : flags) p.set(name, value, ParameterOrigin::commandLine());
    return p;
}

const Scene& scene(const std::string& name) {
    static std::map<std::string, std::unique_ptr<Scene>> scenes;
    std::unique_ptr<Scene>& s = scenes[name];
    if (!s) {
        LoadOptions lo;
        lo.targetPatches = 2000;
        lo.width = lo.height = 24;
        s = loadScene(name, lo);
    }
    return *s;
}

std::unique_ptr<Integrator> make(const Scene& s, const Flags& flags) {
    const ParameterSet p = parameters(flags);
    return createIntegrator(s, applyRunParameters(p), p);
}

std::vector<uint8_t> stateOf(const Integrator& integrator) {
    StateWriter out;
    integrator.saveState(out);
    return out.bytes();
}

/// Runs `total` iterations straight and again as `split`, save, load into a
/// fresh integrator, the rest; expects the same image and the same state.
void expectResumeIsExact(const std::string& sceneName, const Flags& flags, int split, int total) {
    const Scene& s = scene(sceneName);
    std::string what = sceneName;
    for (const auto& [name, value] : flags) what += " --" + name + " " + value;
    SCOPED_TRACE(what);
    auto straight = make(s, flags);
    for (int i = 0; i < total; ++i) straight->iterate(i);
    const Film expected = straight->image();
    const std::vector<uint8_t> expectedState = stateOf(*straight);
    straight.reset();  // rand() is global: one sequence of it at a time

    std::vector<uint8_t> saved;
    {
        auto first = make(s, flags);
        for (int i = 0; i < split; ++i) first->iterate(i);
        saved = stateOf(*first);
    }
    auto resumed = make(s, flags);
    StateReader in(saved, "memory");
    resumed->loadState(in);
    in.expectEnd();
    EXPECT_EQ(stateOf(*resumed), saved) << "the loaded state saves differently";
    for (int i = split; i < total; ++i) resumed->iterate(i);
    EXPECT_EQ(resumed->image().pixels(), expected.pixels());
    EXPECT_EQ(stateOf(*resumed), expectedState);
    EXPECT_GT(expected.mean().average(), 0.0f);
}

TEST(Resume, BundleWithEverySequenceIsBitIdentical) {
    for (const std::string& sequence : sequenceNames())
        expectResumeIsExact("cornell", {{"sequence", sequence}}, 5, 11);
    expectResumeIsExact("cornell", {{"sequence", "pcg"}, {"sequence-seed", "9"}}, 5, 11);
}

TEST(Resume, BundleWithEverySchemeAndOptionIsBitIdentical) {
    // 5 + 6 crosses the eye's direct pass of estimate 8 (eye-direct-every) and
    // a D-step walk in its middle; burn-in ends after the split.
    const std::vector<Flags> variants = {
        {},
        {{"scheme", "semi"}},
        {{"scheme", "dstep"}, {"walk-length", "3"}},
        {{"scheme", "semi"}, {"burn-in", "7"}},
        {{"scheme", "dstep"}, {"walk-length", "4"}, {"burn-in", "6"}},
        {{"engine", "painter"}},
        {{"eye", "per-patch"}},
        {{"direct", "bundle"}},
        {{"average-direct", "off"}},
        {{"gather", "patch"}},
        {{"gather-every", "3"}, {"eye-direct-every", "2"}, {"eye-samples", "4"}},
        {{"transfer", "one-way"}, {"seed", "4"}},
    };
    for (const Flags& flags : variants) expectResumeIsExact("cornell", flags, 5, 11);
    expectResumeIsExact("cornell-glossy", {}, 5, 11);
    expectResumeIsExact("cornell-glossy", {{"scheme", "dstep"}, {"walk-length", "3"}}, 4, 9);
}

TEST(Resume, LightMethodsAndPathTracerAreBitIdentical) {
    const std::vector<Flags> variants = {
        {{"method", "light"}},
        {{"method", "light"}, {"scheme", "dstep"}, {"walk-length", "3"}, {"burn-in", "4"}},
        {{"method", "light"}, {"sequence", "halton"}},
        {{"method", "light"}, {"sequence", "rand"}},
        {{"method", "light"}, {"sequence", "strata"}, {"chains", "7"}},
        {{"method", "lighttrace"}},
        {{"method", "lighttrace"}, {"burn-in", "3"}, {"chains", "5"}},
        {{"method", "path"}},
        {{"method", "path"}, {"max-depth", "3"}, {"nee", "off"}},
    };
    for (const Flags& flags : variants) expectResumeIsExact("cornell-glossy", flags, 3, 7);
}

TEST(Resume, AStateOfAnotherSceneOrMethodIsAnInputError) {
    auto bundle = make(scene("cornell"), {});
    bundle->iterate(0);
    const std::vector<uint8_t> saved = stateOf(*bundle);
    LoadOptions lo;
    lo.targetPatches = 3000;
    lo.width = lo.height = 24;
    auto other = loadScene("cornell", lo);
    auto bigger = make(*other, {});
    StateReader in(saved, "c.rbck");
    EXPECT_NE(inputErrorMessage([&] { bigger->loadState(in); }).find("c.rbck: error: checkpoint field 'iteration.L.plus': holds"),
              std::string::npos);
    auto path = make(scene("cornell"), {{"method", "path"}});
    StateReader again(saved, "c.rbck");
    EXPECT_NE(inputErrorMessage([&] { path->loadState(again); }).find("where 'image.count' was expected"), std::string::npos);
}

}  // namespace
}  // namespace rb
