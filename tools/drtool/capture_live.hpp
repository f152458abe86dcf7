// SPDX-License-Identifier: MIT
// capture_live.hpp: drtool capture's live view. The lines received are replayed as they come, with the project's own
// trace reader (TraceReader: metadata, header, crc8, seq) and core (Replayer), one reader per segment: each metadata
// block the board prints (at boot and after a reset) starts a segment, read by a TraceReader of its own in a thread,
// from a pipe this feeds. The capture's file never waits for the view: a line the view cannot take at once waits in
// memory (up to kMaxBacklogBytes; beyond that the view drops lines and says so).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "replay.hpp"

namespace drtool {

struct LiveOptions {
    std::string file_name;                         // the capture's file, as the messages name it
    std::optional<std::uint16_t> baseline_counts;  // --baseline-counts: start at once, before any metadata block
    std::optional<double> cpi;                     // --cpi (overrides the metadata)
    std::optional<ReplayCalibration> calib;        // --calib
    std::string calib_name;                        // its file
    std::string calib_crc8;                        // its name on the board (board_cal.hpp)
};

// What the view shows: the current segment's pose and the counts over the whole capture.
struct LiveStatus {
    bool have_pose = false;
    double x = 0.0, y = 0.0, theta_deg = 0.0;  // the pose (inches when unit_in, else counts)
    bool unit_in = false;
    bool has_seq = false;
    std::uint64_t seq = 0;
    std::uint64_t samples = 0;  // replayed, all segments
    std::uint64_t dropped = 0;  // samples missing in seq gaps (lines the board's log dropped, or lost on the line)
    std::uint64_t seq_breaks = 0;
    std::uint64_t crc_errors = 0;                          // rows whose crc8 failed
    std::uint64_t bad_lines = 0;                           // every line the readers skipped (crc errors included)
    std::uint64_t slip_samples = 0, degraded_samples = 0;  // flagged by the slip detector / tracked from one mouse
    std::uint16_t board_flags = 0;  // the last row's `flags` (FW_FLAG_*), if the log has the column
    bool has_board_flags = false;
    std::uint64_t board_checked = 0, board_differ = 0;  // the board's pose against the replayed one, bit for bit
    unsigned segments = 0;                 // segments started (metadata blocks, or --baseline-counts' first)
    std::string calibration;               // the calibration in use
    std::string state;                     // "waiting for ...", an error, or empty while replaying
    std::uint64_t view_dropped_lines = 0;  // lines the view fell too far behind to replay
};

class LiveView {
  public:
    static constexpr std::size_t kMaxBacklogBytes = std::size_t{8} << 20;
    // Trajectory points kept for the plot: one every kPlotEvery samples.
    static constexpr unsigned kPlotEvery = 5;

    explicit LiveView(LiveOptions o);
    ~LiveView();
    LiveView(const LiveView&) = delete;
    LiveView& operator=(const LiveView&) = delete;

    // One line as received, without its '\n' (line_no: its number in the capture's file, from 1).
    void line(const std::string& text, unsigned long line_no);
    // Moves waiting lines to the segment's reader, as far as it takes them without waiting. Call often.
    void pump();
    // The end of the capture: the last segment's reader gets the rest (the cut last line, if any, as the file has it)
    // and its end; waits for it.
    void finish(const std::string& cut_last_line);

    LiveStatus status() const;
    // The trajectory so far, one polyline per segment (display units: inches when known): for --plot.
    std::vector<std::vector<std::pair<double, double>>> trajectory() const;
    // Lines before the first metadata block (a capture started while the board was running), and the warnings the
    // readers had (their skip notes and seq notes, the first few of each segment), taken once each.
    unsigned long lines_before_first_block() const;
    std::vector<std::string> take_notes();

  private:
    struct Segment;
    void start_segment(unsigned long lines_before, bool assumed_header);
    void end_segment();
    void run_segment(Segment& seg);  // the reader thread
    // The replay's settings for a segment from its metadata and the options, and the calibration's name; InputError
    // when it has no baseline.
    ReplaySettings segment_settings(const TraceReader& reader, bool assumed_header, unsigned segment,
                                    unsigned long lines_before, std::string& calibration) const;

    LiveOptions o_;
    std::unique_ptr<Segment> seg_;
    unsigned long first_block_line_ = 0;  // 0: none yet
    unsigned long lines_seen_ = 0;
    mutable std::mutex mu_;
    LiveStatus totals_;  // of the segments that ended, and the live fields of the current one (under mu_)
    std::vector<std::vector<std::pair<double, double>>> traj_;
    std::vector<std::string> notes_;
};

}  // namespace drtool
