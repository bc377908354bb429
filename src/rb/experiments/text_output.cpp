#include "rb/experiments/text_output.h"

#include "rb/core/atomic_file.h"
#include "rb/core/error.h"

#include <cerrno>
#include <cstring>
#include <fstream>

namespace rb {

void writeTextAtomically(const std::string& path, const std::string& text) {
    writeAtomically(path, [&](const std::string& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        out.close();
        if (!out) throw InputError(FileLoc{path}, std::string("cannot write output: ") + std::strerror(errno));
    });
}

}  // namespace rb
