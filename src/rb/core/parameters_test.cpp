// The parameter set: typed reads through a spec, errors at the value's
// origin, unused values reported, the CLI-over-scene priority and the JSON
// round trip.
#include "rb/core/option_table.h"
#include "rb/core/parameters.h"

#include "rb/testing/errors.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace rb {
namespace {

const ParameterSpec kRadius{"gather-radius", ParameterType::Float, 0, 16, {}, "0.5", "radius"};
const ParameterSpec kEvery{"gather-every", ParameterType::Int, 0, 100, {}, "0", "every"};
const ParameterSpec kEngine{"engine", ParameterType::String, 0, 0, {"exact", "painter"}, "exact", "engine"};
const ParameterSpec kAverage{"average-direct", ParameterType::Bool, 0, 0, {}, "on", "average"};

using test::inputErrorMessage;

TEST(Parameters, TextFromTheCommandLineIsReadByTheSpecsType) {
    ParameterSet set;
    set.set("gather-radius", std::string("1.5"), ParameterOrigin::commandLine());
    set.set("gather-every", std::string("4"), ParameterOrigin::commandLine());
    set.set("engine", std::string("painter"), ParameterOrigin::commandLine());
    set.set("average-direct", std::string("off"), ParameterOrigin::commandLine());
    EXPECT_EQ(std::get<double>(*set.read(kRadius)), 1.5);
    EXPECT_EQ(std::get<int64_t>(*set.read(kEvery)), 4);
    EXPECT_EQ(std::get<std::string>(*set.read(kEngine)), "painter");
    EXPECT_EQ(std::get<bool>(*set.read(kAverage)), false);
    EXPECT_FALSE(set.read(ParameterSpec{"absent"}).has_value());
    EXPECT_NO_THROW(set.reportUnused([](const std::string&) { return "unused"; }));
}

TEST(Parameters, BadValuesNameTheirOriginAndTheProblem) {
    ParameterSet set;
    set.set("gather-radius", std::string("nan"), ParameterOrigin::commandLine());
    set.set("gather-every", 3.5, ParameterOrigin::sceneFile(FileLoc{"s.json", 12, 5}));
    set.set("engine", std::string("zbuffer"), ParameterOrigin::keyword());
    set.set("average-direct", std::string("maybe"), ParameterOrigin::commandLine());
    EXPECT_EQ(inputErrorMessage([&] { set.read(kRadius); }), "error: --gather-radius: nan is not a finite number");
    EXPECT_EQ(inputErrorMessage([&] { set.read(kEvery); }), "s.json:12:5: error: render.gather-every: \"3.5\" is not an integer");
    EXPECT_EQ(inputErrorMessage([&] { set.read(kEngine); }),
              "error: engine: unknown value \"zbuffer\" (available: exact, painter)");
    EXPECT_NE(inputErrorMessage([&] { set.read(kAverage); }).find("--average-direct: expected on or off"), std::string::npos);
    set.set("gather-every", int64_t(101), ParameterOrigin::keyword());
    EXPECT_EQ(inputErrorMessage([&] { set.read(kEvery); }), "error: gather_every: must be in [0, 100], got 101");
    set.set("gather-every", std::string("99999999999999999999"), ParameterOrigin::commandLine());
    EXPECT_NE(inputErrorMessage([&] { set.read(kEvery); }).find("is not an integer"), std::string::npos);
    for (const char* text : {"1e9", "3.0", "0x3", ""}) {
        set.set("gather-every", std::string(text), ParameterOrigin::commandLine());
        EXPECT_NE(inputErrorMessage([&] { set.read(kEvery); }).find("is not an integer"), std::string::npos) << text;
    }
}

TEST(Parameters, WhatNobodyReadIsAnErrorAtItsOrigin) {
    ParameterSet set;
    set.set("gather-radius", 1.0, ParameterOrigin::commandLine());
    set.set("max-depth", int64_t(3), ParameterOrigin::sceneFile(FileLoc{"s.json", 4, 3}));
    set.read(kRadius);
    auto why = [](const std::string& name) { return name + " is not a parameter of method bundle"; };
    EXPECT_EQ(inputErrorMessage([&] { set.reportUnused(why); }),
              "s.json:4:3: error: render.max-depth: max-depth is not a parameter of method bundle");
    set.markRead("max-depth");
    EXPECT_NO_THROW(set.reportUnused(why));
}

TEST(Parameters, TheHigherSourceWinsAndMissingOnesComeFromTheLower) {
    ParameterSet cli, scene;
    cli.set("gather-radius", std::string("2"), ParameterOrigin::commandLine());
    scene.set("gather-radius", 1.0, ParameterOrigin::sceneFile(FileLoc{"s.json", 3, 1}));
    scene.set("gather-every", int64_t(4), ParameterOrigin::sceneFile(FileLoc{"s.json", 4, 1}));
    cli.addMissing(scene);
    EXPECT_EQ(std::get<double>(*cli.read(kRadius)), 2.0);
    EXPECT_EQ(cli.origin("gather-radius")->kind, ParameterOrigin::Kind::CommandLine);
    EXPECT_EQ(std::get<int64_t>(*cli.read(kEvery)), 4);
    EXPECT_EQ(cli.origin("gather-every")->loc.line, 4);
}

TEST(Parameters, JsonRoundTripKeepsNamesAndTypes) {
    ParameterSet set;
    set.set("a", true, ParameterOrigin::commandLine());
    set.set("b", int64_t(-3), ParameterOrigin::commandLine());
    set.set("c", 0.25, ParameterOrigin::commandLine());
    set.set("d", std::string("x"), ParameterOrigin::commandLine());
    const nlohmann::json j = set.toJson();
    ParameterSet back = ParameterSet::fromJson(j, ParameterOrigin::checkpoint(FileLoc{"c.ckpt"}));
    EXPECT_EQ(back.toJson(), j);
    EXPECT_EQ(back.names(), set.names());
    EXPECT_EQ(back.origin("c")->kind, ParameterOrigin::Kind::Checkpoint);
    EXPECT_THROW(ParameterSet::fromJson(nlohmann::json::parse(R"({"a": [1]})"), ParameterOrigin::commandLine()),
                 InputError);
}

TEST(Parameters, ComponentErrorsMoveToTheOriginOfTheirParameter) {
    ParameterSet set;
    set.set("scheme", std::string("semi"), ParameterOrigin::sceneFile(FileLoc{"s.json", 9, 2}));
    try {
        throw ParameterError("scheme", "needs a diffuse scene");
    } catch (const ParameterError& e) {
        EXPECT_EQ(std::string(e.what()), "error: scheme: needs a diffuse scene");
        EXPECT_EQ(inputErrorMessage([&] { set.rethrow(e); }), "s.json:9:2: error: render.scheme: needs a diffuse scene");
    }
}

struct Demo {
    int count = 3;
    float scale = 0.5f;
    bool on = true;
    enum class Mode { A, B } mode = Mode::B;
};

TEST(OptionTable, RowsBindMembersAndTakeTheirDefaultsFromTheStruct) {
    const OptionTable<Demo> table = {
        numberOption<Demo>("count", &Demo::count, 1, 10, "count"),
        numberOption<Demo>("scale", &Demo::scale, 0, 1, "scale"),
        switchOption<Demo>("on", &Demo::on, "on"),
        choiceOption<Demo>("mode", &Demo::mode, {{"a", Demo::Mode::A}, {"b", Demo::Mode::B}}, "mode"),
    };
    EXPECT_EQ(table[0].spec.defaultText, "3");
    EXPECT_EQ(table[1].spec.defaultText, "0.5");
    EXPECT_EQ(table[2].spec.defaultText, "on");
    EXPECT_EQ(table[3].spec.defaultText, "b");
    ParameterSet set;
    set.set("count", std::string("7"), ParameterOrigin::commandLine());
    set.set("mode", std::string("a"), ParameterOrigin::commandLine());
    const Demo d = readOptions(table, set);
    EXPECT_EQ(d.count, 7);
    EXPECT_EQ(d.scale, 0.5f);
    EXPECT_EQ(d.mode, Demo::Mode::A);
    EXPECT_EQ(table[3].show(d), "a");
    set.set("count", std::string("11"), ParameterOrigin::commandLine());
    EXPECT_THROW(readOptions(table, set), InputError);
}

}  // namespace
}  // namespace rb
