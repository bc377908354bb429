// Checkpoint and resume: k iterations, the state saved, a fresh integrator
// of the same scene and settings that loads it and runs the rest gives the
// image of an uninterrupted run bit for bit, and its whole state saves to
// the same bytes, for every method and every scheme and sequence the
// iterating methods offer. And a resumed run takes the checkpoint's settings
// and refuses others.
#include "rb/render/checkpoint.h"
#include "rb/sampling/sequences.h"
#include "rb/scene/loader.h"
#include "rb/scene/scene_hash.h"
#include "rb/transport/bundle/bundle_iteration.h"
#include "rb/transport/bundle/bundle_test_util.h"
#include "rb/transport/methods.h"
#include "rb/transport/resume.h"

#include "rb/testing/errors.h"
#include "rb/testing/temp_dir.h"

#include <gtest/gtest.h>

#include <map>
#include <tuple>

namespace rb {
namespace {

using test::inputErrorMessage;

using Flags = std::map<std::string, std::string>;

ParameterSet parameters(const Flags& flags) {
    ParameterSet p;
    for (const auto& [name, value] : flags) p.set(name, value, ParameterOrigin::commandLine());
    return p;
}

/// The scene at size² pixels and about `patches` patches; by default fewer
/// pixels than patches, so the bundle eye defers nothing.
const Scene& scene(const std::string& name, int size = 24, int patches = 2000) {
    static std::map<std::tuple<std::string, int, int>, std::unique_ptr<Scene>> scenes;
    std::unique_ptr<Scene>& s = scenes[{name, size, patches}];
    if (!s) {
        LoadOptions lo;
        lo.targetPatches = patches;
        lo.width = lo.height = size;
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
void expectResumeIsExact(const Scene& s, const std::string& sceneName, const Flags& flags, int split, int total) {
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

void expectResumeIsExact(const std::string& sceneName, const Flags& flags, int split, int total, int size = 24,
                         int patches = 2000) {
    expectResumeIsExact(scene(sceneName, size, patches), sceneName, flags, split, total);
}

TEST(Resume, TheEyesDeferredSumsCrossTheSplit) {
    // 48² pixels for about 600 patches: the eye defers the walls' samples.
    const Scene& s = scene("cornell-glossy", 48, 600);
    EXPECT_TRUE(BundleIteration(s, RenderSettings(), BundleOptions()).eyeDefers());
    expectResumeIsExact("cornell-glossy", {}, 5, 11, 48, 600);  // pending since the start
    expectResumeIsExact("cornell-glossy", {{"eye-retrace-every", "3"}}, 5, 11, 48, 600);  // flushed on both sides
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
        {{"gather-from", "0"}, {"gather-every", "3"}, {"eye-direct-every", "2"}, {"eye-samples", "4"}},
        // The gather's first pass after the split.
        {{"gather-from", "7"}, {"gather-every", "2"}},
        // Retraces before and after the split, of every layer and several times over.
        {{"eye-retrace-every", "1"}, {"eye-samples", "4"}},
        {{"eye-retrace-every", "2"}},
        {{"transfer", "one-way"}, {"seed", "4"}},
        // The final gather from estimate 3: its cache and sums cross the split.
        {{"final-gather-from", "3"}},
        {{"final-gather-from", "2"}, {"final-gather-every", "2"}, {"final-gather-shrink", "0"}},
        {{"final-gather", "off"}},
    };
    for (const Flags& flags : variants) expectResumeIsExact("cornell", flags, 5, 11);
    expectResumeIsExact("cornell-glossy", {}, 5, 11);
    // The glossy patches' last shadow samples, cast at 4, are sent again after the split.
    expectResumeIsExact("cornell-glossy", {{"patch-direct-every", "4"}}, 5, 11);
    expectResumeIsExact("cornell-glossy", {{"scheme", "dstep"}, {"walk-length", "3"}}, 4, 9);
    // Diffuse patches lit on both sides (second sums given before and after
    // the split) and kept samples from lamps of different Le.
    const auto twoSided = test::litOnBothSides(400, 24);
    expectResumeIsExact(*twoSided, "lit on both sides", {}, 5, 11);
    expectResumeIsExact(*twoSided, "lit on both sides", {{"patch-direct-every", "3"}}, 5, 11);
    // The final gather's back sums, given before and after the split.
    expectResumeIsExact(*twoSided, "lit on both sides", {{"final-gather", "on"}, {"final-gather-from", "0"}}, 5, 11);
    // D-step's final gather holds a walk apart until it is complete: split in a walk's middle.
    expectResumeIsExact("cornell-glossy", {{"scheme", "dstep"}, {"walk-length", "3"}, {"final-gather-from", "0"}}, 4, 9);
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

// The checkpoint file around the state: the settings it records are those
// of a resumed run that gives none, a budget given replaces its own, and a
// value given otherwise is refused in one line naming the flag.
TEST(Resume, TheRunTakesTheCheckpointsSettingsAndRefusesOthers) {
    test::TempDir dir("resume");
    const Scene& s = scene("cornell");
    const std::string file = dir.path("c.rbck");
    RunParameters first = checkRun(parameters({{"seed", "3"}, {"gather-radius", "1.0"}, {"iterations", "4"}}), true);
    completeBudget(first);
    auto integrator = createIntegrator(s, first.settings, first.parameters);
    for (int i = 0; i < 4; ++i) integrator->iterate(i);
    writeCheckpoint(file, {sceneHashHex(s), checkpointSettings(first), 4, 1.5}, *integrator);

    const Checkpoint checkpoint(file);
    EXPECT_EQ(checkpoint.info().iterations, 4);
    EXPECT_EQ(checkpoint.info().seconds, 1.5);
    RunParameters same = resolveResumedRun({}, true, "cornell", checkpoint);
    EXPECT_EQ(same.settings.seed, 3u);
    EXPECT_EQ(same.settings.iterations, 4);
    checkResumedScene(s, checkpoint);
    auto resumed = createIntegrator(s, same.settings, same.parameters);
    checkpoint.restore(*resumed);
    EXPECT_EQ(resumed->image().pixels(), integrator->image().pixels());

    RunParameters longer = resolveResumedRun(parameters({{"iterations", "10"}, {"seed", "3"}, {"gather-radius", "1"}}),
                                             true, "cornell", checkpoint);
    EXPECT_EQ(longer.settings.iterations, 10);
    completeBudget(longer);
    checkResumedBudget(longer, checkpoint);
    RunParameters timed = resolveResumedRun(parameters({{"time", "60"}}), true, "cornell", checkpoint);
    EXPECT_EQ(timed.settings.iterations, 0);
    EXPECT_EQ(timed.settings.timeSeconds, 60);

    EXPECT_EQ(inputErrorMessage([&] { resolveResumedRun(parameters({{"seed", "4"}}), true, "cornell", checkpoint); }),
              file + ": error: --seed: 4 differs from the checkpoint's 3 (a resumed run keeps the checkpoint's "
                     "settings; only --iterations and --time may change)");
    EXPECT_EQ(inputErrorMessage([&] { resolveResumedRun(parameters({{"engine", "painter"}}), true, "cornell", checkpoint); }),
              file + ": error: --engine: painter differs from the checkpoint's exact (a resumed run keeps the "
                     "checkpoint's settings; only --iterations and --time may change)");
    EXPECT_NE(inputErrorMessage([&] { resolveResumedRun(parameters({{"method", "path"}}), true, "cornell", checkpoint); })
                  .find("--method: path differs from the checkpoint's bundle"),
              std::string::npos);
    RunParameters fewer = resolveResumedRun(parameters({{"iterations", "3"}}), true, "cornell", checkpoint);
    EXPECT_EQ(inputErrorMessage([&] { checkResumedBudget(fewer, checkpoint); }),
              "error: --iterations: 3 is fewer than the 4 iterations of the checkpoint " + file);
    EXPECT_NE(inputErrorMessage([&] { checkResumedScene(scene("cornell-glossy"), checkpoint); })
                  .find(file + ": error: the scene differs from the checkpoint's (scene hash "),
              std::string::npos);
}

}  // namespace
}  // namespace rb
