// Progress on stderr for long work: a watchdog thread prints the current step, its elapsed time
// and (where the step reports it) its fraction done, every 2 s once the step has run 2 s. Steps
// that end sooner print nothing. Off with -q, and when stderr is not a terminal unless
// --progress was given.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace otm {

class Progress {
public:
    static constexpr double kInterval = 2.0;  // seconds between reports, and before the first

    explicit Progress(bool enabled);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // Starts a step ("reading shot.exr"); the previous one ends
    void step(const std::string& what);
    // The step is finished (nothing is printed for it any more)
    void done();
    // A callback for the step's fraction done in [0, 1] (bloom's, say); safe from any thread
    std::function<void(double)> fraction();
    bool enabled() const { return enabled_; }

private:
    void run();
    const bool enabled_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::string step_;
    std::chrono::steady_clock::time_point started_, printed_;
    std::atomic<double> fraction_{ -1.0 };
    bool stop_ = false;
    std::thread thread_;
};

}  // namespace otm
