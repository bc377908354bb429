#include "rb/core/check.h"
#include "rb/core/error.h"
#include "rb/image/io_detail.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <Iex.h>

#include <algorithm>
#include <cstring>
#include <exception>

namespace rb::detail {

namespace {

static_assert(sizeof(Rgb) == 3 * sizeof(float), "Film pixels are read and written as packed float triples");

/// OpenEXR output into a growable byte buffer (OpenEXR seeks back to write
/// the line offset table, so this supports seekp).
class MemoryOStream : public Imf::OStream {
public:
    MemoryOStream() : Imf::OStream("memory") {}
    void write(const char c[], int n) override {
        size_t end = m_pos + size_t(n);
        if (end > m_bytes.size()) m_bytes.resize(end);
        std::memcpy(m_bytes.data() + m_pos, c, size_t(n));
        m_pos = end;
    }
    uint64_t tellp() override { return m_pos; }
    void seekp(uint64_t pos) override { m_pos = size_t(pos); }
    std::vector<char>& bytes() { return m_bytes; }

private:
    std::vector<char> m_bytes;
    size_t m_pos = 0;
};

/// OpenEXR input from bytes already read; reading past the end throws, which
/// is how a truncated file is reported.
class MemoryIStream : public Imf::IStream {
public:
    MemoryIStream(const std::vector<char>& bytes, const std::string& path)
        : Imf::IStream(path.c_str()), m_bytes(bytes) {}
    bool read(char c[], int n) override {
        if (n < 0 || m_pos + size_t(n) > m_bytes.size()) throw Iex::InputExc("unexpected end of file");
        std::memcpy(c, m_bytes.data() + m_pos, size_t(n));
        m_pos += size_t(n);
        return m_pos < m_bytes.size();
    }
    uint64_t tellg() override { return m_pos; }
    void seekg(uint64_t pos) override { m_pos = size_t(std::min<uint64_t>(pos, m_bytes.size())); }

private:
    const std::vector<char>& m_bytes;
    size_t m_pos = 0;
};

}  // namespace

std::vector<char> encodeExr(const Film& film, const ImageAttributes& attributes) {
    RB_CHECK(film.width() > 0 && film.height() > 0);
    Imf::Header header(film.width(), film.height());
    for (const auto& [name, value] : attributes) header.insert(name, Imf::StringAttribute(value));
    // ZIP is lossless, so a written film reads back bit for bit.
    header.compression() = Imf::ZIP_COMPRESSION;
    const char* names[3] = {"R", "G", "B"};
    Imf::FrameBuffer frameBuffer;
    // OpenEXR's Slice takes a non-const pointer but only reads it when writing.
    char* base = const_cast<char*>(reinterpret_cast<const char*>(film.pixels().data()));
    size_t xStride = sizeof(Rgb), yStride = sizeof(Rgb) * size_t(film.width());
    for (int c = 0; c < 3; ++c) {
        header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
        frameBuffer.insert(names[c], Imf::Slice(Imf::FLOAT, base + size_t(c) * sizeof(float), xStride, yStride));
    }
    MemoryOStream stream;
    {
        Imf::OutputFile file(stream, header);
        file.setFrameBuffer(frameBuffer);
        file.writePixels(film.height());
    }  // the destructor writes the line offset table
    return std::move(stream.bytes());
}

Film decodeExr(const std::vector<char>& bytes, const std::string& path, ImageAttributes* attributes) {
    try {
        MemoryIStream stream(bytes, path);
        Imf::InputFile file(stream);
        if (!file.isComplete()) throw InputError(FileLoc{path}, "OpenEXR image is truncated");
        if (attributes) {
            attributes->clear();
            for (auto a = file.header().begin(); a != file.header().end(); ++a)
                if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&a.attribute()))
                    (*attributes)[a.name()] = text->value();
        }
        const Imf::ChannelList& channels = file.header().channels();
        bool hasRgb = channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B");
        bool greyOnly = !hasRgb && channels.findChannel("Y") && !channels.findChannel("R") &&
                        !channels.findChannel("G") && !channels.findChannel("B");
        if (!hasRgb && !greyOnly) {
            std::string missing;
            for (const char* name : {"R", "G", "B"})
                if (!channels.findChannel(name)) missing += std::string(missing.empty() ? "" : ", ") + name;
            throw InputError(FileLoc{path}, "OpenEXR image lacks channel(s) " + missing +
                                                " (need R, G, B, or Y alone for grey)");
        }
        Imath::Box2i window = file.header().dataWindow();
        int64_t width = int64_t(window.max.x) - window.min.x + 1, height = int64_t(window.max.y) - window.min.y + 1;
        if (width <= 0 || height <= 0 || width > (1 << 20) || height > (1 << 20))
            throw InputError(FileLoc{path}, "OpenEXR data window has an unusable size");
        Film film{int(width), int(height)};
        char* base = reinterpret_cast<char*>(film.pixels().data());
        Imf::FrameBuffer frameBuffer;
        // Half channels are converted to float by the library.
        if (hasRgb) {
            const char* names[3] = {"R", "G", "B"};
            for (int c = 0; c < 3; ++c)
                frameBuffer.insert(names[c], Imf::Slice::Make(Imf::FLOAT, base + size_t(c) * sizeof(float), window,
                                                              sizeof(Rgb), sizeof(Rgb) * size_t(width)));
        } else {
            frameBuffer.insert("Y", Imf::Slice::Make(Imf::FLOAT, base, window, sizeof(Rgb), sizeof(Rgb) * size_t(width)));
        }
        file.setFrameBuffer(frameBuffer);
        file.readPixels(window.min.y, window.max.y);
        if (greyOnly)
            for (Rgb& p : film.pixels()) p = Rgb(p.r);
        return film;
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(FileLoc{path}, std::string("cannot read OpenEXR image: ") + e.what());
    }
}

}  // namespace rb::detail
