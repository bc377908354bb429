#include "rb/render/ranks.h"

#include "rb/core/check.h"
#include "rb/core/error.h"
#include "rb/image/image_sum.h"

#include <cstdlib>
#include <exception>

#ifdef RB_HAVE_MPI
#include <mpi.h>
#endif

namespace rb {

namespace {
[[maybe_unused]] constexpr int kImageTag = 14;  // the issue that brought ranks in
}  // namespace

bool launchedByMpirun() { return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK"); }

// Without MPI a run has one rank (MpiSession refuses mpirun), and one rank
// makes no MPI call.

LoopDecision Ranks::agree(const LoopDecision& mine) const {
    if (m_size == 1) return mine;
#ifdef RB_HAVE_MPI
    int v[4] = {root() && mine.stop, mine.signal, root() && mine.write, root() && mine.display};
    MPI_Allreduce(MPI_IN_PLACE, v, 4, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return {v[0] != 0, v[1], v[2] != 0, v[3] != 0};
#else
    RB_CHECK(false);
    return mine;
#endif
}

Film Ranks::combine(const Film& image, int64_t estimates) const {
    m_combinedEstimates = {estimates};
    // ImageMerge of one image is that image: n·x/n rounds back to x.
    if (m_size == 1) return image;
#ifdef RB_HAVE_MPI
    const int values = int(3 * image.size());
    if (!root()) {
        int64_t header[3] = {estimates, image.width(), image.height()};
        MPI_Send(header, 3, MPI_INT64_T, 0, kImageTag, MPI_COMM_WORLD);
        MPI_Send(image.pixels().data(), values, MPI_FLOAT, 0, kImageTag, MPI_COMM_WORLD);
        return Film();
    }
    // One image at a time, in rank order: rank 0 holds only the sum.
    ImageMerge merge;
    merge.add(image, estimates);
    Film other(image.width(), image.height());
    for (int r = 1; r < m_size; ++r) {
        int64_t header[3];
        MPI_Recv(header, 3, MPI_INT64_T, r, kImageTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        RB_CHECK(header[1] == image.width() && header[2] == image.height());
        MPI_Recv(other.pixels().data(), values, MPI_FLOAT, r, kImageTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        merge.add(other, header[0]);
        m_combinedEstimates.push_back(header[0]);
    }
    return merge.result();
#else
    RB_CHECK(false);
    return image;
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
