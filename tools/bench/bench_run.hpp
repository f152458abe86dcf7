// SPDX-License-Identifier: MIT
// The host benchmarks' way to time a command: spawned directly (no shell), its wall time, best of several runs.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

extern char** environ;

namespace drbench {

// Runs args with stdout to the file `out` (created or emptied) and stderr to /dev/null; the wall time in seconds, or a
// negative value if it could not run or did not exit 0.
inline double timed_run(const std::vector<std::string>& args, const std::string& out = "/dev/null") {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) return -1.0;
    int status = 0;
    if (waitpid(pid, &status, 0) < 0) return -1.0;
    const auto t1 = std::chrono::steady_clock::now();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1.0;
    return std::chrono::duration<double>(t1 - t0).count();
}

[[noreturn]] inline void fail(const char* bench, const std::string& what) {
    std::fprintf(stderr, "%s: %s\n", bench, what.c_str());
    std::exit(1);
}

// The best times of the commands, their runs interleaved (run 1 of each, then run 2 of each, ...), so that a slower or
// faster spell of a shared machine falls on all of them alike. A command that fails stops the benchmark.
inline std::vector<double> best_of(const char* bench, const std::vector<std::vector<std::string>>& cmds, int repeat) {
    std::vector<double> best(cmds.size(), 1e300);
    for (int i = 0; i < repeat; ++i)
        for (std::size_t c = 0; c < cmds.size(); ++c) {
            const double t = timed_run(cmds[c]);
            if (t < 0) {
                std::string cmd;
                for (const auto& a : cmds[c]) cmd += (cmd.empty() ? "" : " ") + a;
                fail(bench, "command failed: " + cmd);
            }
            best[c] = std::min(best[c], t);
        }
    return best;
}

}  // namespace drbench
