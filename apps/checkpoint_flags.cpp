#include "checkpoint_flags.h"

#include "cli_util.h"

#include "rb/core/error.h"
#include "rb/render/progress.h"
#include "rb/scene/scene_hash.h"
#include "rb/transport/resume.h"

#include <cstdio>

namespace rb::cli {

void CheckpointFlags::check() const {
    requireFinite("--checkpoint-every-seconds", m_everySeconds, 0);
    if (flagGiven(m_app, "--checkpoint-every-seconds") && m_file.empty())
        throw InputError("--checkpoint-every-seconds: needs --checkpoint FILE");
    if (flagGiven(m_app, "--checkpoint")) checkOutputPath("--checkpoint", m_file, ".rbck");
    if (flagGiven(m_app, "--resume") && m_resume.empty()) throw InputError("--resume: the file name is empty");
}

std::optional<Checkpoint> CheckpointFlags::open(Ranks* ranks) const {
    if (m_resume.empty()) return std::nullopt;
    return std::optional<Checkpoint>(std::in_place, m_resume, ranks);
}

RunCheckpoints CheckpointFlags::start(const Checkpoint* resumed, const RunParameters& run, const Scene& scene,
                                      const Integrator& integrator, Ranks& ranks) {
    m_run = &run;
    m_integrator = &integrator;
    m_ranks = &ranks;
    RunCheckpoints state;
    if (resumed) {
        state.done = resumed->info().iterations;
        state.seconds = resumed->info().seconds;
        if (!run.settings.quiet)
            std::fprintf(stderr, "raybundle: resuming %s after %lld %s in %.2f s\n", resumed->path().c_str(),
                         (long long)state.done, integrator.unitName().c_str(), state.seconds);
    }
    if (!m_file.empty()) {
        m_sceneHash = sceneHashHex(scene);
        m_redrawn = progressMode(run.settings.quiet) == ProgressMode::Terminal;
        state.save = [this](int64_t done, double seconds) { save(done, seconds, nullptr); };
        state.everySeconds = m_everySeconds;
    }
    return state;
}

void CheckpointFlags::stage(const RenderStats& stats, AtomicFileSet* outputs) const {
    if (!m_file.empty()) save(stats.iterations, stats.seconds, outputs);
}

void CheckpointFlags::save(int64_t done, double seconds, AtomicFileSet* together) const {
    try {
        writeCheckpoint(m_file, {m_sceneHash, checkpointSettings(*m_run), done, seconds}, *m_integrator, together,
                        m_ranks);
        m_written = true;
    } catch (const InputError& e) {
        // Hours of rendering are not lost for want of a checkpoint.
        std::fprintf(stderr, "%sraybundle: warning: --checkpoint %s: %s; the render goes on without this checkpoint\n",
                     m_redrawn ? "\r\033[K" : "", m_file.c_str(), e.message().c_str());
        m_written = false;
    }
}

}  // namespace rb::cli
