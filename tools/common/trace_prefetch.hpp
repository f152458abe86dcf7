// SPDX-License-Identifier: MIT
// Reads a trace's rows in a second thread, ahead of the one that steps the core, so that reading and
// parsing overlap the core's work. Constant memory: a bounded queue of batches of rows. Only the counts,
// line numbers, segment starts and seq values are passed on, not the fields (for callers that need no other column).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "trace.hpp"

namespace drtool {

class TracePrefetcher {
  public:
    static constexpr std::size_t kBatchRows = 4096;  // 128 KiB of rows per batch
    static constexpr std::size_t kMaxBatches = 8;    // read ahead at most this many batches

    // Starts reading `reader` in a thread. The caller must not use `reader` until this is destroyed.
    explicit TracePrefetcher(TraceReader& reader);
    ~TracePrefetcher();  // stops the thread (if it is still reading) and joins it
    TracePrefetcher(const TracePrefetcher&) = delete;
    TracePrefetcher& operator=(const TracePrefetcher&) = delete;

    // The rows TraceReader::next gives, in order, with s.fields empty; false at the end. The reader's
    // InputError comes out here after every row before the bad one, once.
    bool next(TraceSample& s);

  private:
    struct Row {
        std::int16_t counts[4];
        bool segment_start;
        bool has_seq;
        unsigned long line;
        std::uint64_t seq;
    };
    struct Batch {
        std::vector<Row> rows;
        std::exception_ptr error;
        bool last = false;  // no batch after this one
    };
    void run();

    TraceReader& reader_;
    std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<Batch> full_;    // read, not yet taken
    std::vector<Batch> spare_;  // taken and done with: their vectors are reused
    bool stop_ = false;
    Batch current_;
    std::size_t pos_ = 0;
    bool done_ = false;
    std::thread thread_;  // last: it starts after the members it uses
};

}  // namespace drtool
