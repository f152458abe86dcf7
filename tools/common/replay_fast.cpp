// SPDX-License-Identifier: MIT
#include "replay_fast.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

#include "step_block.hpp"
#include "trace.hpp"

namespace drtool {

namespace {

constexpr signed char kSeq = 4;  // column kinds: 0..3 = the count columns (kCountColumns), kSeq

// The file, mapped read-only (unmapped and closed on destruction).
class Mapping {
  public:
    explicit Mapping(const std::string& path) {
        fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd_ < 0) return;
        struct stat st {};
        if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size <= 0) return;
        size_ = static_cast<std::size_t>(st.st_size);
        void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
        if (p == MAP_FAILED) {
            size_ = 0;
            return;
        }
        data_ = static_cast<const char*>(p);
        ::madvise(p, size_, MADV_SEQUENTIAL);
    }
    ~Mapping() {
        if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
        if (fd_ >= 0) ::close(fd_);
    }
    Mapping(const Mapping&) = delete;
    Mapping& operator=(const Mapping&) = delete;
    const char* data() const { return data_; }
    std::size_t size() const { return size_; }

  private:
    int fd_ = -1;
    const char* data_ = nullptr;
    std::size_t size_ = 0;
};

// One block's rows and the two passes' scratch (one per thread, reused block after block).
struct Buffers {
    std::vector<std::int16_t> c[4];
    std::vector<std::uint64_t> dtheta48;
    std::vector<std::int32_t> dtheta32;
    std::vector<std::uint8_t> fast;
    explicit Buffers(std::size_t rows) : dtheta48(rows), dtheta32(rows), fast(rows) {
        for (auto& v : c) v.resize(rows);
    }
};

struct BlockResult {
    std::size_t rows = 0;
    std::uint64_t first_seq = 0, last_seq = 0;
    stepblock::Headings h;
    stepblock::Displacements d;
};

// The rows of [p, end) (end[-1] == '\n') into b, in the subset (replay_fast.hpp); false at the first thing outside it.
// kinds: the columns' kinds in header order.
bool parse_block(const char* p, const char* end, const std::vector<signed char>& kinds, Buffers& b, BlockResult& r) {
    const std::size_t ncol = kinds.size();
    std::size_t n = 0;
    std::uint64_t seq = 0;
    bool first = true;
    while (p < end) {
        for (std::size_t col = 0; col < ncol; ++col) {
            const char sep = (col + 1 == ncol) ? '\n' : ',';
            const signed char k = kinds[col];
            if (k == kSeq) {
                unsigned d = static_cast<unsigned char>(*p) - static_cast<unsigned>('0');
                if (d > 9u) return false;
                std::uint64_t v = d;
                const char* q = p + 1;
                if (d != 0u) {
                    const char* lim = p + 18;
                    while (q < lim && (d = static_cast<unsigned char>(*q) - static_cast<unsigned>('0')) <= 9u) {
                        v = v * 10u + d;
                        ++q;
                    }
                }
                if (*q != sep) return false;  // a digit after a leading 0, a 19th digit, or anything else
                p = q + 1;
                if (!first && v != seq + 1u) return false;
                if (first) r.first_seq = v;
                seq = v;
            } else {
                const bool neg = *p == '-';
                const char* q = p + (neg ? 1 : 0);
                unsigned d = static_cast<unsigned char>(*q) - static_cast<unsigned>('0');
                if (d > 9u) return false;
                unsigned v = d;
                ++q;
                if (d == 0u) {
                    if (neg) return false;  // "-0"
                } else {
                    const char* lim = q + 4;
                    while (q < lim && (d = static_cast<unsigned char>(*q) - static_cast<unsigned>('0')) <= 9u) {
                        v = v * 10u + d;
                        ++q;
                    }
                }
                if (*q != sep) return false;
                if (v > 32767u + (neg ? 1u : 0u)) return false;
                p = q + 1;
                b.c[k][n] = static_cast<std::int16_t>(neg ? -static_cast<int>(v) : static_cast<int>(v));
            }
        }
        first = false;
        ++n;
    }
    r.rows = n;
    r.last_seq = seq;
    return true;
}

}  // namespace

std::optional<FastReplayResult> replay_fast(const std::string& path, unsigned long header_line, const std::vector<std::string>& columns,
                                            const dr_config_t& cfg, std::string* why_not, const FastReplayOptions& opt) {
    auto no = [why_not](const char* why) -> std::optional<FastReplayResult> {
        if (why_not != nullptr) *why_not = why;
        return std::nullopt;
    };
    std::vector<signed char> kinds;
    bool has_seq = false;
    for (const std::string& c : columns) {
        signed char k = -1;
        for (int i = 0; i < 4; ++i)
            if (c == kCountColumns[i]) k = static_cast<signed char>(i);
        if (c == "seq") {
            k = kSeq;
            has_seq = true;
        }
        if (k < 0) return no("a column other than seq and the four counts");
        kinds.push_back(k);
    }
    if (kinds.size() != (has_seq ? 5u : 4u)) return no("not the four count columns");
    const Mapping m(path);
    if (m.data() == nullptr) return no("not a regular file that can be mapped");
    const char* const base = m.data();
    const std::size_t size = m.size();
    // the data rows start after the header row's line end
    std::size_t data = 0;
    for (unsigned long line = 0; line < header_line; ++line) {
        const void* nl = std::memchr(base + data, '\n', size - data);
        if (nl == nullptr) return no("no data row");
        data = static_cast<std::size_t>(static_cast<const char*>(nl) - base) + 1u;
    }
    if (data >= size) return no("no data row");
    if (base[size - 1] != '\n') return no("the last line has no line end");

    const std::size_t block = std::max<std::size_t>(opt.block_bytes, 64);
    const std::size_t nblocks = (size - data + block - 1) / block;
    // block k: the rows that start in [data + k * block, data + (k + 1) * block)
    auto block_start = [&](std::size_t k) -> std::size_t {
        if (k == 0) return data;
        const std::size_t from = data + k * block - 1u;
        if (from >= size) return size;
        const void* nl = std::memchr(base + from, '\n', size - from);
        return static_cast<std::size_t>(static_cast<const char*>(nl) - base) + 1u;  // found: the file ends with '\n'
    };
    unsigned threads = opt.threads;
    if (threads == 0) threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
    threads = static_cast<unsigned>(std::min<std::size_t>(threads, nblocks));
    const stepblock::Isa isa = opt.allow_simd ? stepblock::best_isa() : stepblock::Isa::kScalar;

    std::vector<BlockResult> results(nblocks);
    // The heading at each block's start, once known (a chain: block k's start and sum give block k + 1's start).
    std::vector<std::uint64_t> start_heading(nblocks + 1, 0);
    std::vector<char> known(nblocks + 1, 0);
    known[0] = 1;
    bool abort = false;
    std::mutex mu;
    std::condition_variable cv;
    const std::size_t max_rows = block / 8u + 2u;  // a row is 8 bytes or more ("0,0,0,0\n")

    auto work = [&](unsigned t) {
        Buffers b(max_rows);
        for (std::size_t k = t; k < nblocks; k += threads) {
            BlockResult& r = results[k];
            const std::size_t s = block_start(k), e = block_start(k + 1);
            bool ok = s >= e || parse_block(base + s, base + e, kinds, b, r);
            const stepblock::Rows rows{b.c[0].data(), b.c[1].data(), b.c[2].data(), b.c[3].data(), r.rows};
            const stepblock::Scratch sc{b.dtheta48.data(), b.dtheta32.data(), b.fast.data()};
            if (ok) r.h = stepblock::heading_changes(cfg, rows, sc, isa);
            std::uint64_t h0 = 0;
            {
                std::unique_lock<std::mutex> lock(mu);
                if (!ok) {
                    abort = true;
                    cv.notify_all();
                    return;
                }
                cv.wait(lock, [&] { return abort || known[k] != 0; });
                if (abort) return;
                h0 = start_heading[k];
                start_heading[k + 1] = (h0 + r.h.sum48) & stepblock::kMask48;
                known[k + 1] = 1;
            }
            cv.notify_all();
            r.d = stepblock::displacements(cfg, rows, sc, h0, isa);
        }
    };
    {
        std::vector<std::thread> pool;
        for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t);
        work(0);
        for (auto& th : pool) th.join();
    }
    if (abort) return no("a line outside the parallel replay's subset");

    FastReplayResult out;
    const std::int64_t limit = (std::int64_t{1} << 47) - (std::int64_t{1} << 40);  // 2^31 - 2^24 counts, Q16
    std::int64_t x = 0, y = 0;
    bool have_seq = false;
    std::uint64_t last_seq = 0;
    for (const BlockResult& r : results) {
        if (r.rows == 0) continue;
        if (has_seq) {
            if (have_seq && r.first_seq != last_seq + 1u) return no("a seq break between blocks");
            have_seq = true;
            last_seq = r.last_seq;
        }
        const std::uint64_t ax = (x < 0 ? 0u - static_cast<std::uint64_t>(x) : static_cast<std::uint64_t>(x));
        const std::uint64_t ay = (y < 0 ? 0u - static_cast<std::uint64_t>(y) : static_cast<std::uint64_t>(y));
        if (r.d.abs_dx_q16 >= static_cast<std::uint64_t>(limit) || r.d.abs_dy_q16 >= static_cast<std::uint64_t>(limit) ||
            ax + r.d.abs_dx_q16 >= static_cast<std::uint64_t>(limit) || ay + r.d.abs_dy_q16 >= static_cast<std::uint64_t>(limit))
            return no("the position could reach the int32 count limits (saturation)");
        x += r.d.dx_q16;
        y += r.d.dy_q16;
        out.samples += r.rows;
        out.saturated += r.h.saturated;
        out.max_abs_residual = std::max(out.max_abs_residual, r.h.max_abs_residual);
    }
    dr_pose_reset(&out.pose);
    // x = counts * 2^16 + frac (|x| < 2^47): floor and remainder
    out.pose.x.counts = static_cast<std::int32_t>(x >> 16);
    out.pose.x.frac_q16 = static_cast<std::uint16_t>(static_cast<std::uint64_t>(x) & 0xFFFFu);
    out.pose.y.counts = static_cast<std::int32_t>(y >> 16);
    out.pose.y.frac_q16 = static_cast<std::uint16_t>(static_cast<std::uint64_t>(y) & 0xFFFFu);
    const std::uint64_t h = start_heading[nblocks];
    out.pose.heading_bam32 = static_cast<std::uint32_t>(h >> 16);
    out.pose.heading_frac_q16 = static_cast<std::uint16_t>(h & 0xFFFFu);
    return out;
}

}  // namespace drtool
