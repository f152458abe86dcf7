// SPDX-License-Identifier: MIT
#include "replay_fast.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>

#include "step_block.hpp"
#include "trace.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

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

// n entries of T, not initialised (new T[n]): what a block uses is written before it is read (the parse fills rows
// [0, n), each pass reads and writes only those), so zeroing the whole capacity would only cost time and pages.
template <class T>
class RowArray {
  public:
    explicit RowArray(std::size_t n) : p_(new T[n]) {}
    T* data() { return p_.get(); }
    const T* data() const { return p_.get(); }
    T& operator[](std::size_t i) { return p_[i]; }

  private:
    std::unique_ptr<T[]> p_;
};

// One block's rows and the two passes' scratch (a pool of them, each reused block after block).
struct Buffers {
    RowArray<std::int16_t> c[4];
    RowArray<std::uint64_t> dtheta48;
    RowArray<std::int32_t> dtheta32;
    RowArray<std::uint8_t> fast;
    // the row kernel's rows: counts (4 int16 per row, in field order), seq (its digits ending the word, or kSlowSeq),
    // and the seq of the rows that took parse_row_scalar (row, value)
    RowArray<std::uint64_t> aos, seqw;
    std::vector<std::pair<std::size_t, std::uint64_t>> slow_seq;
    explicit Buffers(std::size_t rows)
        : c{RowArray<std::int16_t>(rows), RowArray<std::int16_t>(rows), RowArray<std::int16_t>(rows), RowArray<std::int16_t>(rows)},
          dtheta48(rows), dtheta32(rows), fast(rows), aos(rows), seqw(rows) {}
    // the first n rows and the passes' scratch, as the two passes take them
    stepblock::Rows rows(std::size_t n) { return {c[0].data(), c[1].data(), c[2].data(), c[3].data(), n}; }
    stepblock::Scratch scratch() { return {dtheta48.data(), dtheta32.data(), fast.data()}; }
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


#if defined(__x86_64__) || defined(__i386__)
#define DR_REPLAY_FAST_X86 1
#define DR_AVX2 __attribute__((target("avx2,bmi,bmi2,popcnt")))

// The unsigned decimal in a little-endian word whose bytes are ASCII digits after zero bytes (the most significant digit
// first, the last digit in the top byte; 1..8 digits), by SWAR: pairs, quads and the eight summed.
inline std::uint32_t digits8(std::uint64_t x) {
    x &= 0x0F0F0F0F0F0F0F0Fu;
    x = (x * 2561u) >> 8;  // 10 * 2^8 + 1
    x = ((x & 0x00FF00FF00FF00FFu) * 6553601u) >> 16;  // 100 * 2^16 + 1
    return static_cast<std::uint32_t>(((x & 0x0000FFFF0000FFFFu) * 42949672960001u) >> 32);  // 10000 * 2^32 + 1
}

DR_AVX2 inline std::uint64_t byte_mask(__m256i lo, __m256i hi, char c) {
    const __m256i k = _mm256_set1_epi8(c);
    return static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(lo, k))) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(hi, k)))) << 32);
}
DR_AVX2 inline std::uint64_t digit_mask(__m256i lo, __m256i hi) {
    const __m256i z = _mm256_set1_epi8('0'), nine = _mm256_set1_epi8(9);
    const __m256i dl = _mm256_sub_epi8(lo, z), dh = _mm256_sub_epi8(hi, z);
    return static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(_mm256_min_epu8(dl, nine), dl))) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(_mm256_min_epu8(dh, nine), dh)))) << 32);
}

// The table of the row kernel below: a row's count part (the ',' after seq, then the four count fields, then '\n')
// of at most 16 bytes, by its separators' positions: key = the separator mask (bit j: byte j is ',' or '\n') without
// bit 0, so bit L - 1 is the '\n' at offset L <= 15. An entry is the pshufb control that moves field j's characters,
// right-aligned, into bytes 4j..4j+3 (0x80: a zero byte), or none (kNoRow) when the key is not four fields of 1..4
// characters. Built once, from the field lengths.
struct CountPartTable {
    static constexpr std::uint8_t kNoRow = 0xFF;
    std::uint8_t layout[1u << 15];  // key -> index into shuffle, or kNoRow
    alignas(16) std::uint8_t shuffle[256][16];
    CountPartTable() {
        std::memset(layout, kNoRow, sizeof layout);
        unsigned n = 0;
        for (unsigned l1 = 1; l1 <= 4; ++l1)
            for (unsigned l2 = 1; l2 <= 4; ++l2)
                for (unsigned l3 = 1; l3 <= 4; ++l3)
                    for (unsigned l4 = 1; l4 <= 4; ++l4) {
                        const unsigned len[4] = {l1, l2, l3, l4};
                        if (l1 + l2 + l3 + l4 + 4u > 15u) continue;  // the '\n' beyond byte 15
                        std::uint8_t* sh = shuffle[n];
                        std::memset(sh, 0x80, 16);
                        unsigned key = 0, at = 0;  // at: the separator before field j
                        for (unsigned j = 0; j < 4; ++j) {
                            for (unsigned c = 0; c < len[j]; ++c) sh[4u * j + 4u - len[j] + c] = static_cast<std::uint8_t>(at + 1u + c);
                            at += len[j] + 1u;
                            key |= 1u << (at - 1u);  // the mask's bit `at`, without bit 0
                        }
                        layout[key] = static_cast<std::uint8_t>(n++);
                    }
    }
};
const CountPartTable& count_part_table() {
    static const CountPartTable t;
    return t;
}

constexpr std::uint64_t kSlowSeq = ~std::uint64_t{0};  // a seqw entry whose row took parse_row_scalar

// The row kernel's second half: the counts of rows [0, n) to their columns (a 4 x 8 transpose of int16 per 8 rows),
// and each row's seq word (but kSlowSeq ones) checked to be first_seq + its row, 4 rows per vector.
DR_AVX2 bool rows_to_columns(Buffers& b, std::size_t n, const std::vector<signed char>& kinds, std::uint64_t first_seq) {
    std::int16_t* col[4];
    for (std::size_t j = 0; j < 4; ++j) col[j] = b.c[kinds[1 + j]].data();
    const std::uint64_t* aos = b.aos.data();
    const std::uint64_t* seqw = b.seqw.data();
    const __m256i ascii0 = _mm256_set1_epi8('0');
    const __m256i mul10 = _mm256_set1_epi16(0x010A), mul100 = _mm256_set1_epi32(0x00010064);
    const __m256i slow = _mm256_set1_epi64x(static_cast<long long>(kSlowSeq));
    const __m256i k10000 = _mm256_set1_epi64x(10000), four = _mm256_set1_epi64x(4);
    __m256i expect = _mm256_add_epi64(_mm256_set1_epi64x(static_cast<long long>(first_seq)), _mm256_setr_epi64x(0, 1, 2, 3));
    __m256i bad = _mm256_setzero_si256();
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        const __m128i q0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(aos + i));
        const __m128i q1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(aos + i + 2));
        const __m128i q2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(aos + i + 4));
        const __m128i q3 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(aos + i + 6));
        const __m128i t0 = _mm_unpacklo_epi16(q0, q1), t1 = _mm_unpackhi_epi16(q0, q1);
        const __m128i t2 = _mm_unpacklo_epi16(q2, q3), t3 = _mm_unpackhi_epi16(q2, q3);
        const __m128i u0 = _mm_unpacklo_epi16(t0, t1), u1 = _mm_unpackhi_epi16(t0, t1);
        const __m128i u2 = _mm_unpacklo_epi16(t2, t3), u3 = _mm_unpackhi_epi16(t2, t3);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(col[0] + i), _mm_unpacklo_epi64(u0, u2));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(col[1] + i), _mm_unpackhi_epi64(u0, u2));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(col[2] + i), _mm_unpacklo_epi64(u1, u3));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(col[3] + i), _mm_unpackhi_epi64(u1, u3));
        for (std::size_t h = 0; h < 8; h += 4) {
            const __m256i w = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(seqw + i + h));
            // digit pairs, then quads (the word's two 32-bit halves: the high and the low four digits)
            const __m256i quads = _mm256_madd_epi16(_mm256_maddubs_epi16(_mm256_subs_epu8(w, ascii0), mul10), mul100);
            const __m256i v = _mm256_add_epi64(_mm256_mul_epu32(quads, k10000), _mm256_srli_epi64(quads, 32));
            bad = _mm256_or_si256(bad, _mm256_andnot_si256(_mm256_cmpeq_epi64(w, slow), _mm256_xor_si256(v, expect)));
            expect = _mm256_add_epi64(expect, four);
        }
    }
    if (!_mm256_testz_si256(bad, bad)) return false;
    for (; i < n; ++i) {
        const std::uint64_t a = aos[i];
        col[0][i] = static_cast<std::int16_t>(a & 0xFFFFu);
        col[1][i] = static_cast<std::int16_t>((a >> 16) & 0xFFFFu);
        col[2][i] = static_cast<std::int16_t>((a >> 32) & 0xFFFFu);
        col[3][i] = static_cast<std::int16_t>(a >> 48);
        if (seqw[i] != kSlowSeq && digits8(seqw[i]) != first_seq + i) return false;
    }
    return true;
}

// One row [s, e) (e: its '\n'), in the subset as the chunk checks left it (characters, empty fields, signs, leading
// zeros), the slow way: seq (1..18 digits, no sign) and four counts in int16. The row kernel's path for what its
// table does not hold.
bool parse_row_scalar(const char* s, const char* e, std::uint64_t& seq, std::int16_t out[4]) {
    const char* q = s;
    if (*q == '-') return false;
    std::uint64_t v = 0;
    unsigned nd = 0;
    for (; *q != ','; ++q) {
        if (q == e || ++nd > 18u) return false;
        v = v * 10u + static_cast<unsigned>(*q - '0');
    }
    seq = v;
    for (unsigned j = 0; j < 4; ++j) {
        ++q;  // the separator before field j
        const bool neg = *q == '-';
        if (neg) ++q;
        unsigned c = 0;
        nd = 0;
        for (; *q != ',' && *q != '\n'; ++q) {
            if (++nd > 5u) return false;
            c = c * 10u + static_cast<unsigned>(*q - '0');
        }
        if (c > 32767u + (neg ? 1u : 0u)) return false;
        if ((*q == '\n') != (j == 3u) || (j == 3u && q != e)) return false;  // exactly five fields
        out[j] = static_cast<std::int16_t>(neg ? -static_cast<int>(c) : static_cast<int>(c));
    }
    return true;
}

// What a chunk's checks carry to the next (bit 63 of the previous chunk's masks); a block starts as after a line end.
struct ChunkCarry {
    std::uint64_t sep = 1, minus = 0, lz = 0, nl = 1;
};

// The chunk checks of the AVX2 parses on the 64 bytes at q (only the bytes of `valid` are the block's), into bad (a bit
// set: outside the subset). kSeqFirst (parse_block_avx2_rows): seq, the first field, has no sign, and the offsets
// (base + i) of the line ends are appended at out. Else (parse_block_avx2_four: the four counts alone) the offsets of
// every separator are, and the line ends are counted into newlines.
template <bool kSeqFirst>
DR_AVX2 __attribute__((always_inline)) inline void scan_chunk(const char* q, std::uint64_t valid, std::uint32_t base, ChunkCarry& cc,
                                                              std::uint64_t& bad, std::uint32_t*& out, std::uint64_t& newlines) {
    const __m256i lo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q));
    const __m256i hi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q + 32));
    const std::uint64_t nl = byte_mask(lo, hi, '\n') & valid;
    const std::uint64_t sep = (byte_mask(lo, hi, ',') & valid) | nl;
    const std::uint64_t minus = byte_mask(lo, hi, '-') & valid;
    const std::uint64_t zero = byte_mask(lo, hi, '0') & valid;
    const std::uint64_t digit = digit_mask(lo, hi) & valid;
    const std::uint64_t after_sep = (sep << 1) | cc.sep;
    const std::uint64_t after_minus = (minus << 1) | cc.minus;
    const std::uint64_t lz = zero & after_sep;
    bad |= (digit | sep | minus) ^ valid;                  // any other character ('#', '\r', ' ', '+', ...)
    bad |= sep & after_sep;                                // an empty field (or a blank line)
    bad |= minus & ~after_sep;                             // '-' other than first in its field
    if (kSeqFirst) bad |= minus & ((nl << 1) | cc.nl);     // a sign on seq
    bad |= after_minus & valid & ~digit;                   // '-' without a digit after it
    bad |= after_minus & zero;                             // "-0..."
    bad |= digit & ((lz << 1) | cc.lz);                    // a leading zero
    cc.sep = sep >> 63;
    cc.minus = minus >> 63;
    cc.lz = lz >> 63;
    cc.nl = nl >> 63;
    std::uint64_t at = kSeqFirst ? nl : sep;
    if (!kSeqFirst) newlines += static_cast<std::uint64_t>(_mm_popcnt_u64(nl));
    const std::size_t cnt = static_cast<std::size_t>(_mm_popcnt_u64(at));
    for (std::size_t w = 0; w < cnt; w += 4) {  // 4 at a time, past cnt harmlessly (tzcnt of 0 is 64)
        out[w] = base + static_cast<std::uint32_t>(_tzcnt_u64(at));
        at = _blsr_u64(at);
        out[w + 1] = base + static_cast<std::uint32_t>(_tzcnt_u64(at));
        at = _blsr_u64(at);
        out[w + 2] = base + static_cast<std::uint32_t>(_tzcnt_u64(at));
        at = _blsr_u64(at);
        out[w + 3] = base + static_cast<std::uint32_t>(_tzcnt_u64(at));
        at = _blsr_u64(at);
    }
    out += cnt;
}

// The chunk checks of a 4 KiB group [c0, c_end) of the block at p (len bytes) by scan_chunk<kSeqFirst>, the offsets
// appended at out; false when any byte is outside the subset.
template <bool kSeqFirst>
DR_AVX2 __attribute__((always_inline)) inline bool scan_group(const char* p, std::size_t c0, std::size_t c_end, ChunkCarry& cc,
                                                              std::uint32_t*& out, std::uint64_t& newlines) {
    std::uint64_t bad = 0;
    std::size_t c = c0;
    for (; c + 64 <= c_end; c += 64) scan_chunk<kSeqFirst>(p + c, ~std::uint64_t{0}, static_cast<std::uint32_t>(c), cc, bad, out, newlines);
    if (c < c_end)
        scan_chunk<kSeqFirst>(p + c, (std::uint64_t{1} << (c_end - c)) - 1u, static_cast<std::uint32_t>(c), cc, bad, out, newlines);
    return bad == 0;
}

// The layout the four counts alone, in any order, with AVX2 (parse_block's rows and verdict): the chunk checks with an
// index of every separator; then each row's four counts converted together from it, so that rows do not wait for each
// other: their 8-byte words moved so that the digits end the word, '0' and '-' subtracted with saturation (a sign and
// the bytes before the field become 0), and digit pairs, quads and octets summed by multiply-adds. Needs 64 readable
// bytes after end (the caller pads the file's last block).
DR_AVX2 bool parse_block_avx2_four(const char* p, const char* end, const std::vector<signed char>& kinds, Buffers& b, BlockResult& r) {
    constexpr std::size_t ncol = 4;
    const std::size_t len = static_cast<std::size_t>(end - p);
    // The separators' offsets, kIndexChunks chunks of 64 bytes at a time. idx[0] is the separator before the next row
    // (the block's start counts as one at offset -1), then the ones not used by a row yet.
    constexpr std::size_t kIndexChunks = 64;
    std::uint32_t idx[1 + ncol + 64 * kIndexChunks + 8];
    idx[0] = 0xFFFFFFFFu;
    std::size_t have = 1;
    std::size_t n = 0;
    std::uint64_t newlines = 0;
    ChunkCarry chunks;
    std::int16_t* col[4];
    for (std::size_t j = 0; j < 4; ++j) col[j] = b.c[kinds[j]].data();
    const __m256i ascii0 = _mm256_set1_epi8('0');
    const __m256i mul10 = _mm256_set1_epi16(0x010A);    // bytes 10, 1
    const __m256i mul100 = _mm256_set1_epi32(0x00010064);  // words 100, 1
    const __m128i one = _mm_set1_epi32(1);
    const __m128i five = _mm_set1_epi32(5);
    const __m256i minus64 = _mm256_set1_epi64x('-');
    const __m256i byte0 = _mm256_set1_epi64x(0xFF);
    const __m256i lim = _mm256_set1_epi64x(32767);
    for (std::size_t c0 = 0; c0 < len; c0 += 64 * kIndexChunks) {
        std::uint32_t* out = idx + have;
        if (!scan_group<false>(p, c0, std::min(len, c0 + 64 * kIndexChunks), chunks, out, newlines)) return false;
        have = static_cast<std::size_t>(out - idx);
        // the rows whose separators are all known: row i's are idx[k + 1 .. k + ncol], idx[k] the one before it
        std::size_t k = 0;
        for (; have - 1 - k >= ncol; k += ncol) {
            const std::uint32_t* e = idx + k;
            // the four count fields: [e[j] + 1, e[j + 1])
            const __m128i before = _mm_loadu_si128(reinterpret_cast<const __m128i*>(e));
            const __m128i after = _mm_loadu_si128(reinterpret_cast<const __m128i*>(e + 1));
            const __m128i start = _mm_add_epi32(before, one);
            const __m128i flen = _mm_sub_epi32(after, start);  // 1..: with the sign
            // (the four words straight into a vector: stored to memory and loaded as one, they would wait for the stores)
            auto word = [p](std::uint32_t at) {
                std::int64_t x;
                std::memcpy(&x, p + at, 8);
                return x;
            };
            const __m256i words = _mm256_set_epi64x(word(e[3] + 1u), word(e[2] + 1u), word(e[1] + 1u), word(e[0] + 1u));
            const __m256i neg = _mm256_cmpeq_epi64(_mm256_and_si256(words, byte0), minus64);
            const __m256i l64 = _mm256_cvtepu32_epi64(flen);
            // digits (and a sign) in the top bytes: shift by 8 * (8 - len); a longer field fails the checks below
            const __m256i shifted = _mm256_sllv_epi64(words, _mm256_slli_epi64(_mm256_sub_epi64(_mm256_set1_epi64x(8), l64), 3));
            const __m256i d = _mm256_subs_epu8(shifted, ascii0);
            const __m256i pairs = _mm256_maddubs_epi16(d, mul10);
            const __m256i quads = _mm256_madd_epi16(pairs, mul100);
            const __m256i v = _mm256_add_epi64(_mm256_mul_epu32(quads, _mm256_set1_epi64x(10000)), _mm256_srli_epi64(quads, 32));
            // at most 5 digits after the sign, and within int16: v <= 32767 + neg
            const __m128i digits = _mm_sub_epi32(flen, _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(
                                                           _mm256_and_si256(neg, _mm256_set1_epi64x(1)), _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6))));
            const __m256i too_big = _mm256_cmpgt_epi64(v, _mm256_sub_epi64(lim, neg));
            if (_mm256_movemask_epi8(too_big) != 0 || _mm_movemask_epi8(_mm_cmpgt_epi32(digits, five)) != 0) return false;
            const __m256i sv = _mm256_sub_epi64(_mm256_xor_si256(v, neg), neg);
            col[0][n] = static_cast<std::int16_t>(_mm256_extract_epi16(sv, 0));
            col[1][n] = static_cast<std::int16_t>(_mm256_extract_epi16(sv, 4));
            col[2][n] = static_cast<std::int16_t>(_mm256_extract_epi16(sv, 8));
            col[3][n] = static_cast<std::int16_t>(_mm256_extract_epi16(sv, 12));
            if (p[e[ncol]] != '\n') return false;  // with the count of '\n' below: one line, one row
            ++n;
        }
        for (std::size_t j = k; j < have; ++j) idx[j - k] = idx[j];
        have -= k;
    }
    if (have != 1 || newlines != n) return false;
    r.rows = n;
    return true;
}

// The rows whose line ends are nl_at[0, have) (the first starts at row_start, left after the last) into rows n0.. of
// b, in the subset as the chunk checks left it: the row kernel of parse_block_avx2_rows, a function of its own so
// that its pointers and constants keep their registers.
__attribute__((noinline)) DR_AVX2 bool table_rows(const char* p, const std::uint32_t* nl_at, std::size_t have, std::uint32_t& start,
                                                  std::size_t n0, Buffers& b) {
    std::uint32_t row_start = start;  // (a local: through the reference it would be stored and loaded every row)
    const CountPartTable& tab = count_part_table();
    std::uint64_t* aos = b.aos.data();
    std::uint64_t* seqw = b.seqw.data();
    const __m256i comma32 = _mm256_set1_epi8(','), nl32 = _mm256_set1_epi8('\n');
    __m128i minus16 = _mm_set1_epi8('-'), ascii0 = _mm_set1_epi8('0');
    __asm__("" : "+x"(minus16), "+x"(ascii0));  // opaque: kept (or spilled), not built again for every row
    const __m128i mul10 = _mm_set1_epi16(0x010A), mul100 = _mm_set1_epi32(0x00010064);
    const __m128i zero = _mm_setzero_si128();
    for (std::size_t k = 0; k < have; ++k) {
        const std::size_t n = n0 + k;
        const std::uint32_t s = row_start, e = nl_at[k];  // the row [s, e], p[e] == '\n'
        row_start = e + 1u;
        const char* rp = p + s;
        const std::uint32_t rlen = e - s;  // bytes before the '\n'
        const __m256i w = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rp));
        const std::uint64_t sep32 = static_cast<std::uint32_t>(
            _mm256_movemask_epi8(_mm256_or_si256(_mm256_cmpeq_epi8(w, comma32), _mm256_cmpeq_epi8(w, nl32))));
        // the first field's length (1..; 32: none in the window, so that the shift below stays below 64)
        const unsigned seq_len = static_cast<unsigned>(_tzcnt_u64(sep32 | (std::uint64_t{1} << 32)));
        const std::uint32_t clen = rlen - seq_len;  // the count part's '\n' offset from its ',' (a row over 31
                                                    // bytes with seq_len <= 8 has clen > 15)
        // the count part's separators up to its '\n' (bzhi: none past it), without its ','
        const auto key = static_cast<std::uint32_t>(_bzhi_u64(sep32 >> (seq_len + 1u), clen) & 0x7FFFu);
        const std::uint8_t lay = tab.layout[key];
        // (clen <= 15 puts the '\n' in the key as its top bit: without it, a row of more fields could show four
        // commas there. Three branches, each all but always taken the same way, cost less than their conditions
        // combined.)
        if (__builtin_expect(clen <= 15u, 1) && __builtin_expect(seq_len <= 8u, 1) && __builtin_expect(lay != CountPartTable::kNoRow, 1)) {
            std::uint64_t sw;
            std::memcpy(&sw, rp, 8);
            seqw[n] = sw << ((0u - 8u * seq_len) & 63u);  // the digits end the word (checked by rows_to_columns)
            const __m128i cp = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rp + seq_len));
            const __m128i x = _mm_shuffle_epi8(cp, _mm_load_si128(reinterpret_cast<const __m128i*>(tab.shuffle[lay])));
            // a slot with a '-' is negative; '-' and the zero bytes become 0 in the saturating subtraction
            // (pos: all ones in a slot without '-'; pos - (mag ^ pos) is mag there and -mag elsewhere)
            const __m128i pos = _mm_cmpeq_epi32(_mm_cmpeq_epi8(x, minus16), zero);
            const __m128i d = _mm_subs_epu8(x, ascii0);
            const __m128i mag = _mm_madd_epi16(_mm_maddubs_epi16(d, mul10), mul100);
            const __m128i val = _mm_sub_epi32(pos, _mm_xor_si128(mag, pos));
            aos[n] = static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_packs_epi32(val, val)));
        } else {
            std::int16_t c4[4];
            std::uint64_t v = 0;
            if (!parse_row_scalar(rp, p + e, v, c4)) return false;
            std::memcpy(&aos[n], c4, 8);
            seqw[n] = kSlowSeq;
            b.slow_seq.emplace_back(n, v);
        }
    }
    start = row_start;
    return true;
}

// The layout seq first, then the four counts in any order, with AVX2: the chunk checks (scan_chunk) with an index of
// the line ends only; then each row on its own (rows do not wait for each other): a 32-byte window at its
// start gives its separators, seq its length (<= 8 digits by SWAR), and the count part's separators pick a pshufb
// control (CountPartTable) that puts the four fields, right-aligned, into four 32-bit slots, converted together by
// multiply-adds, the sign from the '-' among them. A row the table does not hold (a count part over 16 bytes, a
// count over 4 characters, seq over 8 digits, a row over 32 bytes) takes parse_row_scalar. The counts go to aos (4
// int16 per row, in field order), then to the columns. Needs 64 readable bytes after end.
DR_AVX2 bool parse_block_avx2_rows(const char* p, const char* end, const std::vector<signed char>& kinds, Buffers& b, BlockResult& r) {
    const std::size_t len = static_cast<std::size_t>(end - p);
    constexpr std::size_t kIndexChunks = 64;
    std::uint32_t nl_at[64 * kIndexChunks + 8];  // the line ends of the chunks since the last rows
    std::size_t n = 0;
    const std::uint64_t* seqw = b.seqw.data();
    b.slow_seq.clear();
    std::uint32_t row_start = 0;
    ChunkCarry chunks;
    std::uint64_t unused_newlines = 0;  // (scan_group<true> indexes the line ends themselves)
    for (std::size_t c0 = 0; c0 < len; c0 += 64 * kIndexChunks) {
        std::uint32_t* out = nl_at;
        if (!scan_group<true>(p, c0, std::min(len, c0 + 64 * kIndexChunks), chunks, out, unused_newlines)) return false;
        const std::size_t have = static_cast<std::size_t>(out - nl_at);
        if (!table_rows(p, nl_at, have, row_start, n, b)) return false;
        n += have;
    }
    if (row_start != len) return false;  // (the block ends with a line end: the caller cuts it so)
    std::uint64_t first_seq = 0;
    if (n != 0) first_seq = seqw[0] == kSlowSeq ? b.slow_seq.front().second : digits8(seqw[0]);
    for (const auto& [row, v] : b.slow_seq)
        if (v != first_seq + row) return false;
    if (!rows_to_columns(b, n, kinds, first_seq)) return false;
    r.rows = n;
    r.first_seq = first_seq;
    r.last_seq = n == 0 ? 0 : first_seq + n - 1u;
    return true;
}
// The layouts parse_block_avx2 takes: seq first (or no seq) then the counts in any order.
bool avx2_layout(const std::vector<signed char>& kinds) {
    const std::size_t from = (kinds.size() == 5) ? 1u : 0u;
    if (from == 1u && kinds[0] != kSeq) return false;
    for (std::size_t j = from; j < kinds.size(); ++j)
        if (kinds[j] == kSeq) return false;
    return true;
}
bool parse_block_avx2(const char* p, const char* end, const std::vector<signed char>& kinds, Buffers& b, BlockResult& r) {
    return kinds.size() == 5 ? parse_block_avx2_rows(p, end, kinds, b, r) : parse_block_avx2_four(p, end, kinds, b, r);
}
#endif  // x86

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
#if defined(DR_REPLAY_FAST_X86)
    const bool simd_parse = isa == stepblock::Isa::kAvx2 && __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2") &&
                            __builtin_cpu_supports("popcnt") &&
                            avx2_layout(kinds);
#endif

    std::vector<BlockResult> results(nblocks);
    // The heading at each block's start, once known (a chain: block k's start and sum give block k + 1's start).
    std::vector<std::uint64_t> start_heading(nblocks + 1, 0);
    const std::size_t max_rows = block / 8u + 2u;  // a row is 8 bytes or more ("0,0,0,0\n")

    // Two stages a block: A = parse + first pass (into a Buffers), B = second pass (needs the block's start
    // heading, so every earlier block's A). Blocks are handed to A in order, to whichever thread is free, and a
    // thread prefers a B that is ready; a Buffers goes back to the pool after B. So a thread that a shared machine
    // slows down takes fewer blocks instead of holding the others up, and at most `pool_max` blocks are between
    // A and B. Under mu: everything below.
    std::mutex mu;
    std::condition_variable cv;
    bool abort = false;
    std::size_t next_a = 0;    // the next block to parse
    std::size_t chain = 0;     // blocks [0, chain) have their A done and their start heading known
    std::size_t next_b = 0;    // blocks [0, next_b) have been given to B (next_b <= chain)
    std::vector<Buffers*> held(nblocks, nullptr);  // the buffers of a block between A and B (set: its A is done)
    std::vector<std::unique_ptr<Buffers>> owned;   // every Buffers made (at most pool_max)
    std::size_t made = 0;                          // Buffers made or being made
    std::vector<Buffers*> free_bufs;
    const std::size_t pool_max = 2u * threads;

    auto stage_a = [&](std::size_t k, Buffers& b, std::vector<char>& tail) {
        BlockResult& r = results[k];
        const std::size_t s = block_start(k), e = block_start(k + 1);
        bool ok = true;
        if (s < e) {
#if defined(DR_REPLAY_FAST_X86)
            if (simd_parse) {
                // the AVX2 parse reads up to 64 bytes past the block: the file's last block is copied with padding
                if (size - e >= 128) {
                    ok = parse_block_avx2(base + s, base + e, kinds, b, r);
                } else {
                    tail.assign(base + s, base + e);
                    tail.resize(tail.size() + 128, '\0');
                    ok = parse_block_avx2(tail.data(), tail.data() + (e - s), kinds, b, r);
                }
            } else {
                ok = parse_block(base + s, base + e, kinds, b, r);
            }
#else
            ok = parse_block(base + s, base + e, kinds, b, r);
#endif
        }
        if (ok) r.h = stepblock::heading_changes(cfg, b.rows(r.rows), b.scratch(), isa);
        return ok;
    };
    auto stage_b = [&](std::size_t k, Buffers& b) {
        results[k].d = stepblock::displacements(cfg, b.rows(results[k].rows), b.scratch(), start_heading[k], isa);
    };
    auto work = [&] {
        std::vector<char> tail;
        std::unique_lock<std::mutex> lock(mu);
        for (;;) {
            if (abort || next_b == nblocks) return;
            if (next_b < chain) {  // a B is ready
                const std::size_t k = next_b++;
                Buffers* b = held[k];
                lock.unlock();
                stage_b(k, *b);
                lock.lock();
                free_bufs.push_back(b);
                cv.notify_all();
                continue;
            }
            if (next_a < nblocks && (!free_bufs.empty() || made < pool_max)) {
                const std::size_t k = next_a++;
                Buffers* b = nullptr;
                if (!free_bufs.empty()) {
                    b = free_bufs.back();
                    free_bufs.pop_back();
                } else {
                    ++made;
                }
                lock.unlock();
                std::unique_ptr<Buffers> fresh;
                if (b == nullptr) {  // (made outside the lock: zeroing a few MB would hold up the other threads)
                    fresh = std::make_unique<Buffers>(max_rows);
                    b = fresh.get();
                }
                const bool ok = stage_a(k, *b, tail);
                lock.lock();
                if (fresh) owned.push_back(std::move(fresh));
                if (!ok) {
                    abort = true;
                    cv.notify_all();
                    return;
                }
                held[k] = b;
                for (; chain < nblocks && held[chain] != nullptr; ++chain)
                    start_heading[chain + 1] = (start_heading[chain] + results[chain].h.sum48) & stepblock::kMask48;
                cv.notify_all();
                continue;
            }
            cv.wait(lock);
        }
    };
    {
        std::vector<std::thread> pool;
        for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
        work();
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
