#include "rb/render/checkpoint.h"

#include "rb/core/error.h"
#include "rb/core/fnv1a.h"
#include "rb/core/state_archive.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace rb {

namespace {

constexpr std::array<uint8_t, 8> kSignature = {0x89, 'R', 'B', 'C', 'K', 'P', 'T', '\n'};

struct Header {
    uint32_t version = kCheckpointVersion;
    uint32_t ranks = 1, rank = 0, reserved = 0;
    uint64_t stateBytes = 0, checksum = 0;
};
constexpr size_t kHeaderBytes = kSignature.size() + 4 * sizeof(uint32_t) + 2 * sizeof(uint64_t);
static_assert(kHeaderBytes == 40);

/// The header's fields after the signature and before the checksum (version
/// to length), which the checksum covers after the state, so that a damaged
/// rank or length is found as surely as a damaged value.
constexpr size_t kSummedHeaderBytes = kHeaderBytes - kSignature.size() - sizeof(uint64_t);

template <class T> void put(std::vector<uint8_t>& out, T v) {
    const size_t at = out.size();
    out.resize(at + sizeof v);
    std::memcpy(out.data() + at, &v, sizeof v);
}

template <class T> T take(const uint8_t*& p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    p += sizeof v;
    return v;
}

}  // namespace

void writeCheckpoint(const std::string& path, const CheckpointInfo& info, const Integrator& integrator,
                     AtomicFileSet* together) {
    writeStreamAtomically(path, [&](std::ostream& out) {
        // The state streams into the file behind a header that is written
        // again once its length and checksum are known: no copy of it is held.
        std::vector<uint8_t> header(kHeaderBytes, 0);
        out.write(reinterpret_cast<const char*>(header.data()), std::streamsize(header.size()));
        Fnv1a sum;
        uint64_t length = 0;
        StateWriter state([&](std::span<const uint8_t> bytes) {
            out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
            sum.bytes(bytes.data(), bytes.size());
            length += bytes.size();
        });
        state.text("scene-hash", info.sceneHash);
        state.text("settings", info.settings.toJson().dump());
        state.value("iterations", info.iterations);
        state.value("seconds", info.seconds);
        state.state("integrator", integrator);

        header.assign(kSignature.begin(), kSignature.end());
        put(header, kCheckpointVersion);
        put(header, info.ranks);
        put(header, info.rank);
        put(header, uint32_t(0));
        put(header, length);
        sum.bytes(header.data() + kSignature.size(), kSummedHeaderBytes);
        put(header, sum.result());
        out.seekp(0);
        out.write(reinterpret_cast<const char*>(header.data()), std::streamsize(header.size()));
    }, together);
}

Checkpoint::Checkpoint(std::string path) : m_path(std::move(path)) {
    const FileLoc at{m_path};
    std::error_code ec;
    const auto size = std::filesystem::file_size(m_path, ec);
    if (ec) throw InputError(at, "cannot read checkpoint: " + ec.message());
    std::ifstream in(m_path, std::ios::binary);
    if (!in) throw InputError(at, std::string("cannot read checkpoint: ") + std::strerror(errno));
    if (size < kHeaderBytes)
        throw InputError(at, "not a raybundle checkpoint: " + std::to_string(size) + " bytes, less than its " +
                                 std::to_string(kHeaderBytes) + "-byte header");
    std::array<uint8_t, kHeaderBytes> head{};
    in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
    if (!in) throw InputError(at, "cannot read checkpoint: its header could not be read");
    if (!std::equal(kSignature.begin(), kSignature.end(), head.begin()))
        throw InputError(at, "not a raybundle checkpoint (its first bytes are not the checkpoint signature)");
    const uint8_t* p = head.data() + kSignature.size();
    Header h;
    h.version = take<uint32_t>(p);
    h.ranks = take<uint32_t>(p);
    h.rank = take<uint32_t>(p);
    h.reserved = take<uint32_t>(p);
    h.stateBytes = take<uint64_t>(p);
    h.checksum = take<uint64_t>(p);
    if (h.version != kCheckpointVersion)
        throw InputError(at, "checkpoint format version " + std::to_string(h.version) + "; this raybundle reads version " +
                                 std::to_string(kCheckpointVersion));
    if (h.reserved != 0) throw InputError(at, "checkpoint header: the reserved field is not 0 (a damaged file)");
    if (h.ranks == 0 || h.rank >= h.ranks)
        throw InputError(at, "checkpoint header: rank " + std::to_string(h.rank) + " of " + std::to_string(h.ranks) +
                                 " ranks is not a rank");
    // The length is checked against the file before anything is allocated.
    const uint64_t present = uint64_t(size) - kHeaderBytes;
    if (h.stateBytes != present)
        throw InputError(at, std::string(h.stateBytes > present ? "checkpoint is truncated" : "checkpoint is damaged") +
                                 ": its header announces " + std::to_string(h.stateBytes) +
                                 " bytes of state, the file holds " + std::to_string(present));
    m_state.resize(size_t(h.stateBytes));
    in.read(reinterpret_cast<char*>(m_state.data()), std::streamsize(m_state.size()));
    if (!in) throw InputError(at, "cannot read checkpoint: its state could not be read");
    Fnv1a sum;
    sum.bytes(m_state.data(), m_state.size());
    sum.bytes(head.data() + kSignature.size(), kSummedHeaderBytes);
    if (sum.result() != h.checksum)
        throw InputError(at, "checkpoint is damaged: its checksum does not match its contents");

    StateReader state(m_state, m_path);
    m_info.ranks = h.ranks;
    m_info.rank = h.rank;
    m_info.sceneHash = state.text("scene-hash");
    const std::string settings = state.text("settings");
    const nlohmann::json json = nlohmann::json::parse(settings, nullptr, /*allow_exceptions=*/false);
    if (json.is_discarded()) state.fail("settings", "is not JSON");
    m_info.settings = ParameterSet::fromJson(json, ParameterOrigin::checkpoint(at));
    m_info.iterations = state.value<int64_t>("iterations");
    if (m_info.iterations < 1) state.fail("iterations", "must be >= 1, got " + std::to_string(m_info.iterations));
    m_info.seconds = state.value<double>("seconds");
    if (!(m_info.seconds >= 0 && m_info.seconds < 1e12)) state.fail("seconds", "is not a time");
    m_integratorAt = state.position();
}

void Checkpoint::restore(Integrator& integrator) const {
    StateReader state(std::span<const uint8_t>(m_state).subspan(m_integratorAt), m_path);
    state.state("integrator", integrator);
    state.expectEnd();
}

}  // namespace rb
