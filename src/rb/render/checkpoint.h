#pragma once
// A render's checkpoint: the whole state of a run between two iterations,
// from which a later run continues to the same image bit for bit
// (docs/checkpoint.md). The file:
//
//   offset  size  what
//        0     8  the signature "\x89RBCKPT\n"
//        8     4  format version (kCheckpointVersion)
//       12     4  ranks: processes of the run that wrote it (1 without MPI)
//       16     4  rank: which of them wrote this file, 0 <= rank < ranks
//       20     4  0 (reserved)
//       24     8  length of the state that follows, in bytes
//       32     8  FNV-1a of the state and then of bytes 8 to 32 (core/fnv1a.h)
//       40     …  the state: named fields (core/state_archive.h), first the
//                 run's (scene-hash, settings, iterations, seconds), then the
//                 integrator's under "integrator."
//
// All numbers little-endian. A run of R ranks would write one such file per
// rank, each with its own state; this build writes and reads one rank.

#include "rb/core/atomic_file.h"
#include "rb/core/parameters.h"
#include "rb/render/integrator.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rb {

inline constexpr uint32_t kCheckpointVersion = 1;

/// What a checkpoint says of the run besides the integrator's state.
struct CheckpointInfo {
    std::string sceneHash;   ///< sceneHashHex() of the scene it rendered
    ParameterSet settings;   ///< the run's parameters and budget (read back with the checkpoint as origin)
    int64_t iterations = 0;  ///< iterations done
    double seconds = 0;      ///< the time they took, over all the runs that made them
    uint32_t ranks = 1, rank = 0;
};

/// Writes `info` and the state of `integrator` to `path`: staged in
/// `together` when given (renamed with the outputs it goes with), else
/// through a temporary file and a rename of its own.
void writeCheckpoint(const std::string& path, const CheckpointInfo& info, const Integrator& integrator,
                     AtomicFileSet* together = nullptr);

/// A checkpoint read from a file and checked (signature, version, length,
/// checksum, the run's fields): any fault is an InputError naming the file
/// and what is wrong.
class Checkpoint {
public:
    explicit Checkpoint(std::string path);
    const std::string& path() const { return m_path; }
    const CheckpointInfo& info() const { return m_info; }
    /// Loads the integrator's state into `integrator`, which must have been
    /// made for the same scene and settings; InputError if the state does
    /// not fit it field for field or leaves bytes unread.
    void restore(Integrator& integrator) const;

private:
    std::string m_path;
    std::vector<uint8_t> m_state;
    size_t m_integratorAt = 0;  ///< where the integrator's fields start in m_state
    CheckpointInfo m_info;
};

}  // namespace rb
