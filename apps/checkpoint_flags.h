#pragma once
// `render`'s --checkpoint FILE, --checkpoint-every-seconds S and --resume FILE
// (render/checkpoint.h, transport/resume.h, docs/checkpoint.md).

#include "rb/core/atomic_file.h"
#include "rb/render/checkpoint.h"
#include "rb/render/render_loop.h"
#include "rb/transport/methods.h"

#include <optional>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace rb::cli {

class CheckpointFlags {
public:
    /// Often enough that a killed job loses little, seldom enough that the
    /// writes cost nothing: one takes 40–70 ms at 10k–100k patches (docs/performance.md).
    static constexpr double kDefaultEverySeconds = 300;

    void add(CLI::App& app);
    /// InputError on a bad flag.
    void check() const;
    /// Whether --resume was given.
    bool resuming() const { return !m_resume.empty(); }
    /// Reads the checkpoint to resume, if any (InputError on a bad file),
    /// before anything else loads; among `ranks` collectively, rank 0 reading
    /// it for all (render/checkpoint.h).
    std::optional<Checkpoint> open(Ranks* ranks) const;
    /// Where the render loop starts (the checkpoint's iterations and time)
    /// and its periodic saves of `integrator`, made for `run` on `scene`;
    /// among `ranks`, into one file that rank 0 writes.
    RunCheckpoints start(const Checkpoint* resumed, const RunParameters& run, const Scene& scene,
                         const Integrator& integrator, Ranks& ranks);
    /// Stages the checkpoint of the run's last iteration in `outputs`, to
    /// appear with the image; nothing without --checkpoint. A checkpoint that
    /// cannot be written (a full disk) is one warning, here and every S
    /// seconds: the render and its image go on without it. Among ranks every
    /// rank calls it, the others with no outputs: their states go to rank 0.
    void stage(const RenderStats& stats, AtomicFileSet* outputs) const;
    /// The file written; empty without --checkpoint.
    const std::string& file() const { return m_file; }
    /// Whether the last write succeeded (or none was asked for).
    bool written() const { return m_written; }

private:
    void save(int64_t done, double seconds, AtomicFileSet* together) const;
    const CLI::App* m_app = nullptr;
    std::string m_file, m_resume;
    double m_everySeconds = kDefaultEverySeconds;
    const RunParameters* m_run = nullptr;
    const Integrator* m_integrator = nullptr;
    Ranks* m_ranks = nullptr;
    std::string m_sceneHash;
    bool m_redrawn = false;  ///< the progress line is redrawn in place: a warning clears it first
    mutable bool m_written = true;
};

}  // namespace rb::cli
