#pragma once
// Live view: progressive images sent to the tev image viewer
// (https://github.com/Tom94/tev) over TCP in tev's own IPC protocol, as
// pbrt-v4's `--display-server HOST:PORT` does. tev listens on 127.0.0.1:14158
// by default; a remote render reaches it through `ssh -L` (docs/live-view.md).
//
// A viewer is a convenience, never a reason to stop or change a render: any
// failure (refused, unknown host, no answer, a viewer that goes away, a write
// error) gives one warning and every later send() is a no-op. The image sent
// is the caller's Film, read only, so the render is untouched.

#include "rb/image/film.h"

#include <functional>
#include <string>
#include <vector>

namespace rb {

/// "HOST:PORT" split at the last colon; "[::1]:14158" loses its brackets.
struct HostPort {
    std::string host, port;
};

/// Throws InputError "<flag>: ..." unless `value` is HOST:PORT with a
/// non-empty host and a decimal port in 1..65535.
HostPort parseHostPort(const std::string& flag, const std::string& value);

class DisplayServer {
public:
    /// Receives each warning as one whole line without the newline.
    using Warn = std::function<void(const std::string&)>;
    /// A black-holed host must not hang the start of a render.
    static constexpr double kConnectTimeoutSeconds = 2;
    /// A viewer that stops reading (tev hung, a stalled tunnel) holds up a
    /// write at most this long, once: then the sender gives up.
    static constexpr double kSendTimeoutSeconds = 3;
    /// Tiles of at most kTileSize^2 RGB pixels (192 KiB of floats), as
    /// pbrt-v4 sends, well inside the 1 MiB tev reads a packet into before
    /// it grows its buffer (tev Ipc.cpp, SocketConnection).
    static constexpr int kTileSize = 128;

    /// `flagName` starts each warning ("--display-server"); `warn` defaults
    /// to a line on stderr.
    explicit DisplayServer(std::string flagName = "--display-server", Warn warn = {});
    ~DisplayServer();
    DisplayServer(const DisplayServer&) = delete;
    DisplayServer& operator=(const DisplayServer&) = delete;

    /// Connects to `hostPort` (parsed with parseHostPort, so a bad value
    /// throws InputError). On failure: one warning, false, and send() is a
    /// no-op from then on.
    bool connect(const std::string& hostPort, double timeoutSeconds = kConnectTimeoutSeconds);
    /// Shows `image` in tev as `name`: CreateImage (R, G, B at the image's
    /// size) the first time or when the name or size changes, then
    /// UpdateImageV3 tiles that cover every pixel once. A failure is one
    /// warning and closes the connection; not connected, a no-op.
    void send(const Film& image, const std::string& name);
    bool connected() const { return m_fd >= 0; }
    /// Warnings given so far (at most one).
    int warnings() const { return m_warnings; }

private:
    void fail(const std::string& reason);
    bool writePacket(const std::vector<unsigned char>& packet);
    bool peerClosed();

    std::string m_flag, m_hostPort;
    Warn m_warn;
    int m_fd = -1;
    int m_warnings = 0;
    std::string m_createdName;
    int m_createdWidth = -1, m_createdHeight = -1;
};

}  // namespace rb
