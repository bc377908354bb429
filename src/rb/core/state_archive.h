#pragma once
// A small binary archive of named, typed fields: how an integrator writes
// its state into a checkpoint and reads it back (render/checkpoint.h,
// docs/checkpoint.md). The reader takes the fields in the order they were
// written; each field carries its name, its element type and its count, so
// a reader that expects something else says which field and what differs
// instead of misreading bytes, and every count is checked against the bytes
// that remain before anything is allocated or copied. Values are stored
// little-endian, as the machine holds them (the static_assert below).
//
// A field:  u16 name length, the name, u8 kind, u64 count, count elements.

#include "rb/core/packed_rgb.h"
#include "rb/core/rgb.h"
#include "rb/core/vec.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace rb {

static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian");

/// The element type of a field.
enum class FieldKind : uint8_t { U8 = 1, U16, U32, U64, I64, F32, F64, Text };

/// How a C++ type is stored: its element kind and how many elements one value takes.
template <class T> struct FieldType;
template <> struct FieldType<uint8_t> { static constexpr FieldKind kind = FieldKind::U8; static constexpr size_t elements = 1; };
template <> struct FieldType<uint16_t> { static constexpr FieldKind kind = FieldKind::U16; static constexpr size_t elements = 1; };
template <> struct FieldType<uint32_t> { static constexpr FieldKind kind = FieldKind::U32; static constexpr size_t elements = 1; };
template <> struct FieldType<uint64_t> { static constexpr FieldKind kind = FieldKind::U64; static constexpr size_t elements = 1; };
template <> struct FieldType<int64_t> { static constexpr FieldKind kind = FieldKind::I64; static constexpr size_t elements = 1; };
template <> struct FieldType<float> { static constexpr FieldKind kind = FieldKind::F32; static constexpr size_t elements = 1; };
template <> struct FieldType<double> { static constexpr FieldKind kind = FieldKind::F64; static constexpr size_t elements = 1; };
template <> struct FieldType<Rgb> { static constexpr FieldKind kind = FieldKind::F32; static constexpr size_t elements = 3; };
template <> struct FieldType<Vec3> { static constexpr FieldKind kind = FieldKind::F32; static constexpr size_t elements = 3; };
template <> struct FieldType<PackedRgb> { static constexpr FieldKind kind = FieldKind::U32; static constexpr size_t elements = 1; };
static_assert(sizeof(Rgb) == 3 * sizeof(float) && std::is_trivially_copyable_v<Rgb>);
static_assert(sizeof(Vec3) == 3 * sizeof(float) && std::is_trivially_copyable_v<Vec3>);
static_assert(sizeof(PackedRgb) == sizeof(uint32_t) && std::is_trivially_copyable_v<PackedRgb>);

/// Prefixes the names of the fields written or read while it lives with
/// "name.", so that a component writes its fields under its owner's name.
template <class Archive>
class StateSection {
public:
    StateSection(Archive& archive, std::string_view name) : m_archive(archive), m_size(archive.m_prefix.size()) {
        m_archive.m_prefix.append(name).push_back('.');
    }
    ~StateSection() { m_archive.m_prefix.resize(m_size); }
    StateSection(const StateSection&) = delete;
    StateSection& operator=(const StateSection&) = delete;

private:
    Archive& m_archive;
    size_t m_size;
};

class StateWriter {
public:
    /// Bytes go to `sink` in order as they are written (a file and its
    /// checksum: no copy of the state is held); without one, into bytes().
    using Sink = std::function<void(std::span<const uint8_t>)>;
    StateWriter() = default;
    explicit StateWriter(Sink sink) : m_sink(std::move(sink)) {}

    [[nodiscard]] StateSection<StateWriter> section(std::string_view name) { return {*this, name}; }
    /// A component's own saveState(StateWriter&) under "name.".
    template <class Component> void state(std::string_view name, const Component& component) {
        auto s = section(name);
        component.saveState(*this);
    }

    template <class T> void value(std::string_view name, const T& v) { values(name, std::span<const T>(&v, 1)); }
    void value(std::string_view name, bool v) { value(name, uint8_t(v ? 1 : 0)); }
    template <class T> void values(std::string_view name, std::span<const T> v) {
        field(name, FieldType<T>::kind, v.size() * FieldType<T>::elements, v.data(), v.size_bytes());
    }
    template <class T> void values(std::string_view name, const std::vector<T>& v) { values(name, std::span<const T>(v)); }
    void text(std::string_view name, std::string_view text) {
        field(name, FieldKind::Text, text.size(), text.data(), text.size());
    }

    /// What was written, without a sink.
    const std::vector<uint8_t>& bytes() const { return m_bytes; }

private:
    friend class StateSection<StateWriter>;
    void field(std::string_view name, FieldKind kind, uint64_t count, const void* data, size_t bytes);
    void put(const void* data, size_t bytes);
    Sink m_sink;
    std::vector<uint8_t> m_bytes;
    std::string m_prefix;
};

/// Reads what a StateWriter wrote, field by field in the same order. Any
/// mismatch (another name, kind or count, too few bytes) is an InputError
/// naming `file` and the field.
class StateReader {
public:
    StateReader(std::span<const uint8_t> bytes, std::string file) : m_bytes(bytes), m_file(std::move(file)) {}

    [[nodiscard]] StateSection<StateReader> section(std::string_view name) { return {*this, name}; }
    /// A component's own loadState(StateReader&) under "name.".
    template <class Component> void state(std::string_view name, Component& component) {
        auto s = section(name);
        component.loadState(*this);
    }

    template <class T> T value(std::string_view name) {
        T v{};
        values(name, std::span<T>(&v, 1));
        return v;
    }
    bool flag(std::string_view name);
    /// Exactly out.size() values into `out`: the fresh integrator's buffers,
    /// sized by the same scene and settings, say how many there must be.
    template <class T> void values(std::string_view name, std::span<T> out) {
        const uint8_t* data = field(name, FieldType<T>::kind, out.size() * FieldType<T>::elements);
        if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), data, out.size_bytes());
    }
    template <class T> void values(std::string_view name, std::vector<T>& out) { values(name, std::span<T>(out)); }
    /// A text field of any length (within the bytes that remain).
    std::string text(std::string_view name);

    /// InputError at the file: "<what>" for a value that is read but cannot be.
    [[noreturn]] void fail(std::string_view name, const std::string& what) const;
    /// InputError unless every field has been read.
    void expectEnd() const;
    /// The file's name, for messages.
    const std::string& file() const { return m_file; }
    /// Bytes read so far.
    size_t position() const { return m_at; }

private:
    friend class StateSection<StateReader>;
    struct Header {
        std::string name;
        FieldKind kind;
        uint64_t count;
    };
    Header header(std::string_view expected);
    /// The field's payload after checking name, kind and count.
    const uint8_t* field(std::string_view name, FieldKind kind, uint64_t count);
    void need(uint64_t bytes, std::string_view what) const;
    std::span<const uint8_t> m_bytes;
    size_t m_at = 0;
    std::string m_file;
    std::string m_prefix;
};

}  // namespace rb
