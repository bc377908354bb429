#pragma once
// The chains of one run as MPI ranks (docs/cluster.md): under mpirun each
// rank runs its own chain of stochastic iteration, seeded
// streams::rankSeed(seed, rank), and the ranks' images combine into one on
// rank 0, weighted by their estimate counts (ImageMerge, image/image_sum.h),
// the arithmetic of `raybundle merge`. A process that mpirun did not start is
// one rank and makes no MPI call, so the binary runs as before without it.

#include "rb/image/film.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace rb {

/// True when mpirun started this process (OMPI_COMM_WORLD_SIZE or, for PMIx
/// launchers such as srun --mpi=pmix, PMIX_RANK in the environment).
bool launchedByMpirun();

/// What one rank knows after an iteration of its chain.
struct LoopState {
    bool iterationsDone = false;  ///< its iteration budget is spent
    bool timeUp = false;          ///< its time budget is spent (rank 0's decides)
    int signal = 0;               ///< SIGINT or SIGTERM that asked it to stop, else 0
    bool write = false;           ///< a progressive write is due (rank 0's decides)
    bool display = false;         ///< the live view is due (rank 0's decides)
    bool save = false;            ///< a checkpoint is due (rank 0's decides)
};

/// What all ranks do, having agreed: stop when rank 0's time is up, every
/// rank's iterations are done or any rank had a signal; write, display and
/// save a checkpoint when rank 0 says so.
struct LoopDecision {
    bool stop = false;
    int signal = 0;
    bool write = false;
    bool display = false;
    bool save = false;
};

/// One rank's iterations and estimates, as combine() gathers them.
struct RankCounts {
    int64_t iterations = 0;
    int64_t estimates = 0;
};

/// This process's place among the ranks of its run. A default Ranks is the
/// one rank of a run without MPI.
class Ranks {
public:
    Ranks();
    ~Ranks();
    Ranks(const Ranks&) = delete;
    Ranks& operator=(const Ranks&) = delete;
    int rank() const { return m_rank; }
    int size() const { return m_size; }
    bool root() const { return m_rank == 0; }
    /// Called by every rank after each iteration. One rank decides alone.
    /// Several agree in rounds of one small non-blocking allreduce: a round
    /// started after one iteration is looked at after the next, so each rank
    /// iterates at its own pace and a decision reaches all of them within
    /// about two iterations of the slowest, the same round on every rank. A
    /// rank whose iterations are done calls again without iterating, and is
    /// held about 200 us a call, until the others' are done too or the run
    /// stops; so an iteration budget gives every rank exactly its
    /// iterations, and a time budget (rank 0's clock) lets the faster ranks
    /// do more.
    LoopDecision agree(const LoopState& mine);
    /// Collective: on rank 0 the ranks' images combined in rank order
    /// (ImageMerge), an empty Film on the others.
    Film combine(const Film& image, const RankCounts& counts);
    /// On rank 0, every rank's counts in the last combine(), in rank order.
    const std::vector<RankCounts>& combined() const { return m_combined; }
    /// Collective: each rank but 0 sends `mine` to rank 0, where
    /// `receive(rank, bytes)` takes them in rank order, one at a time, so that
    /// rank 0 holds one rank's bytes at once (a checkpoint's states,
    /// render/checkpoint.h). Rank 0's own `mine` is not sent; one rank does nothing.
    using Receive = std::function<void(int rank, std::span<const uint8_t> bytes)>;
    void gather(std::span<const uint8_t> mine, const Receive& receive);
    /// Collective, the other way: rank 0 sends `part(rank)` to each other
    /// rank, asked in rank order; each returns what it got, rank 0 nothing.
    std::vector<uint8_t> scatter(const std::function<std::vector<uint8_t>(int rank)>& part);

private:
    friend class MpiSession;
    int m_rank = 0, m_size = 1;
    std::vector<RankCounts> m_combined;
    struct Round;                   ///< the round in flight (ranks.cpp: MPI stays there)
    std::unique_ptr<Round> m_round;
};

/// Joins the MPI job for its lifetime when launchedByMpirun() (MPI_Init_thread,
/// funneled: only the calling thread speaks MPI; MPI_Finalize at the end);
/// otherwise does nothing. Throws InputError under mpirun when this build has
/// no MPI (RB_MPI=OFF).
class MpiSession {
public:
    MpiSession();
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
    Ranks& ranks() { return m_ranks; }

private:
    Ranks m_ranks;
    bool m_joined = false;
};

}  // namespace rb
