// The checkpoint archive: what is written comes back bit for bit, and a
// reader that meets anything else (another field, another count, missing
// bytes) throws an InputError naming the file and the field, never crashes.
#include "rb/core/state_archive.h"

#include "rb/core/error.h"
#include "rb/testing/errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rb {
namespace {

using test::inputErrorMessage;

StateWriter sample() {
    StateWriter w;
    w.value("count", int64_t(-7));
    w.value("index", uint64_t(1) << 60);
    w.value("on", true);
    {
        auto s = w.section("chain");
        w.value("q", std::nextafter(1.0, 2.0));
        w.values("L", std::vector<Rgb>{{1, 2, 3}, {-0.0f, std::numeric_limits<float>::denorm_min(), 5}});
        auto inner = w.section("rng");
        w.text("state", "1 2 3");
    }
    w.values("state", std::vector<uint16_t>{0x330e, 7, 9});
    w.text("empty", "");
    return w;
}

TEST(StateArchive, WhatIsWrittenReadsBackBitForBit) {
    const StateWriter w = sample();
    StateReader r(w.bytes(), "a.rbck");
    EXPECT_EQ(r.value<int64_t>("count"), -7);
    EXPECT_EQ(r.value<uint64_t>("index"), uint64_t(1) << 60);
    EXPECT_TRUE(r.flag("on"));
    {
        auto s = r.section("chain");
        EXPECT_EQ(r.value<double>("q"), std::nextafter(1.0, 2.0));
        std::vector<Rgb> L(2);
        r.values("L", L);
        EXPECT_EQ(L[0], Rgb(1, 2, 3));
        EXPECT_TRUE(std::signbit(L[1].r));
        EXPECT_EQ(L[1].g, std::numeric_limits<float>::denorm_min());
        auto inner = r.section("rng");
        EXPECT_EQ(r.text("state"), "1 2 3");
    }
    std::vector<uint16_t> state(3);
    r.values("state", state);
    EXPECT_EQ(state, (std::vector<uint16_t>{0x330e, 7, 9}));
    EXPECT_EQ(r.text("empty"), "");
    r.expectEnd();
}

TEST(StateArchive, AnotherFieldKindOrCountIsNamed) {
    const StateWriter w = sample();
    {
        StateReader r(w.bytes(), "a.rbck");
        EXPECT_EQ(inputErrorMessage([&] { r.value<int64_t>("counter"); }),
                  "a.rbck: error: checkpoint holds the field 'count' where 'counter' was expected (a checkpoint of "
                  "another method or build)");
    }
    {
        StateReader r(w.bytes(), "a.rbck");
        EXPECT_EQ(inputErrorMessage([&] { r.value<uint64_t>("count"); }),
                  "a.rbck: error: checkpoint field 'count': holds i64 values, expected u64");
    }
    {
        StateReader r(w.bytes(), "a.rbck");
        r.value<int64_t>("count");
        r.value<uint64_t>("index");
        r.flag("on");
        auto s = r.section("chain");
        r.value<double>("q");
        std::vector<Rgb> L(3);
        EXPECT_EQ(inputErrorMessage([&] { r.values("L", L); }),
                  "a.rbck: error: checkpoint field 'chain.L': holds 6 values, expected 9");
    }
    {
        StateReader r(w.bytes(), "a.rbck");
        r.value<int64_t>("count");
        EXPECT_NE(inputErrorMessage([&] { r.expectEnd(); }).find("bytes after its last field"), std::string::npos);
    }
}

TEST(StateArchive, AFlagIsZeroOrOne) {
    StateWriter w;
    w.value("on", uint8_t(2));
    StateReader r(w.bytes(), "f.rbck");
    EXPECT_EQ(inputErrorMessage([&] { r.flag("on"); }), "f.rbck: error: checkpoint field 'on': holds 2, expected 0 or 1");
}

// Every prefix of the bytes, and every byte changed: an InputError or the
// values themselves, never a read past the end (the ASan build checks).
TEST(StateArchive, EveryTruncationAndEveryDamagedByteIsAnInputErrorOrReadsSafely) {
    const StateWriter w = sample();
    const auto readAll = [](std::span<const uint8_t> bytes) {
        StateReader r(bytes, "t.rbck");
        r.value<int64_t>("count");
        r.value<uint64_t>("index");
        r.flag("on");
        {
            auto s = r.section("chain");
            r.value<double>("q");
            std::vector<Rgb> L(2);
            r.values("L", L);
            auto inner = r.section("rng");
            r.text("state");
        }
        std::vector<uint16_t> state(3);
        r.values("state", state);
        r.text("empty");
        r.expectEnd();
    };
    const std::vector<uint8_t>& all = w.bytes();
    for (size_t n = 0; n < all.size(); ++n) {
        const std::vector<uint8_t> prefix(all.begin(), all.begin() + std::ptrdiff_t(n));
        const std::string e = inputErrorMessage([&] { readAll(prefix); });
        EXPECT_EQ(e.rfind("t.rbck: error: checkpoint", 0), 0u) << n << ": " << e;
    }
    for (size_t i = 0; i < all.size(); ++i) {
        std::vector<uint8_t> damaged = all;
        damaged[i] ^= 0xff;
        try {
            readAll(damaged);
        } catch (const InputError&) {
        }
    }
}

}  // namespace
}  // namespace rb
