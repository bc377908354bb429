#include "rb/render/display_server.h"

#include "rb/core/error.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

// macOS has no MSG_NOSIGNAL; SO_NOSIGPIPE on the socket does the same there.
#ifndef MSG_NOSIGNAL
#define MSG_NOSIGNAL 0
#endif

namespace rb {

namespace {

// tev's packet types (tev include/tev/Ipc.h, IpcPacket::EType, one byte).
// CreateImage makes an empty image with named channels; UpdateImageV3 fills
// a rectangle of it from interleaved data with per-channel offset and stride.
// It is the version tev's own sender writes (IpcPacket::setUpdateImage);
// pbrt-v4 still sends the single-channel UpdateImage (3), one packet per
// channel and tile, which V3 replaces with one packet per tile.
enum TevPacketType : uint8_t { kCreateImage = 4, kUpdateImageV3 = 6 };

// One tev packet as IpcPacket::OStream writes it: a uint32 total length
// (these 4 bytes included), then the fields, every number little-endian
// (tev swaps bytes on a big-endian host), bools as one byte 0/1, strings
// as their bytes and a NUL. Written byte by byte, so the host's endianness
// and alignment do not matter.
class TevPacket {
public:
    explicit TevPacket(uint8_t type) {
        u32(0);  // the length, filled in by bytes()
        u8(type);
    }
    void u8(uint8_t v) { m_bytes.push_back(v); }
    void boolean(bool v) { u8(v ? 1 : 0); }
    void u32(uint32_t v) {
        for (int i = 0; i < 4; ++i) m_bytes.push_back(uint8_t(v >> (8 * i)));
    }
    void i32(int32_t v) { u32(uint32_t(v)); }
    void i64(int64_t v) {
        for (int i = 0; i < 8; ++i) m_bytes.push_back(uint8_t(uint64_t(v) >> (8 * i)));
    }
    void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
    void string(const std::string& s) {
        m_bytes.insert(m_bytes.end(), s.begin(), s.end());
        m_bytes.push_back(0);
    }
    void reserve(size_t n) { m_bytes.reserve(n); }
    const std::vector<unsigned char>& bytes() {
        const uint32_t size = uint32_t(m_bytes.size());
        for (int i = 0; i < 4; ++i) m_bytes[size_t(i)] = uint8_t(size >> (8 * i));
        return m_bytes;
    }

private:
    std::vector<unsigned char> m_bytes;
};

const char* const kChannels[3] = {"R", "G", "B"};

// tev IpcPacket::setCreateImage: type, grabFocus, imageName, width, height,
// nChannels, channelNames.
TevPacket createImagePacket(const std::string& name, int width, int height) {
    TevPacket p(kCreateImage);
    p.boolean(true);  // grabFocus: show the render as it starts
    p.string(name);
    p.i32(width);
    p.i32(height);
    p.i32(3);
    for (const char* c : kChannels) p.string(c);
    return p;
}

// tev IpcPacket::setUpdateImage (V3): type, grabFocus, imageName, nChannels,
// channelNames, x, y, width, height, channelOffsets (int64 each),
// channelStrides (int64 each), then the floats. tev reads channel c of the
// tile's pixel px (row-major in the tile) at data[offset[c] + px * stride[c]]
// (interpretAsUpdateImage), so interleaved RGB is offsets 0, 1, 2 and
// stride 3: 3 * width * height floats.
TevPacket updateImagePacket(const std::string& name, const Film& image, int x0, int y0, int w, int h) {
    TevPacket p(kUpdateImageV3);
    p.reserve(64 + name.size() + size_t(w) * size_t(h) * 12);
    p.boolean(false);  // grabFocus: once, at CreateImage, is enough
    p.string(name);
    p.i32(3);
    for (const char* c : kChannels) p.string(c);
    p.i32(x0);
    p.i32(y0);
    p.i32(w);
    p.i32(h);
    for (int64_t offset : {0, 1, 2}) p.i64(offset);
    for (int c = 0; c < 3; ++c) p.i64(3);
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) {
            const Rgb& px = image.at(x, y);
            p.f32(px.r);
            p.f32(px.g);
            p.f32(px.b);
        }
    return p;
}

std::string errnoText(int err) { return std::strerror(err); }

}  // namespace

HostPort parseHostPort(const std::string& flag, const std::string& value) {
    const std::string expected = flag + ": expected HOST:PORT (e.g. 127.0.0.1:14158), got \"" + value + "\"";
    const size_t colon = value.rfind(':');
    if (colon == std::string::npos) throw InputError(expected);
    HostPort hp{value.substr(0, colon), value.substr(colon + 1)};
    if (hp.host.size() >= 2 && hp.host.front() == '[' && hp.host.back() == ']')
        hp.host = hp.host.substr(1, hp.host.size() - 2);
    if (hp.host.empty()) throw InputError(expected + ": the host is empty");
    const bool digits = !hp.port.empty() && hp.port.size() <= 5 &&
                        std::all_of(hp.port.begin(), hp.port.end(), [](char c) { return c >= '0' && c <= '9'; });
    const long port = digits ? std::stol(hp.port) : 0;
    if (!digits || port < 1 || port > 65535)
        throw InputError(expected + ": the port must be a number in 1..65535");
    return hp;
}

DisplayServer::DisplayServer(std::string flagName, Warn warn) : m_flag(std::move(flagName)), m_warn(std::move(warn)) {
    if (!m_warn) m_warn = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
}

DisplayServer::~DisplayServer() {
    if (m_fd >= 0) ::close(m_fd);
}

void DisplayServer::fail(const std::string& reason) {
    if (m_fd >= 0) ::close(m_fd);
    m_fd = -1;
    // One warning per sender: after it, every send() is a no-op.
    if (m_warnings++ == 0)
        m_warn("raybundle: warning: " + m_flag + " " + m_hostPort + ": " + reason + "; rendering goes on without it");
}

bool DisplayServer::connect(const std::string& hostPort, double timeoutSeconds) {
    const HostPort hp = parseHostPort(m_flag, hostPort);
    if (m_fd >= 0) ::close(m_fd);
    m_fd = -1;
    m_hostPort = hostPort;
    m_createdName.clear();

    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;  // IPv4 or IPv6, whichever the host has
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_NUMERICSERV;
    addrinfo* addresses = nullptr;
    // Name resolution has no timeout of its own; a numeric host or
    // "localhost" (the ssh tunnel case) does not wait on DNS.
    const int gai = ::getaddrinfo(hp.host.c_str(), hp.port.c_str(), &hints, &addresses);
    if (gai != 0) {
        fail("cannot resolve \"" + hp.host + "\": " + (gai == EAI_SYSTEM ? errnoText(errno) : ::gai_strerror(gai)));
        return false;
    }

    // A non-blocking connect and poll() bound the wait: a black-holed host
    // (SYNs dropped) would otherwise block for the kernel's minutes-long
    // retry schedule before the first iteration.
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeoutSeconds);
    std::string lastError = "no address";
    for (addrinfo* a = addresses; a != nullptr && m_fd < 0; a = a->ai_next) {
        const int fd = ::socket(a->ai_family, a->ai_socktype, a->ai_protocol);
        if (fd < 0) {
            lastError = errnoText(errno);
            continue;
        }
        ::fcntl(fd, F_SETFD, FD_CLOEXEC);
        const int flags = ::fcntl(fd, F_GETFL, 0);
        ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
        int err = ::connect(fd, a->ai_addr, a->ai_addrlen) == 0 ? 0 : errno;
        if (err == EINPROGRESS || err == EINTR) {
            int ready = 0;
            while (true) {
                const auto left = std::chrono::duration<double, std::milli>(deadline - Clock::now()).count();
                pollfd p{fd, POLLOUT, 0};
                ready = ::poll(&p, 1, int(std::max(0.0, std::ceil(left))));
                if (ready >= 0 || errno != EINTR) break;
            }
            if (ready == 0) {
                char seconds[32];
                std::snprintf(seconds, sizeof seconds, "%g", timeoutSeconds);
                err = ETIMEDOUT;
                lastError = std::string("no answer within ") + seconds + " s";
            } else if (ready < 0) {
                err = errno;
                lastError = errnoText(err);
            } else {
                socklen_t len = sizeof err;
                if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0) err = errno;
                if (err != 0) lastError = errnoText(err);
            }
        } else if (err != 0) {
            lastError = errnoText(err);
        }
        if (err != 0) {
            ::close(fd);
            continue;
        }
        // Blocking writes from here on, each bounded by SO_SNDTIMEO, so a
        // viewer that stops reading holds the render up once, briefly.
        ::fcntl(fd, F_SETFL, flags);
        timeval tv{};
        tv.tv_sec = time_t(kSendTimeoutSeconds);
        ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
        const int one = 1;
        // The last tile of an image goes out at once, not after Nagle's wait.
        ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
#ifdef SO_NOSIGPIPE
        ::setsockopt(fd, SOL_SOCKET, SO_NOSIGPIPE, &one, sizeof one);
#endif
        m_fd = fd;
    }
    ::freeaddrinfo(addresses);
    if (m_fd < 0) {
        fail("cannot connect: " + lastError);
        return false;
    }
    return true;
}

bool DisplayServer::peerClosed() {
    // tev never writes to its clients, so anything readable is the end of
    // the stream (the viewer quit) or an error. Checked before each image,
    // since a write into a connection the peer has closed may still succeed
    // (it lands in the kernel's buffer) and only a later one fails.
    pollfd p{m_fd, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0 || (p.revents & (POLLIN | POLLHUP | POLLERR)) == 0) return false;
    char c;
    const ssize_t n = ::recv(m_fd, &c, 1, MSG_PEEK | MSG_DONTWAIT);
    if (n > 0) return false;  // not tev: it never sends; leave it unread
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return false;
    fail(n == 0 ? "the viewer closed the connection" : errnoText(errno));
    return true;
}

bool DisplayServer::writePacket(const std::vector<unsigned char>& packet) {
    size_t sent = 0;
    while (sent < packet.size()) {
        // MSG_NOSIGNAL: a viewer gone away is EPIPE here, not a SIGPIPE that
        // would kill the render.
        const ssize_t n = ::send(m_fd, packet.data() + sent, packet.size() - sent, MSG_NOSIGNAL);
        if (n > 0) {
            sent += size_t(n);
            continue;
        }
        const int err = errno;
        if (n < 0 && err == EINTR) continue;
        if (n < 0 && (err == EAGAIN || err == EWOULDBLOCK)) {
            char seconds[32];
            std::snprintf(seconds, sizeof seconds, "%g", kSendTimeoutSeconds);
            fail(std::string("the viewer took no data for ") + seconds + " s");
        } else if (n < 0 && (err == EPIPE || err == ECONNRESET)) {
            fail("the viewer closed the connection");
        } else {
            fail("write failed: " + (n < 0 ? errnoText(err) : std::string("no progress")));
        }
        return false;
    }
    return true;
}

void DisplayServer::send(const Film& image, const std::string& name) {
    if (m_fd < 0 || peerClosed()) return;
    const int width = image.width(), height = image.height();
    if (width <= 0 || height <= 0) return;
    if (name != m_createdName || width != m_createdWidth || height != m_createdHeight) {
        if (!writePacket(createImagePacket(name, width, height).bytes())) return;
        m_createdName = name;
        m_createdWidth = width;
        m_createdHeight = height;
    }
    for (int y = 0; y < height; y += kTileSize)
        for (int x = 0; x < width; x += kTileSize) {
            const int w = std::min(kTileSize, width - x), h = std::min(kTileSize, height - y);
            if (!writePacket(updateImagePacket(name, image, x, y, w, h).bytes())) return;
        }
}

}  // namespace rb
