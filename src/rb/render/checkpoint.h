#pragma once
// A render's checkpoint: the whole state of a run between two iterations,
// from which a later run continues to the same image bit for bit
// (docs/checkpoint.md). The file holds one record per rank of the run (one
// without MPI), in rank order, each:
//
//   offset  size  what
//        0     8  the signature "\x89RBCKPT\n"
//        8     4  format version (kCheckpointVersion)
//       12     4  ranks: processes of the run that wrote it (1 without MPI)
//       16     4  rank: whose state this record holds, 0 <= rank < ranks
//       20     4  0 (reserved)
//       24     8  length of the state that follows, in bytes
//       32     8  FNV-1a of the state and then of bytes 8 to 32 (core/fnv1a.h)
//       40     …  the state: named fields (core/state_archive.h), first the
//                 run's (scene-hash, settings, iterations, seconds), then the
//                 integrator's under "integrator."
//
// All numbers little-endian. Under MPI rank 0 writes the file with every
// rank's record and reads it back for all of them (render/ranks.h).

#include "rb/core/atomic_file.h"
#include "rb/core/parameters.h"
#include "rb/render/integrator.h"
#include "rb/render/ranks.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rb {

// 2: the bundle eye's deferred sums; 3: the patches' last shadow samples; 4: no D fields (D is computed into L);
// 5: the shadow rays' state in one slot per patch (DirectAverage); 6: the final gather's back sums only
// where light reached a back (IndirectAverage); 7: the eye's deferred sums per deferrable patch, not per patch;
// 8: the final gather's front sums per diffuse patch, not per patch
inline constexpr uint32_t kCheckpointVersion = 9;

/// What a checkpoint says of the run besides the integrator's state.
struct CheckpointInfo {
    std::string sceneHash;   ///< sceneHashHex() of the scene it rendered
    ParameterSet settings;   ///< the run's parameters and budget (read back with the checkpoint as origin)
    int64_t iterations = 0;  ///< iterations done (by this rank)
    double seconds = 0;      ///< the time they took, over all the runs that made them
    uint32_t ranks = 1, rank = 0;  ///< read back from the record; a write takes them from its Ranks
};

/// Writes `info` and the state of `integrator` to `path`: staged in
/// `together` when given (renamed with the outputs it goes with), else
/// through a temporary file and a rename of its own. Among `ranks` every
/// rank calls it at the same agreement (Ranks::agree) with its own info and
/// integrator: rank 0 writes the file, its record and then the others' as
/// they arrive (Ranks::gather); the others send theirs and write nothing. An
/// InputError (the file cannot be written) is rank 0's alone.
void writeCheckpoint(const std::string& path, const CheckpointInfo& info, const Integrator& integrator,
                     AtomicFileSet* together = nullptr, Ranks* ranks = nullptr);

/// A checkpoint read from a file and checked (signature, version, length,
/// checksum, the run's fields): any fault is an InputError naming the file
/// and what is wrong.
class Checkpoint {
public:
    /// The checkpoint of a run of one rank, or, among `ranks`, collective:
    /// rank 0 reads the file and sends each other rank its record
    /// (Ranks::scatter), and each keeps its own. A file of another rank count
    /// is refused (on rank 0, before anything is sent) naming both counts.
    explicit Checkpoint(std::string path, Ranks* ranks = nullptr);
    const std::string& path() const { return m_path; }
    const CheckpointInfo& info() const { return m_info; }
    /// Loads the integrator's state into `integrator`, which must have been
    /// made for the same scene and settings; InputError if the state does
    /// not fit it field for field or leaves bytes unread.
    void restore(Integrator& integrator) const;

private:
    /// The run's fields of the record in m_record, which has been checked.
    void readRecord();
    std::string m_path;
    std::vector<uint8_t> m_record;
    size_t m_integratorAt = 0;  ///< where the integrator's fields start in m_record
    CheckpointInfo m_info;
};

}  // namespace rb
