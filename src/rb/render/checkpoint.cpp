#include "rb/render/checkpoint.h"

#include "rb/core/check.h"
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
using HeaderBytes = std::array<uint8_t, kHeaderBytes>;

/// The header's fields after the signature and before the checksum (version
/// to length), which the checksum covers after the state, so that a damaged
/// rank or length is found as surely as a damaged value.
constexpr size_t kSummedHeaderBytes = kHeaderBytes - kSignature.size() - sizeof(uint64_t);

template <class T> uint8_t* put(uint8_t* p, T v) {
    std::memcpy(p, &v, sizeof v);
    return p + sizeof v;
}

template <class T> T take(const uint8_t*& p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    p += sizeof v;
    return v;
}

/// The header of a record whose state of `length` bytes summed to `sum`.
HeaderBytes encodeHeader(uint32_t ranks, uint32_t rank, uint64_t length, Fnv1a sum) {
    HeaderBytes header{};
    uint8_t* p = std::copy(kSignature.begin(), kSignature.end(), header.begin());
    p = put(p, kCheckpointVersion);
    p = put(p, ranks);
    p = put(p, rank);
    p = put(p, uint32_t(0));
    p = put(p, length);
    sum.bytes(header.data() + kSignature.size(), kSummedHeaderBytes);
    put(p, sum.result());
    return header;
}

/// The fields after the signature (the caller has checked it).
Header decodeHeader(const uint8_t* head) {
    const uint8_t* p = head + kSignature.size();
    Header h;
    h.version = take<uint32_t>(p);
    h.ranks = take<uint32_t>(p);
    h.rank = take<uint32_t>(p);
    h.reserved = take<uint32_t>(p);
    h.stateBytes = take<uint64_t>(p);
    h.checksum = take<uint64_t>(p);
    return h;
}

/// The run's fields and then the integrator's, to `sink` as they are made.
void writeState(const CheckpointInfo& info, const Integrator& integrator, StateWriter::Sink sink) {
    StateWriter state(std::move(sink));
    state.text("scene-hash", info.sceneHash);
    state.text("settings", info.settings.toJson().dump());
    state.value("iterations", info.iterations);
    state.value("seconds", info.seconds);
    state.state("integrator", integrator);
}

/// One rank's record into `out` where it stands. The state streams in
/// behind a header that is written again once its length and checksum are
/// known: no copy of it is held.
void writeRecord(std::ostream& out, const CheckpointInfo& info, uint32_t ranks, uint32_t rank,
                 const Integrator& integrator) {
    const std::streampos at = out.tellp();
    const HeaderBytes blank{};
    out.write(reinterpret_cast<const char*>(blank.data()), std::streamsize(blank.size()));
    Fnv1a sum;
    uint64_t length = 0;
    writeState(info, integrator, [&](std::span<const uint8_t> bytes) {
        out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        sum.bytes(bytes.data(), bytes.size());
        length += bytes.size();
    });
    const HeaderBytes header = encodeHeader(ranks, rank, length, sum);
    out.seekp(at);
    out.write(reinterpret_cast<const char*>(header.data()), std::streamsize(header.size()));
    out.seekp(0, std::ios::end);
}

/// The same record in memory, for a rank that sends it to rank 0.
std::vector<uint8_t> recordBytes(const CheckpointInfo& info, uint32_t ranks, uint32_t rank,
                                 const Integrator& integrator) {
    std::vector<uint8_t> record(kHeaderBytes);
    Fnv1a sum;
    writeState(info, integrator, [&](std::span<const uint8_t> bytes) {
        record.insert(record.end(), bytes.begin(), bytes.end());
        sum.bytes(bytes.data(), bytes.size());
    });
    const HeaderBytes header = encodeHeader(ranks, rank, record.size() - kHeaderBytes, sum);
    std::copy(header.begin(), header.end(), record.begin());
    return record;
}

/// The records of a checkpoint file, read one after the other in rank order
/// and each checked whole (signature, version, its length against what the
/// file holds before anything is allocated, checksum, rank) before it is
/// handed out: a damaged file is found on the rank that reads it.
class RecordFile {
public:
    explicit RecordFile(const std::string& path) : m_at{path} {
        std::error_code ec;
        m_size = std::filesystem::file_size(path, ec);
        if (ec) throw InputError(m_at, "cannot read checkpoint: " + ec.message());
        m_in.open(path, std::ios::binary);
        if (!m_in) throw InputError(m_at, std::string("cannot read checkpoint: ") + std::strerror(errno));
        if (m_size < kHeaderBytes)
            throw InputError(m_at, "not a raybundle checkpoint: " + std::to_string(m_size) + " bytes, less than its " +
                                       std::to_string(kHeaderBytes) + "-byte header");
    }

    /// The ranks of the run that wrote it, once next(0) has returned.
    uint32_t ranks() const { return m_ranks; }

    /// Rank `rank`'s record, header and state; rank 0's first, then in order.
    std::vector<uint8_t> next(uint32_t rank) {
        // A one-rank file's messages speak of "its header" as they always have.
        const std::string whose = rank == 0 ? "its header" : "the header of rank " + std::to_string(rank) + "'s state";
        const uint64_t remaining = m_size - m_offset;
        if (remaining < kHeaderBytes)
            throw InputError(m_at, "checkpoint is truncated: the file ends inside " + whose);
        std::vector<uint8_t> record(kHeaderBytes);
        m_in.read(reinterpret_cast<char*>(record.data()), std::streamsize(kHeaderBytes));
        if (!m_in) throw InputError(m_at, "cannot read checkpoint: " + whose + " could not be read");
        if (!std::equal(kSignature.begin(), kSignature.end(), record.begin()))
            throw InputError(m_at, rank == 0 ? std::string("not a raybundle checkpoint (its first bytes are not the "
                                                           "checkpoint signature)")
                                             : "checkpoint is damaged: rank " + std::to_string(rank) +
                                                   "'s state does not start with the checkpoint signature");
        const Header h = decodeHeader(record.data());
        if (h.version != kCheckpointVersion)
            throw InputError(m_at, "checkpoint format version " + std::to_string(h.version) +
                                       "; this raybundle reads version " + std::to_string(kCheckpointVersion));
        if (h.reserved != 0) throw InputError(m_at, "checkpoint header: the reserved field is not 0 (a damaged file)");
        if (h.ranks == 0 || h.rank >= h.ranks)
            throw InputError(m_at, "checkpoint header: rank " + std::to_string(h.rank) + " of " +
                                       std::to_string(h.ranks) + " ranks is not a rank");
        // The length is checked against the file before anything is allocated.
        const uint64_t present = remaining - kHeaderBytes;
        if (h.stateBytes > present)
            throw InputError(m_at, "checkpoint is truncated: " + whose + " announces " + std::to_string(h.stateBytes) +
                                       " bytes of state, the file holds " + std::to_string(present));
        record.resize(kHeaderBytes + size_t(h.stateBytes));
        m_in.read(reinterpret_cast<char*>(record.data() + kHeaderBytes), std::streamsize(h.stateBytes));
        if (!m_in) throw InputError(m_at, "cannot read checkpoint: its state could not be read");
        Fnv1a sum;
        sum.bytes(record.data() + kHeaderBytes, size_t(h.stateBytes));
        sum.bytes(record.data() + kSignature.size(), kSummedHeaderBytes);
        if (sum.result() != h.checksum)
            throw InputError(m_at, "checkpoint is damaged: its checksum does not match its contents");
        if (rank == 0) m_ranks = h.ranks;
        if (h.rank != rank || h.ranks != m_ranks)
            throw InputError(m_at, "checkpoint is damaged: the state of rank " + std::to_string(rank) + " of " +
                                       std::to_string(m_ranks) + " is marked rank " + std::to_string(h.rank) + " of " +
                                       std::to_string(h.ranks));
        m_offset += record.size();
        if (rank + 1 == m_ranks && h.stateBytes != present)
            throw InputError(m_at, "checkpoint is damaged: " + whose + " announces " + std::to_string(h.stateBytes) +
                                       " bytes of state, the file holds " + std::to_string(present));
        return record;
    }

private:
    FileLoc m_at;
    std::ifstream m_in;
    uint64_t m_size = 0, m_offset = 0;
    uint32_t m_ranks = 0;
};

std::string ranksText(uint32_t n) { return std::to_string(n) + (n == 1 ? " rank" : " ranks"); }

}  // namespace

void writeCheckpoint(const std::string& path, const CheckpointInfo& info, const Integrator& integrator,
                     AtomicFileSet* together, Ranks* ranks) {
    const uint32_t size = ranks ? uint32_t(ranks->size()) : 1;
    if (size == 1) {
        writeStreamAtomically(path, [&](std::ostream& out) { writeRecord(out, info, 1, 0, integrator); }, together);
        return;
    }
    if (!ranks->root()) {
        ranks->gather(recordBytes(info, size, uint32_t(ranks->rank()), integrator), {});
        return;
    }
    bool gathering = false;
    try {
        writeStreamAtomically(path, [&](std::ostream& out) {
            writeRecord(out, info, size, 0, integrator);
            gathering = true;
            ranks->gather({}, [&](int, std::span<const uint8_t> record) {
                out.write(reinterpret_cast<const char*>(record.data()), std::streamsize(record.size()));
            });
        }, together);
    } catch (...) {
        // The others' records are on their way whatever became of the file.
        if (!gathering) ranks->gather({}, [](int, std::span<const uint8_t>) {});
        throw;
    }
}

Checkpoint::Checkpoint(std::string path, Ranks* ranks) : m_path(std::move(path)) {
    const uint32_t size = ranks ? uint32_t(ranks->size()) : 1;
    if (size > 1 && !ranks->root()) {
        m_record = ranks->scatter({});
    } else {
        RecordFile file(m_path);
        m_record = file.next(0);
        if (file.ranks() != size)
            throw InputError(FileLoc{m_path}, "checkpoint of " + ranksText(file.ranks()) + "; this run has " +
                                                  std::to_string(size) + " (resume it " +
                                                  (file.ranks() == 1 ? std::string("without mpirun")
                                                                     : "with mpirun -np " + std::to_string(file.ranks())) +
                                                  ")");
        if (size > 1) ranks->scatter([&](int rank) { return file.next(uint32_t(rank)); });
    }
    readRecord();
}

void Checkpoint::readRecord() {
    RB_CHECK(m_record.size() >= kHeaderBytes);  // checked on the rank that read the file
    const FileLoc at{m_path};
    const Header h = decodeHeader(m_record.data());
    m_info.ranks = h.ranks;
    m_info.rank = h.rank;
    StateReader state(std::span<const uint8_t>(m_record).subspan(kHeaderBytes), m_path);
    m_info.sceneHash = state.text("scene-hash");
    const std::string settings = state.text("settings");
    const nlohmann::json json = nlohmann::json::parse(settings, nullptr, /*allow_exceptions=*/false);
    if (json.is_discarded()) state.fail("settings", "is not JSON");
    m_info.settings = ParameterSet::fromJson(json, ParameterOrigin::checkpoint(at));
    m_info.iterations = state.value<int64_t>("iterations");
    if (m_info.iterations < 1) state.fail("iterations", "must be >= 1, got " + std::to_string(m_info.iterations));
    m_info.seconds = state.value<double>("seconds");
    if (!(m_info.seconds >= 0 && m_info.seconds < 1e12)) state.fail("seconds", "is not a time");
    m_integratorAt = kHeaderBytes + state.position();
}

void Checkpoint::restore(Integrator& integrator) const {
    StateReader state(std::span<const uint8_t>(m_record).subspan(m_integratorAt), m_path);
    state.state("integrator", integrator);
    state.expectEnd();
}

}  // namespace rb
