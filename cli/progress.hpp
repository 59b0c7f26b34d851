#pragma once
// Progress of long work, for a person watching a terminal: one stderr line rewritten with \r
// ("cubemap: face 3/6"). Silent when stderr is not a terminal (a log, a pipe, a test) and when
// the caller says so (--json), so nothing ever lands in parsed output.
#include <unistd.h>

#include <cstdio>
#include <string>
#include <utility>

namespace lumis::cli {

class TerminalProgress {
public:
    // `label` starts every line ("cubemap"); `wanted` false (e.g. under --json) silences it.
    TerminalProgress(std::string label, bool wanted) : label_(std::move(label)), enabled_(wanted && ::isatty(STDERR_FILENO) == 1) {}
    TerminalProgress(const TerminalProgress&) = delete;
    TerminalProgress& operator=(const TerminalProgress&) = delete;
    ~TerminalProgress() { done(); }

    bool enabled() const { return enabled_; }

    // Shows "label: text" in place of the previous line.
    void show(const std::string& text)
    {
        if (!enabled_)
            return;
        std::fprintf(stderr, "\r%s: %s\033[K", label_.c_str(), text.c_str());
        std::fflush(stderr);
        shown_ = true;
    }

    // Shows a fraction in [0, 1] as a whole percentage, only when the percentage changes.
    void fraction(double done_fraction, const std::string& what)
    {
        const int percent = done_fraction >= 1.0 ? 100 : done_fraction <= 0.0 ? 0 : static_cast<int>(done_fraction * 100.0);
        if (percent == last_percent_)
            return;
        last_percent_ = percent;
        show(what + " " + std::to_string(percent) + "%");
    }

    // Clears the line, so what follows starts on a clean one.
    void done()
    {
        if (shown_)
            std::fputs("\r\033[K", stderr);
        shown_ = false;
    }

private:
    std::string label_;
    bool enabled_ = false;
    bool shown_ = false;
    int last_percent_ = -1;
};

} // namespace lumis::cli
