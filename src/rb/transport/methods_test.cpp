// The method table: parameters reach the option structs through their rows,
// bad and foreign values fail at their origin, and building through the
// table gives the same image as building directly.
#include "rb/scene/loader.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/methods.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include "rb/testing/errors.h"

#include <gtest/gtest.h>

#include <set>

namespace rb {
namespace {

using test::inputErrorMessage;

std::unique_ptr<Scene> furnace() {
    LoadOptions lo;
    lo.width = lo.height = 8;
    return loadScene("furnace", lo);
}

TEST(Methods, EveryParameterHasOneNameADocAndADefault) {
    for (const Method& m : methods()) {
        std::set<std::string> names;
        for (const ParameterSpec& s : m.parameters) {
            EXPECT_TRUE(names.insert(s.name).second) << m.name << ": " << s.name << " twice";
            EXPECT_FALSE(s.doc.empty()) << m.name << ": " << s.name;
            EXPECT_FALSE(s.defaultText.empty()) << m.name << ": " << s.name;
            for (const auto& row : runParameters()) EXPECT_NE(row.spec.name, s.name) << "shadows a run parameter";
        }
        EXPECT_GT(m.defaultIterations, 0) << m.name;
        EXPECT_TRUE(m.create) << m.name;
    }
    EXPECT_EQ(methodNames().front(), "bundle");
}

TEST(Methods, AParameterReachesItsMemberAndABadOneFailsAtItsOrigin) {
    auto scene = furnace();
    ParameterSet p;
    p.set("shadow-area-fraction", std::string("1"), ParameterOrigin::commandLine());
    RenderSettings r = applyRunParameters(p);
    EXPECT_NE(createIntegrator(*scene, r, p)->describe().find("shadow-area-fraction=1 "), std::string::npos);
    p.set("shadow-area-fraction", 1.5, ParameterOrigin::sceneFile(FileLoc{"s.json", 3, 7}));
    EXPECT_EQ(inputErrorMessage([&] { createIntegrator(*scene, r, p); }),
              "s.json:3:7: error: render.shadow-area-fraction: must be in [0, 1], got 1.5");
}

TEST(Methods, AParameterOfAnotherMethodNamesItsMethods) {
    auto scene = furnace();
    ParameterSet p;
    p.set("max-depth", std::string("3"), ParameterOrigin::commandLine());
    EXPECT_EQ(inputErrorMessage([&] { createIntegrator(*scene, applyRunParameters(p), p); }),
              "error: --max-depth: not a parameter of method bundle (it is one of path)");
    p.set("method", std::string("raytrace"), ParameterOrigin::keyword());
    EXPECT_NE(inputErrorMessage([&] { applyRunParameters(p); }).find("method: unknown method \"raytrace\" (available: bundle"),
              std::string::npos);
}

TEST(Methods, AComponentsErrorMovesToTheParametersOrigin) {
    LoadOptions lo;
    lo.width = lo.height = 8;
    auto glossy = loadScene("cornell-glossy", lo);
    ParameterSet p;
    p.set("scheme", std::string("semi"), ParameterOrigin::sceneFile(FileLoc{"g.json", 9, 2}));
    EXPECT_NE(inputErrorMessage([&] { createIntegrator(*glossy, applyRunParameters(p), p); })
                  .find("g.json:9:2: error: render.scheme: semi-iteration needs"),
              std::string::npos);
}

TEST(Methods, BuildingThroughTheTableGivesTheSameImage) {
    auto scene = furnace();
    RenderSettings r;
    r.seed = 5;
    ParameterSet none;
    auto viaTable = createIntegrator(*scene, r, none);
    auto direct = makeBundleIntegrator(*scene, r);
    ParameterSet path;
    path.set("method", std::string("path"), ParameterOrigin::commandLine());
    RenderSettings rp = applyRunParameters(path, r);
    auto pathViaTable = createIntegrator(*scene, rp, path);
    auto pathDirect = makePathTracer(*scene, rp);
    for (int i = 0; i < 4; ++i) {
        viaTable->iterate(i);
        direct->iterate(i);
        pathViaTable->iterate(i);
        pathDirect->iterate(i);
    }
    EXPECT_EQ(viaTable->image().pixels(), direct->image().pixels());
    EXPECT_EQ(pathViaTable->image().pixels(), pathDirect->image().pixels());
}

}  // namespace
}  // namespace rb
