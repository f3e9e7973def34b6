// A progress bar on stderr for work longer than a second: silent for the first second, then
// redrawn at most ten times a second, with an estimate of the time left. When stderr is not a
// terminal (a log, CI) it prints a plain line every 10 % instead, with the estimate too.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace irad::cli {

class ProgressBar {
public:
    void update(const char* phase, double fraction) {
        auto now = std::chrono::steady_clock::now();
        double elapsed = std::chrono::duration<double>(now - start_).count();
        if (elapsed < 1.0 || (fraction < 1.0 && std::chrono::duration<double>(now - last_).count() < 0.1)) return;
        last_ = now;
        if (!terminal_) {
            if (phase_ != phase) lastDecile_ = -1;
            phase_ = phase;
            int decile = int(fraction * 10);
            if (decile <= lastDecile_) return;
            lastDecile_ = decile;
            if (fraction > 0 && fraction < 1)
                std::fprintf(stderr, "%s: %d%% (%.1f s, about %.0f s left)\n", phase, decile * 10, elapsed,
                             secondsLeft(elapsed, fraction));
            else
                std::fprintf(stderr, "%s: %d%% (%.1f s)\n", phase, decile * 10, elapsed);
            return;
        }
        int filled = int(fraction * 30 + 0.5);
        std::string bar(size_t(filled), '#');
        bar.resize(30, ' ');
        if (fraction > 0)
            std::fprintf(stderr, "\r%-8s [%s] %3d%%  %.1f s left ", phase, bar.c_str(), int(fraction * 100 + 0.5),
                         secondsLeft(elapsed, fraction));
        else
            std::fprintf(stderr, "\r%-8s [%s] %3d%%  (estimating) ", phase, bar.c_str(), 0);
        drawn_ = true;
    }
    void finish() {
        if (drawn_ && terminal_) std::fprintf(stderr, "\n");
        drawn_ = false;
    }

private:
    // At the rate so far: the work is assumed even over its fraction.
    static double secondsLeft(double elapsed, double fraction) { return elapsed * (1.0 - fraction) / fraction; }

    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
    bool drawn_ = false;
    bool terminal_ = isatty(STDERR_FILENO) != 0;
    int lastDecile_ = -1;
    std::string phase_;
};

}  // namespace irad::cli
