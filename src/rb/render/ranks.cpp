#include "rb/render/ranks.h"

#include "rb/core/check.h"
#include "rb/core/error.h"
#include "rb/image/image_sum.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <thread>

#ifdef RB_HAVE_MPI
#include <mpi.h>
#endif

namespace rb {

bool launchedByMpirun() { return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK"); }

// Without MPI a run has one rank (MpiSession refuses mpirun), and one rank
// makes no MPI call.

struct Ranks::Round {
    /// rank 0's time up, the signal, rank 0's write and display, a rank still
    /// iterating, rank 0's save: MAX over the ranks.
    int values[6] = {};
    bool open = false;
#ifdef RB_HAVE_MPI
    MPI_Request request = MPI_REQUEST_NULL;
#endif
};

Ranks::Ranks() : m_round(std::make_unique<Round>()) {}
Ranks::~Ranks() = default;

LoopDecision Ranks::agree(const LoopState& mine) {
    if (m_size == 1) return {mine.iterationsDone || mine.timeUp, mine.signal, mine.write, mine.display, mine.save};
#ifdef RB_HAVE_MPI
    Round& round = *m_round;
    if (!round.open) {
        round.values[0] = root() && mine.timeUp;
        round.values[1] = mine.signal;
        round.values[2] = root() && mine.write;
        round.values[3] = root() && mine.display;
        round.values[4] = !mine.iterationsDone;
        round.values[5] = root() && mine.save;
        MPI_Iallreduce(MPI_IN_PLACE, round.values, 6, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &round.request);
        round.open = true;
        // Looked at after the next iteration, unless there is none to do.
        if (!mine.iterationsDone) return {};
    }
    int complete = 0;
    MPI_Test(&round.request, &complete, MPI_STATUS_IGNORE);
    if (!complete) {
        // A rank that is done comes back at once with a fresh state (its clock,
        // a signal): let it poll gently, not at full speed on a core the others may need.
        if (mine.iterationsDone) std::this_thread::sleep_for(std::chrono::microseconds(200));
        return {};
    }
    round.open = false;
    const int* v = round.values;
    return {v[0] != 0 || v[4] == 0, v[1], v[2] != 0, v[3] != 0, v[5] != 0};
#else
    RB_CHECK(false);
    return {};
#endif
}

Film Ranks::combine(const Film& image, const RankCounts& counts) {
    m_combined = {counts};
    // ImageMerge of one image is that image: n·x/n rounds back to x.
    if (m_size == 1) return image;
#ifdef RB_HAVE_MPI
    constexpr int kTag = 14;  // the issue that brought ranks in
    const int values = int(3 * image.size());
    if (!root()) {
        int64_t header[4] = {counts.iterations, counts.estimates, image.width(), image.height()};
        MPI_Send(header, 4, MPI_INT64_T, 0, kTag, MPI_COMM_WORLD);
        MPI_Send(image.pixels().data(), values, MPI_FLOAT, 0, kTag, MPI_COMM_WORLD);
        return Film();
    }
    // One image at a time, in rank order: rank 0 holds only the sum.
    ImageMerge merge;
    merge.add(image, counts.estimates);
    Film other(image.width(), image.height());
    for (int r = 1; r < m_size; ++r) {
        int64_t header[4];
        MPI_Recv(header, 4, MPI_INT64_T, r, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        RB_CHECK(header[2] == image.width() && header[3] == image.height());
        MPI_Recv(other.pixels().data(), values, MPI_FLOAT, r, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        merge.add(other, header[1]);
        m_combined.push_back({header[0], header[1]});
    }
    return merge.result();
#else
    RB_CHECK(false);
    return image;
#endif
}

#ifdef RB_HAVE_MPI
namespace {

constexpr int kBytesTag = 15;
// MPI counts in int: a long message goes in pieces of at most 1 GiB.
constexpr size_t kPieceBytes = size_t(1) << 30;

void sendBytes(std::span<const uint8_t> bytes, int to) {
    const uint64_t length = bytes.size();
    MPI_Send(&length, 1, MPI_UINT64_T, to, kBytesTag, MPI_COMM_WORLD);
    for (size_t at = 0; at < bytes.size(); at += kPieceBytes)
        MPI_Send(bytes.data() + at, int(std::min(kPieceBytes, bytes.size() - at)), MPI_BYTE, to, kBytesTag,
                 MPI_COMM_WORLD);
}

std::vector<uint8_t> receiveBytes(int from) {
    uint64_t length = 0;
    MPI_Recv(&length, 1, MPI_UINT64_T, from, kBytesTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::vector<uint8_t> bytes(length);
    for (size_t at = 0; at < bytes.size(); at += kPieceBytes)
        MPI_Recv(bytes.data() + at, int(std::min(kPieceBytes, bytes.size() - at)), MPI_BYTE, from, kBytesTag,
                 MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return bytes;
}

}  // namespace
#endif

void Ranks::gather(std::span<const uint8_t> mine, const Receive& receive) {
    if (m_size == 1) return;
#ifdef RB_HAVE_MPI
    if (!root()) return sendBytes(mine, 0);
    for (int r = 1; r < m_size; ++r) receive(r, receiveBytes(r));
#else
    (void)mine;
    (void)receive;
    RB_CHECK(false);
#endif
}

std::vector<uint8_t> Ranks::scatter(const std::function<std::vector<uint8_t>(int rank)>& part) {
    if (m_size == 1) return {};
#ifdef RB_HAVE_MPI
    if (!root()) return receiveBytes(0);
    for (int r = 1; r < m_size; ++r) sendBytes(part(r), r);
    return {};
#else
    (void)part;
    RB_CHECK(false);
    return {};
#endif
}

MpiSession::MpiSession() {
    if (!launchedByMpirun()) return;
#ifdef RB_HAVE_MPI
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    m_joined = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &m_ranks.m_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &m_ranks.m_size);
#else
    throw InputError("started by mpirun, but this raybundle was built without MPI (cmake -DRB_MPI=ON)");
#endif
}

MpiSession::~MpiSession() {
#ifdef RB_HAVE_MPI
    if (!m_joined) return;
    // An error on this rank alone may leave the others waiting in a
    // collective for ever, and MPI_Finalize would wait for them: leave it
    // out, so mpirun ends the job when this process exits.
    if (std::uncaught_exceptions() > 0 && m_ranks.m_size > 1) return;
    MPI_Finalize();
#endif
}

}  // namespace rb
