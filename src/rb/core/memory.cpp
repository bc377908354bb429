#include "rb/core/memory.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

namespace rb {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// "Key:   1234 kB" from a /proc file, in bytes; nullopt-like -1 when absent.
double procKilobytes(const char* path, const std::string& key) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.compare(0, key.size(), key) != 0 || line.size() <= key.size() || line[key.size()] != ':') continue;
        double kb = 0;
        if (std::sscanf(line.c_str() + key.size() + 1, "%lf", &kb) == 1) return kb * 1024;
    }
    return -1;
}

/// One number from a cgroup v2 file ("max" and unreadable files: infinity).
double cgroupValue(const char* path) {
    std::ifstream in(path);
    std::string text;
    if (!(in >> text) || text == "max") return kInfinity;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    return end && *end == '\0' ? v : kInfinity;
}

double rlimitLeft(int resource, double used) {
    rlimit r{};
    if (getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return kInfinity;
    return std::max(0.0, double(r.rlim_cur) - std::max(0.0, used));
}

}  // namespace

double MemoryEstimate::total() const {
    double sum = 0;
    for (const Part& p : parts) sum += p.bytes;
    return sum;
}

std::string MemoryEstimate::describe() const {
    std::vector<Part> sorted = parts;
    std::stable_sort(sorted.begin(), sorted.end(), [](const Part& a, const Part& b) { return a.bytes > b.bytes; });
    std::string out = formatBytes(total()) + ":";
    for (size_t i = 0; i < sorted.size(); ++i)
        out += (i ? ", " : " ") + sorted[i].what + " " + formatBytes(sorted[i].bytes);
    return out;
}

double availableMemoryBytes() {
    double limit = kInfinity;
    const double available = procKilobytes("/proc/meminfo", "MemAvailable");
    if (available >= 0) limit = std::min(limit, available);
    const double cgroupMax = cgroupValue("/sys/fs/cgroup/memory.max");
    if (std::isfinite(cgroupMax)) {
        const double current = cgroupValue("/sys/fs/cgroup/memory.current");
        limit = std::min(limit, std::max(0.0, cgroupMax - (std::isfinite(current) ? current : 0)));
    }
    limit = std::min(limit, rlimitLeft(RLIMIT_AS, procKilobytes("/proc/self/status", "VmSize")));
    limit = std::min(limit, rlimitLeft(RLIMIT_DATA, procKilobytes("/proc/self/status", "VmData")));
    return limit;
}

double memoryLimitBytes(double maxMemoryGiB) {
    return maxMemoryGiB > 0 ? maxMemoryGiB * 1024.0 * 1024.0 * 1024.0 : availableMemoryBytes();
}

std::string memoryShortfall(const MemoryEstimate& estimate, double limitBytes, const std::string& limitSource,
                            const std::string& context) {
    if (!(estimate.total() > limitBytes)) return {};
    return context + " needs about " + estimate.describe() + "; more than the " + formatBytes(limitBytes) + " " +
           limitSource;
}

std::string formatBytes(double bytes) {
    static const char* const units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int u = 0;
    while (bytes >= 1024 && u < 6) bytes /= 1024, ++u;
    char b[32];
    std::snprintf(b, sizeof b, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
    return b;
}

}  // namespace rb
