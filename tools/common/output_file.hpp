// SPDX-License-Identifier: MIT
// An output of the host tools: a file, or standard output for "-". Every failure is an InputError that
// names the path: "PATH: cannot open for writing" when opening, "PATH: write failed" when flushing or closing.
#pragma once

#include <sys/stat.h>

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

#include "errors.hpp"

namespace drtool {

class OutputFile {
  public:
    // buffer_bytes > 0 gives the stream a full buffer of that size (for outputs as long as their input).
    explicit OutputFile(const std::string& path, std::size_t buffer_bytes = 0) : path_(path) {
        if (path == "-") {
            f_ = stdout;
        } else {
            f_ = std::fopen(path.c_str(), "wb");
            if (f_ == nullptr) throw InputError(path + ": cannot open for writing");
            owned_ = true;
        }
        if (buffer_bytes > 0) std::setvbuf(f_, nullptr, _IOFBF, buffer_bytes);
    }
    ~OutputFile() {
        if (owned_) std::fclose(f_);
    }
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    std::FILE* get() const { return f_; }

    // Flushes (and closes a file); throws "write failed" if anything written did not reach it.
    void close() {
        const bool failed = std::fflush(f_) != 0 || std::ferror(f_) != 0;
        if (owned_) {
            owned_ = false;
            if (std::fclose(f_) != 0) throw InputError(path_ + ": write failed");
        }
        if (failed) throw InputError(path_ + ": write failed");
    }

  private:
    std::string path_;
    std::FILE* f_ = nullptr;
    bool owned_ = false;
};

// Throws UsageError when output ("-o") is the same file as input (another path or a link to it included): a tool
// that writes while it reads would overwrite its input before reading it. "-" (a stream) is never a file here.
inline void refuse_output_onto_input(const std::string& output, const std::string& input) {
    if (output.empty() || output == "-" || input == "-") return;
    struct stat so {}, si {};
    if (::stat(output.c_str(), &so) != 0 || ::stat(input.c_str(), &si) != 0) return;  // a new file: not the input
    if (so.st_dev == si.st_dev && so.st_ino == si.st_ino)
        throw UsageError("the output " + output + " is the input file " + input +
                         ": writing it would destroy the input while it is read; choose another output");
}

// Writes text to path ("-": standard output) and closes it, with OutputFile's errors.
inline void write_text_file(const std::string& path, std::string_view text) {
    OutputFile out(path);
    std::fwrite(text.data(), 1, text.size(), out.get());
    out.close();
}

}  // namespace drtool
