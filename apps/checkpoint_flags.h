#pragma once
// `render`'s --checkpoint FILE, --checkpoint-every-seconds S and --resume FILE
// (render/checkpoint.h, transport/resume.h, docs/checkpoint.md).

#include "rb/core/atomic_file.h"
#include "rb/render/checkpoint.h"
#include "rb/render/render_loop.h"
#include "rb/transport/methods.h"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace rb::cli {

class CheckpointFlags {
public:
    /// Often enough that a killed job loses little, seldom enough that the
    /// writes cost nothing: one takes 40–70 ms at 10k–100k patches (docs/performance.md).
    static constexpr double kDefaultEverySeconds = 300;

    void add(CLI::App& app);
    /// Checks the flags and reads the checkpoint to resume, if any (InputError
    /// on a bad flag or file), before anything else loads.
    std::optional<Checkpoint> open() const;
    /// Where the render loop starts (the checkpoint's iterations and time)
    /// and its periodic saves of `integrator`, made for `run` on `scene`.
    RunCheckpoints start(const Checkpoint* resumed, const RunParameters& run, const Scene& scene,
                         const Integrator& integrator);
    /// Stages the checkpoint of the run's last iteration in `outputs`, to
    /// appear with the image; nothing without --checkpoint. A checkpoint that
    /// cannot be written (a full disk) is one warning, here and every S
    /// seconds: the render and its image go on without it.
    void stage(const RenderStats& stats, AtomicFileSet& outputs) const;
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
    std::string m_sceneHash;
    bool m_redrawn = false;  ///< the progress line is redrawn in place: a warning clears it first
    mutable bool m_written = true;
};

}  // namespace rb::cli
