#include "rb/core/state_archive.h"

#include "rb/core/check.h"
#include "rb/core/error.h"

#include <limits>

namespace rb {

namespace {

size_t elementBytes(FieldKind kind) {
    switch (kind) {
        case FieldKind::U8: case FieldKind::Text: return 1;
        case FieldKind::U16: return 2;
        case FieldKind::U32: case FieldKind::F32: return 4;
        case FieldKind::U64: case FieldKind::I64: case FieldKind::F64: return 8;
    }
    return 0;
}

const char* kindName(FieldKind kind) {
    switch (kind) {
        case FieldKind::U8: return "u8";
        case FieldKind::U16: return "u16";
        case FieldKind::U32: return "u32";
        case FieldKind::U64: return "u64";
        case FieldKind::I64: return "i64";
        case FieldKind::F32: return "f32";
        case FieldKind::F64: return "f64";
        case FieldKind::Text: return "text";
    }
    return "unknown";
}

}  // namespace

void StateWriter::put(const void* data, size_t bytes) {
    const auto* p = static_cast<const uint8_t*>(data);
    if (m_sink) m_sink(std::span<const uint8_t>(p, bytes));
    else m_bytes.insert(m_bytes.end(), p, p + bytes);
}

void StateWriter::field(std::string_view name, FieldKind kind, uint64_t count, const void* data, size_t bytes) {
    const size_t nameBytes = m_prefix.size() + name.size();
    RB_CHECK(nameBytes <= std::numeric_limits<uint16_t>::max() && bytes == count * elementBytes(kind));
    // The field's head in one piece, its values straight from where they are.
    std::string head(sizeof(uint16_t), '\0');
    const uint16_t n = uint16_t(nameBytes);
    std::memcpy(head.data(), &n, sizeof n);
    head.append(m_prefix).append(name).push_back(char(kind));
    head.append(reinterpret_cast<const char*>(&count), sizeof count);
    put(head.data(), head.size());
    put(data, bytes);
}

void StateReader::fail(std::string_view name, const std::string& what) const {
    throw InputError(FileLoc{m_file}, "checkpoint field '" + m_prefix + std::string(name) + "': " + what);
}

void StateReader::need(uint64_t bytes, std::string_view what) const {
    if (bytes > m_bytes.size() - m_at)
        throw InputError(FileLoc{m_file}, "checkpoint is truncated: " + std::string(what) + " needs " +
                                              std::to_string(bytes) + " bytes, " +
                                              std::to_string(m_bytes.size() - m_at) + " remain");
}

StateReader::Header StateReader::header(std::string_view expected) {
    const std::string full = m_prefix + std::string(expected);
    need(sizeof(uint16_t), "the field '" + full + "'");
    uint16_t nameBytes = 0;
    std::memcpy(&nameBytes, m_bytes.data() + m_at, sizeof nameBytes);
    m_at += sizeof nameBytes;
    need(size_t(nameBytes) + 1 + sizeof(uint64_t), "the field '" + full + "'");
    Header h;
    h.name.assign(reinterpret_cast<const char*>(m_bytes.data() + m_at), nameBytes);
    m_at += nameBytes;
    const uint8_t kind = m_bytes[m_at++];
    std::memcpy(&h.count, m_bytes.data() + m_at, sizeof h.count);
    m_at += sizeof h.count;
    if (h.name != full)
        throw InputError(FileLoc{m_file}, "checkpoint holds the field '" + h.name + "' where '" + full +
                                              "' was expected (a checkpoint of another method or build)");
    if (kind < uint8_t(FieldKind::U8) || kind > uint8_t(FieldKind::Text))
        fail(expected, "unknown element type " + std::to_string(kind));
    h.kind = FieldKind(kind);
    return h;
}

const uint8_t* StateReader::field(std::string_view name, FieldKind kind, uint64_t count) {
    const Header h = header(name);
    if (h.kind != kind) fail(name, std::string("holds ") + kindName(h.kind) + " values, expected " + kindName(kind));
    if (h.count != count)
        fail(name, "holds " + std::to_string(h.count) + " values, expected " + std::to_string(count));
    // The count is the reader's own (its buffer's size), so the product cannot overflow.
    const size_t bytes = size_t(count) * elementBytes(kind);
    need(bytes, "the field '" + h.name + "'");
    const uint8_t* data = m_bytes.data() + m_at;
    m_at += bytes;
    return data;
}

bool StateReader::flag(std::string_view name) {
    const uint8_t v = value<uint8_t>(name);
    if (v > 1) fail(name, "holds " + std::to_string(v) + ", expected 0 or 1");
    return v == 1;
}

std::string StateReader::text(std::string_view name) {
    const Header h = header(name);
    if (h.kind != FieldKind::Text) fail(name, std::string("holds ") + kindName(h.kind) + " values, expected text");
    // Checked against what remains before the string is allocated.
    need(h.count, "the field '" + h.name + "'");
    std::string out(reinterpret_cast<const char*>(m_bytes.data() + m_at), size_t(h.count));
    m_at += size_t(h.count);
    return out;
}

void StateReader::expectEnd() const {
    if (m_at != m_bytes.size())
        throw InputError(FileLoc{m_file}, "checkpoint has " + std::to_string(m_bytes.size() - m_at) +
                                              " bytes after its last field");
}

}  // namespace rb
