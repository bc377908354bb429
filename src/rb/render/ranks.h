#pragma once
// The chains of one run as MPI ranks (docs/cluster.md): under mpirun each
// rank runs its own chain of stochastic iteration, seeded
// streams::rankSeed(seed, rank), and the ranks' images combine into one on
// rank 0, weighted by their estimate counts (ImageMerge, image/image_sum.h),
// the arithmetic of `raybundle merge`. A process that mpirun did not start is
// one rank and makes no MPI call, so the binary runs as before without it.

#include "rb/image/film.h"

#include <cstdint>
#include <vector>

namespace rb {

/// True when mpirun started this process (OMPI_COMM_WORLD_SIZE or, for PMIx
/// launchers such as srun --mpi=pmix, PMIX_RANK in the environment).
bool launchedByMpirun();

/// What all ranks do after an iteration, agreed in one small allreduce:
/// rank 0's clock decides the budget and the progressive writes, a signal on
/// any rank stops them all.
struct LoopDecision {
    bool stop = false;     ///< the budget is spent (rank 0's)
    int signal = 0;        ///< SIGINT or SIGTERM that asked to stop (any rank's), else 0
    bool write = false;    ///< a progressive write is due (rank 0's)
    bool display = false;  ///< the live view is due (rank 0's)
};

/// This process's place among the ranks of its run. A default Ranks is the
/// one rank of a run without MPI.
class Ranks {
public:
    int rank() const { return m_rank; }
    int size() const { return m_size; }
    bool root() const { return m_rank == 0; }
    /// Collective: every rank calls it after each iteration with its own view.
    LoopDecision agree(const LoopDecision& mine) const;
    /// Collective: on rank 0 the ranks' images combined in rank order
    /// (ImageMerge), an empty Film on the others.
    Film combine(const Film& image, int64_t estimates) const;
    /// On rank 0, every rank's estimate count in the last combine(), in rank order.
    const std::vector<int64_t>& combinedEstimates() const { return m_combinedEstimates; }

private:
    friend class MpiSession;
    int m_rank = 0, m_size = 1;
    mutable std::vector<int64_t> m_combinedEstimates;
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
    const Ranks& ranks() const { return m_ranks; }

private:
    Ranks m_ranks;
    bool m_joined = false;
};

}  // namespace rb
