// The tev sender against a fake tev: a thread that accepts one connection on
// 127.0.0.1 and decodes the packets as tev's IpcPacket::interpretAs*
// (tev src/Ipc.cpp) do, independently of the sender's encoder.

#include "rb/core/error.h"
#include "rb/render/display_server.h"
#include "rb/render/render_loop.h"

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

namespace rb {

namespace {

struct CreateImage {
    bool grabFocus = false;
    std::string name;
    int32_t width = 0, height = 0;
    std::vector<std::string> channels;
};

struct UpdateImage {
    bool grabFocus = true;
    std::string name;
    std::vector<std::string> channels;
    int32_t x = 0, y = 0, width = 0, height = 0;
    std::vector<int64_t> offsets, strides;
    std::vector<std::vector<float>> data;  ///< per channel, row-major in the tile
};

/// Reads one packet's fields in tev's wire format (IpcPacket::IStream):
/// little-endian numbers, one-byte bools, NUL-terminated strings.
class Reader {
public:
    explicit Reader(const std::vector<unsigned char>& bytes) : m_bytes(bytes) {
        if (u32() != bytes.size()) throw std::runtime_error("length field differs from the packet size");
    }
    uint8_t u8() {
        need(1);
        return m_bytes[m_at++];
    }
    bool boolean() {
        const uint8_t v = u8();
        if (v > 1) throw std::runtime_error("bool not 0 or 1");
        return v == 1;
    }
    uint32_t u32() {
        need(4);
        uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v |= uint32_t(m_bytes[m_at++]) << (8 * i);
        return v;
    }
    int32_t i32() { return int32_t(u32()); }
    int64_t i64() {
        need(8);
        uint64_t v = 0;
        for (int i = 0; i < 8; ++i) v |= uint64_t(m_bytes[m_at++]) << (8 * i);
        return int64_t(v);
    }
    float f32At(size_t index) const {
        const size_t at = m_at + 4 * index;
        uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v |= uint32_t(m_bytes[at + size_t(i)]) << (8 * i);
        return std::bit_cast<float>(v);
    }
    std::string string() {
        std::string s;
        while (true) {
            const char c = char(u8());
            if (c == '\0') return s;
            s.push_back(c);
        }
    }
    size_t remaining() const { return m_bytes.size() - m_at; }

private:
    void need(size_t n) const {
        if (m_at + n > m_bytes.size()) throw std::runtime_error("read past the end of the packet");
    }
    const std::vector<unsigned char>& m_bytes;
    size_t m_at = 0;
};

/// One connection's packets, decoded; a decoding error is recorded, not thrown.
class FakeTev {
public:
    /// closeAfter: close the connection after this many packets (-1: read to the end).
    explicit FakeTev(int closeAfter = -1) : m_closeAfter(closeAfter) {
        m_listen = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        addr.sin_port = 0;  // any free port
        if (::bind(m_listen, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(m_listen, 1) != 0)
            throw std::runtime_error("fake tev: cannot listen");
        socklen_t len = sizeof addr;
        ::getsockname(m_listen, reinterpret_cast<sockaddr*>(&addr), &len);
        m_port = ntohs(addr.sin_port);
        m_thread = std::thread([this] { serve(); });
    }
    ~FakeTev() { join(); }
    void join() {
        if (m_thread.joinable()) m_thread.join();
        if (m_listen >= 0) ::close(m_listen);
        m_listen = -1;
    }
    std::string address() const { return "127.0.0.1:" + std::to_string(m_port); }

    std::vector<uint8_t> types;
    std::vector<CreateImage> creates;
    std::vector<UpdateImage> updates;
    std::string error;

private:
    void serve() {
        const int fd = ::accept(m_listen, nullptr, nullptr);
        if (fd < 0) return;
        std::vector<unsigned char> buffer;
        unsigned char chunk[65536];
        int packets = 0;
        while (m_closeAfter < 0 || packets < m_closeAfter) {
            // As tev's SocketConnection::service: a packet is complete once
            // its leading uint32 length has arrived.
            if (buffer.size() >= 4) {
                const uint32_t length = uint32_t(buffer[0]) | uint32_t(buffer[1]) << 8 | uint32_t(buffer[2]) << 16 |
                                        uint32_t(buffer[3]) << 24;
                if (length < 5) {
                    error = "packet length " + std::to_string(length);
                    break;
                }
                if (buffer.size() >= length) {
                    std::vector<unsigned char> packet(buffer.begin(), buffer.begin() + length);
                    buffer.erase(buffer.begin(), buffer.begin() + length);
                    decode(packet);
                    ++packets;
                    continue;
                }
            }
            const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
            if (n <= 0) break;
            buffer.insert(buffer.end(), chunk, chunk + n);
        }
        if (m_closeAfter < 0 && !buffer.empty()) error += " trailing partial packet of " + std::to_string(buffer.size());
        ::close(fd);
    }

    void decode(const std::vector<unsigned char>& packet) {
        try {
            Reader r(packet);
            const uint8_t type = r.u8();
            types.push_back(type);
            if (type == 4) {  // CreateImage (interpretAsCreateImage)
                CreateImage c;
                c.grabFocus = r.boolean();
                c.name = r.string();
                c.width = r.i32();
                c.height = r.i32();
                const int32_t n = r.i32();
                for (int32_t i = 0; i < n; ++i) c.channels.push_back(r.string());
                if (r.remaining() != 0) throw std::runtime_error("CreateImage: bytes after the fields");
                creates.push_back(c);
            } else if (type == 6) {  // UpdateImageV3 (interpretAsUpdateImage)
                UpdateImage u;
                u.grabFocus = r.boolean();
                u.name = r.string();
                const int32_t n = r.i32();
                for (int32_t i = 0; i < n; ++i) u.channels.push_back(r.string());
                u.x = r.i32();
                u.y = r.i32();
                u.width = r.i32();
                u.height = r.i32();
                for (int32_t i = 0; i < n; ++i) u.offsets.push_back(r.i64());
                for (int32_t i = 0; i < n; ++i) u.strides.push_back(r.i64());
                const size_t pixels = size_t(u.width) * size_t(u.height);
                size_t floats = 0;
                for (int32_t c = 0; c < n; ++c)
                    floats = std::max(floats, size_t(u.offsets[size_t(c)] + int64_t(pixels - 1) * u.strides[size_t(c)] + 1));
                // tev accepts more; exactly as much is what its sender writes.
                if (r.remaining() != floats * 4) throw std::runtime_error("UpdateImageV3: data size");
                u.data.assign(size_t(n), std::vector<float>(pixels));
                for (int32_t c = 0; c < n; ++c)
                    for (size_t px = 0; px < pixels; ++px)
                        u.data[size_t(c)][px] = r.f32At(size_t(u.offsets[size_t(c)] + int64_t(px) * u.strides[size_t(c)]));
                updates.push_back(std::move(u));
            } else {
                throw std::runtime_error("unexpected packet type " + std::to_string(type));
            }
        } catch (const std::exception& e) {
            error += std::string(" ") + e.what();
        }
    }

    int m_closeAfter;
    int m_listen = -1;
    int m_port = 0;
    std::thread m_thread;
};

/// Distinct, awkward values: negative, -0, a denormal, a NaN payload, Inf.
Film testFilm(int width, int height, int round) {
    Film f(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            f.at(x, y) = Rgb(float(x) + 0.25f * float(round), -float(y) - 0.5f, float(x * 1000 + y) * 1e-3f);
    f.at(0, 0) = Rgb(-0.0f, std::numeric_limits<float>::denorm_min(), std::bit_cast<float>(0x7fc01234u));
    f.at(width - 1, height - 1).g = std::numeric_limits<float>::infinity();
    return f;
}

uint32_t bits(float v) { return std::bit_cast<uint32_t>(v); }

/// Connects a DisplayServer that records its warnings.
struct Sender {
    std::vector<std::string> warnings;
    DisplayServer server{"--display-server", [this](const std::string& w) { warnings.push_back(w); }};
};

}  // namespace

TEST(DisplayServer, TevReceivesCreateImageThenTilesCoveringEachImageOnceBitForBit) {
    const int width = 300, height = 150;  // 3 x 2 tiles, the last column and row partial
    std::vector<Film> sent;
    FakeTev tev;
    {
        Sender s;
        ASSERT_TRUE(s.server.connect(tev.address()));
        for (int round = 0; round < 3; ++round) {
            sent.push_back(testFilm(width, height, round));
            s.server.send(sent.back(), "cornell-bundle.exr");
        }
        EXPECT_TRUE(s.server.connected());
        EXPECT_TRUE(s.warnings.empty());
    }  // closing the connection ends the fake's read loop
    tev.join();
    ASSERT_EQ(tev.error, "");

    // One CreateImage, first: the name, size and channels.
    ASSERT_EQ(tev.creates.size(), 1u);
    ASSERT_EQ(tev.types.front(), 4);
    EXPECT_EQ(tev.creates[0].name, "cornell-bundle.exr");
    EXPECT_EQ(tev.creates[0].width, width);
    EXPECT_EQ(tev.creates[0].height, height);
    EXPECT_EQ(tev.creates[0].channels, (std::vector<std::string>{"R", "G", "B"}));
    EXPECT_TRUE(tev.creates[0].grabFocus);

    // The updates in order split into one group per image sent, each
    // covering every pixel exactly once, with that image's values.
    size_t next = 0;
    for (size_t round = 0; round < sent.size(); ++round) {
        std::vector<int> covered(size_t(width) * height, 0);
        size_t pixels = 0;
        while (pixels < covered.size() && next < tev.updates.size()) {
            const UpdateImage& u = tev.updates[next++];
            EXPECT_EQ(u.name, "cornell-bundle.exr");
            EXPECT_FALSE(u.grabFocus);
            ASSERT_EQ(u.channels, (std::vector<std::string>{"R", "G", "B"}));
            ASSERT_TRUE(u.x >= 0 && u.y >= 0 && u.width > 0 && u.height > 0 && u.x + u.width <= width &&
                        u.y + u.height <= height)
                << u.x << "," << u.y << " " << u.width << "x" << u.height;
            EXPECT_LE(u.width * u.height, DisplayServer::kTileSize * DisplayServer::kTileSize);
            for (int ty = 0; ty < u.height; ++ty)
                for (int tx = 0; tx < u.width; ++tx) {
                    const int x = u.x + tx, y = u.y + ty;
                    ASSERT_EQ(covered[size_t(y) * width + x]++, 0) << "pixel " << x << "," << y << " twice in image " << round;
                    ++pixels;
                    const Rgb& want = sent[round].at(x, y);
                    const size_t px = size_t(ty) * size_t(u.width) + size_t(tx);  // row-major in the tile
                    for (int c = 0; c < 3; ++c)
                        ASSERT_EQ(bits(u.data[size_t(c)][px]), bits(want[c]))
                            << "image " << round << " pixel " << x << "," << y << " channel " << c;
                }
        }
        EXPECT_EQ(pixels, covered.size()) << "image " << round << " not covered";
    }
    EXPECT_EQ(next, tev.updates.size()) << "updates beyond the images sent";
}

TEST(DisplayServer, AViewerThatClosesGivesOneWarningAndLaterSendsAreNoOps) {
    FakeTev tev(1);  // reads the CreateImage packet, then closes
    Sender s;
    ASSERT_TRUE(s.server.connect(tev.address()));
    const Film film = testFilm(40, 30, 0);
    s.server.send(film, "a.exr");
    tev.join();
    // The close reaches this end at once on loopback; allow it a moment.
    for (int i = 0; i < 200 && s.server.connected(); ++i) {
        s.server.send(film, "a.exr");
        if (s.server.connected()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_FALSE(s.server.connected());
    for (int i = 0; i < 3; ++i) s.server.send(film, "a.exr");
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.server.warnings(), 1);
    EXPECT_EQ(s.warnings[0].rfind("raybundle: warning: --display-server " + tev.address() + ": ", 0), 0u) << s.warnings[0];
    EXPECT_NE(s.warnings[0].find("; rendering goes on without it"), std::string::npos) << s.warnings[0];
    EXPECT_EQ(s.warnings[0].find('\n'), std::string::npos);
}

TEST(DisplayServer, ConnectionRefusedIsOneWarning) {
    // A port just freed: nobody listens there.
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    socklen_t len = sizeof addr;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
    ::close(fd);
    Sender s;
    EXPECT_FALSE(s.server.connect("127.0.0.1:" + std::to_string(ntohs(addr.sin_port))));
    EXPECT_FALSE(s.server.connected());
    s.server.send(testFilm(4, 4, 0), "a.exr");
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("cannot connect: "), std::string::npos) << s.warnings[0];
}

// A host that never answers (here: SYNs dropped by a full accept queue)
// costs the connect timeout, not the kernel's minutes of retries.
TEST(DisplayServer, ConnectGivesUpAfterItsTimeout) {
    const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ASSERT_EQ(::listen(listener, 0), 0);
    socklen_t len = sizeof addr;
    ::getsockname(listener, reinterpret_cast<sockaddr*>(&addr), &len);
    const std::string address = "127.0.0.1:" + std::to_string(ntohs(addr.sin_port));
    // Fill the accept queue (never accepted) with connections of our own.
    // Linux queues backlog + 1; the second filler finds it full already.
    std::vector<std::unique_ptr<Sender>> fillers;
    for (int i = 0; i < 2; ++i) {
        fillers.push_back(std::make_unique<Sender>());
        fillers.back()->server.connect(address, 0.1);
    }
    const auto start = std::chrono::steady_clock::now();
    Sender s;
    EXPECT_FALSE(s.server.connect(address, 0.3));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 1.5);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("no answer within 0.3 s"), std::string::npos) << s.warnings[0];
    ::close(listener);
}

TEST(DisplayServer, HostPortIsCheckedAsAnInputError) {
    EXPECT_EQ(parseHostPort("--display-server", "127.0.0.1:14158").host, "127.0.0.1");
    EXPECT_EQ(parseHostPort("--display-server", "localhost:1").port, "1");
    EXPECT_EQ(parseHostPort("--display-server", "[::1]:65535").host, "::1");
    for (const char* bad : {"localhost", "localhost:", ":14158", "host:abc", "host:0", "host:65536", "host:-1",
                            "host:99999999999", "host:14158x", "host: 1"}) {
        try {
            parseHostPort("--display-server", bad);
            ADD_FAILURE() << bad << " accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("--display-server"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
        }
    }
    Sender s;
    EXPECT_THROW(s.server.connect("no-port"), InputError);
}

namespace {
class CountingIntegrator final : public Integrator {
public:
    void iterate(int64_t) override { ++m_count; }
    Film image() const override {
        Film f(1, 1);
        f[0] = Rgb(float(m_count));
        return f;
    }
    std::vector<const ImageSum*> imageSums() const override { return {}; }
    int64_t estimateCount() const override { return m_count; }
    std::string describe() const override { return "counting"; }
    int64_t m_count = 0;
};
}  // namespace

// The loop's display callback: after the first iteration, then by period,
// never for the final image (the caller sends that one).
TEST(RenderLoop, DisplayAfterTheFirstIterationThenByPeriod) {
    RenderSettings s;
    s.iterations = 5;
    s.quiet = true;
    auto shown = [&](double period) {
        CountingIntegrator it;
        std::vector<int64_t> calls;
        runProgressive(it, s, {}, [&](const Film& f, int64_t n) {
            EXPECT_EQ(f[0].r, float(n));
            calls.push_back(n);
        }, period);
        return calls;
    };
    EXPECT_EQ(shown(1e9), (std::vector<int64_t>{1}));
    EXPECT_EQ(shown(0), (std::vector<int64_t>{1, 2, 3, 4}));
    s.iterations = 1;
    EXPECT_EQ(shown(0), (std::vector<int64_t>{}));
}

}  // namespace rb
