// SPDX-License-Identifier: MIT
#include "engine/io/atomic_file.hpp"

#include <cerrno>
#include <fstream>

namespace fs = std::filesystem;

namespace wcmps {

void throw_output_error(const std::string& message, const std::error_code& ec) {
    throw OutputError(message + ": " + ec.message());
}

void write_file_atomic(const fs::path& path, const std::string& text) {
    const fs::path tmp = path.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out)
            throw_output_error("cannot write " + tmp.string(),
                               std::error_code(errno, std::generic_category()));
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw_output_error("cannot rename " + tmp.string() + " to " + path.string(), ec);
}

}  // namespace wcmps
