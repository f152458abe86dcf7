// SPDX-License-Identifier: MIT
#include "trace_prefetch.hpp"

#include <utility>

namespace drtool {

TracePrefetcher::TracePrefetcher(TraceReader& reader) : reader_(reader), thread_([this] { run(); }) {}

TracePrefetcher::~TracePrefetcher() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
}

void TracePrefetcher::run() {
    TraceSample s;
    for (;;) {
        Batch b;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!spare_.empty()) {
                b = std::move(spare_.back());
                spare_.pop_back();
            }
        }
        b.rows.clear();
        b.rows.reserve(kBatchRows);
        b.error = nullptr;
        b.last = false;
        try {
            while (b.rows.size() < kBatchRows) {
                if (!reader_.next(s)) {
                    b.last = true;
                    break;
                }
                b.rows.push_back({{s.left_dx, s.left_dy, s.right_dx, s.right_dy}, s.segment_start, s.has_seq, s.line, s.seq});
            }
        } catch (...) {
            b.error = std::current_exception();
            b.last = true;
        }
        const bool last = b.last;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            cv_.wait(lock, [this] { return stop_ || full_.size() < kMaxBatches; });
            if (stop_) return;
            full_.push_back(std::move(b));
        }
        cv_.notify_all();
        if (last) return;
    }
}

bool TracePrefetcher::next(TraceSample& s) {
    while (pos_ == current_.rows.size()) {
        if (done_) return false;
        if (current_.last) {
            done_ = true;
            if (current_.error) std::rethrow_exception(std::exchange(current_.error, nullptr));
            return false;
        }
        {
            std::unique_lock<std::mutex> lock(mutex_);
            if (current_.rows.capacity() != 0) spare_.push_back(std::move(current_));
            cv_.wait(lock, [this] { return !full_.empty(); });
            current_ = std::move(full_.front());
            full_.pop_front();
        }
        cv_.notify_all();
        pos_ = 0;
    }
    const Row& r = current_.rows[pos_++];
    s.left_dx = r.counts[0];
    s.left_dy = r.counts[1];
    s.right_dx = r.counts[2];
    s.right_dy = r.counts[3];
    s.segment_start = r.segment_start;
    s.has_seq = r.has_seq;
    s.seq = r.seq;
    s.line = r.line;
    s.fields.clear();
    return true;
}

}  // namespace drtool
