// The checkpoint file: what is written reads back; a file cut short at any
// byte, any byte damaged, or something else entirely is an InputError that
// names the file and what is wrong, never a crash. And the render loop
// resumes where the checkpoint left off.
#include "rb/render/checkpoint.h"
#include "rb/render/render_loop.h"

#include "rb/core/error.h"
#include "rb/core/fnv1a.h"
#include "rb/testing/errors.h"
#include "rb/testing/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

namespace rb {
namespace {

using test::inputErrorMessage;

/// An integrator whose state is its count and one sum; its image is the count.
class CountingIntegrator final : public Integrator {
public:
    explicit CountingIntegrator(int sleepMs = 0) : m_sleepMs(sleepMs) { m_sum = ImageSum(2); }
    void iterate(int64_t index) override {
        EXPECT_EQ(index, m_sum.count);
        if (m_sleepMs > 0) std::this_thread::sleep_for(std::chrono::milliseconds(m_sleepMs));
        m_sum.sums[0] += double(index);
        ++m_sum.count;
    }
    Film image() const override {
        Film f(1, 1);
        f[0] = Rgb(float(m_sum.count));
        return f;
    }
    std::vector<const ImageSum*> imageSums() const override { return {&m_sum}; }
    int64_t estimateCount() const override { return m_sum.count; }
    std::string describe() const override { return "counting"; }
    void saveState(StateWriter& out) const override { out.state("sum", m_sum); }
    void loadState(StateReader& in) override { in.state("sum", m_sum); }
    ImageSum m_sum;
    int m_sleepMs;
};

std::vector<uint8_t> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

CheckpointInfo sampleInfo() {
    CheckpointInfo info;
    info.sceneHash = "0123456789abcdef";
    info.settings.set("seed", int64_t(3), ParameterOrigin::commandLine());
    info.settings.set("gather-radius", std::string("1.5"), ParameterOrigin::commandLine());
    info.iterations = 5;
    info.seconds = 2.25;
    return info;
}

/// The checkpoint of one iteration at `path`; its bytes.
std::vector<uint8_t> writeOneIteration(const std::string& path) {
    CountingIntegrator it;
    it.iterate(0);
    writeCheckpoint(path, sampleInfo(), it);
    return readBytes(path);
}

TEST(Checkpoint, WhatIsWrittenReadsBack) {
    test::TempDir dir("checkpoint");
    const std::string file = dir.path("a.rbck");
    CountingIntegrator it;
    for (int i = 0; i < 5; ++i) it.iterate(i);
    writeCheckpoint(file, sampleInfo(), it);
    const Checkpoint c(file);
    EXPECT_EQ(c.info().sceneHash, "0123456789abcdef");
    EXPECT_EQ(c.info().iterations, 5);
    EXPECT_EQ(c.info().seconds, 2.25);
    EXPECT_EQ(c.info().ranks, 1u);
    EXPECT_EQ(c.info().rank, 0u);
    EXPECT_EQ(c.info().settings.toJson(), sampleInfo().settings.toJson());
    EXPECT_EQ(c.info().settings.origin("seed")->kind, ParameterOrigin::Kind::Checkpoint);
    CountingIntegrator fresh;
    c.restore(fresh);
    EXPECT_EQ(fresh.m_sum.count, 5);
    EXPECT_EQ(fresh.m_sum.sums, it.m_sum.sums);
    // No temporary beside it.
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(file).parent_path()))
        EXPECT_EQ(e.path().filename(), "a.rbck");
}

TEST(Checkpoint, EveryTruncationAndEveryDamagedByteIsOneNamedInputError) {
    test::TempDir dir("checkpoint");
    const std::string good = dir.path("good.rbck"), bad = dir.path("bad.rbck");
    const std::vector<uint8_t> bytes = writeOneIteration(good);
    ASSERT_GT(bytes.size(), 41u);
    const auto openAndRestore = [&] {
        const Checkpoint c(bad);
        CountingIntegrator fresh;
        c.restore(fresh);
    };
    for (size_t n = 0; n < bytes.size(); ++n) {
        writeBytes(bad, std::vector<uint8_t>(bytes.begin(), bytes.begin() + std::ptrdiff_t(n)));
        const std::string e = inputErrorMessage(openAndRestore);
        EXPECT_EQ(e.rfind(bad + ": error: ", 0), 0u) << n << " bytes: " << e;
    }
    for (size_t i = 0; i < bytes.size(); ++i) {
        std::vector<uint8_t> damaged = bytes;
        damaged[i] ^= 0x40;
        writeBytes(bad, damaged);
        const std::string e = inputErrorMessage(openAndRestore);
        EXPECT_EQ(e.rfind(bad + ": error: ", 0), 0u) << "byte " << i << ": " << e;
    }
    writeBytes(bad, std::vector<uint8_t>(bytes.begin(), bytes.end() - 1));
    EXPECT_EQ(inputErrorMessage(openAndRestore),
              bad + ": error: checkpoint is truncated: its header announces " + std::to_string(bytes.size() - 40) +
                  " bytes of state, the file holds " + std::to_string(bytes.size() - 41));
    std::vector<uint8_t> flipped = bytes;
    flipped.back() ^= 1;
    writeBytes(bad, flipped);
    EXPECT_EQ(inputErrorMessage(openAndRestore),
              bad + ": error: checkpoint is damaged: its checksum does not match its contents");
    std::vector<uint8_t> later = bytes;
    later[8] = uint8_t(kCheckpointVersion + 1);
    writeBytes(bad, later);
    EXPECT_EQ(inputErrorMessage(openAndRestore),
              bad + ": error: checkpoint format version " + std::to_string(kCheckpointVersion + 1) +
                  "; this raybundle reads version " + std::to_string(kCheckpointVersion));
}

TEST(Checkpoint, AFileThatIsNoCheckpointIsNamed) {
    test::TempDir dir("checkpoint");
    const std::string text = dir.write("scene.rbck", "{\"camera\": {}, \"objects\": [1, 2, 3], \"materials\": {}}\n");
    EXPECT_EQ(inputErrorMessage([&] { Checkpoint c(text); }),
              text + ": error: not a raybundle checkpoint (its first bytes are not the checkpoint signature)");
    const std::string missing = dir.path("missing.rbck");
    EXPECT_EQ(inputErrorMessage([&] { Checkpoint c(missing); }).rfind(missing + ": error: cannot read checkpoint: ", 0),
              0u);
    const std::string folder = std::filesystem::path(text).parent_path().string();
    EXPECT_NE(inputErrorMessage([&] { Checkpoint c(folder); }).find(": error: cannot read checkpoint: "), std::string::npos);
}

TEST(Checkpoint, TheStateOfAnotherIntegratorIsRefused) {
    test::TempDir dir("checkpoint");
    const std::string file = dir.path("a.rbck");
    writeOneIteration(file);
    const Checkpoint c(file);
    class Other final : public Integrator {
    public:
        void iterate(int64_t) override {}
        Film image() const override { return {}; }
        std::vector<const ImageSum*> imageSums() const override { return {}; }
        int64_t estimateCount() const override { return 0; }
        std::string describe() const override { return "other"; }
        void loadState(StateReader& in) override { in.value<int64_t>("count"); }
    } other;
    EXPECT_EQ(inputErrorMessage([&] { c.restore(other); }),
              file + ": error: checkpoint holds the field 'integrator.sum.count' where 'integrator.count' was expected "
                     "(a checkpoint of another method or build)");
}

/// A one-rank file's record remade as rank `rank`'s of `ranks`, with its
/// checksum: the records of a file an MPI run writes (ranks.h), without MPI.
std::vector<uint8_t> recordOf(std::vector<uint8_t> record, uint32_t ranks, uint32_t rank) {
    std::memcpy(record.data() + 12, &ranks, 4);
    std::memcpy(record.data() + 16, &rank, 4);
    Fnv1a sum;
    sum.bytes(record.data() + 40, record.size() - 40);
    sum.bytes(record.data() + 8, 24);
    const uint64_t checksum = sum.result();
    std::memcpy(record.data() + 32, &checksum, 8);
    return record;
}

TEST(Checkpoint, AFileOfSeveralRanksIsRefusedByOneRankAndItsRecordsMustBeInRankOrder) {
    test::TempDir dir("checkpoint");
    const std::string two = dir.path("two.rbck");
    const std::vector<uint8_t> record = writeOneIteration(dir.path("one.rbck"));
    std::vector<uint8_t> bytes = recordOf(record, 2, 0);
    const std::vector<uint8_t> second = recordOf(record, 2, 1);
    bytes.insert(bytes.end(), second.begin(), second.end());
    writeBytes(two, bytes);
    EXPECT_EQ(inputErrorMessage([&] { Checkpoint c(two); }),
              two + ": error: checkpoint of 2 ranks; this run has 1 (resume it with mpirun -np 2)");
    std::vector<uint8_t> swapped = second;
    swapped.insert(swapped.end(), second.begin(), second.end());
    writeBytes(two, swapped);
    EXPECT_EQ(inputErrorMessage([&] { Checkpoint c(two); }),
              two + ": error: checkpoint is damaged: the state of rank 0 of 2 is marked rank 1 of 2");
}

TEST(RenderLoop, AResumedRunStartsAtItsCheckpointAndCountsItsTime) {
    CountingIntegrator it;
    for (int i = 0; i < 4; ++i) it.iterate(i);
    RenderSettings s;
    s.iterations = 10;
    s.quiet = true;
    RunCheckpoints state;
    state.done = 4;
    state.seconds = 100;
    RenderStats stats = runProgressive(it, s, {}, {}, 1, nullptr, state);
    EXPECT_EQ(stats.iterations, 10);
    EXPECT_EQ(it.m_sum.count, 10);
    EXPECT_GE(stats.seconds, 100);
    // A budget the checkpoint has already spent: no iteration.
    s.iterations = 10;
    state.done = 10;
    stats = runProgressive(it, s, {}, {}, 1, nullptr, state);
    EXPECT_EQ(stats.iterations, 10);
    EXPECT_EQ(it.m_sum.count, 10);
    s.iterations = 0;
    s.timeSeconds = 50;  // less than the checkpoint's 100 s
    stats = runProgressive(it, s, {}, {}, 1, nullptr, state);
    EXPECT_EQ(it.m_sum.count, 10);
}

TEST(RenderLoop, SavesTheStateAfterIterationsButNotTheLast) {
    CountingIntegrator it(/*sleepMs=*/1);
    RenderSettings s;
    s.iterations = 5;
    s.quiet = true;
    RunCheckpoints state;
    std::vector<int64_t> saved;
    state.save = [&](int64_t done, double seconds) {
        EXPECT_EQ(done, it.m_sum.count);
        EXPECT_GT(seconds, 0);
        saved.push_back(done);
    };
    state.everySeconds = 1e-6;  // less than an iteration's 1 ms
    runProgressive(it, s, {}, {}, 1, nullptr, state);
    EXPECT_EQ(saved, (std::vector<int64_t>{1, 2, 3, 4}));
}

}  // namespace
}  // namespace rb
