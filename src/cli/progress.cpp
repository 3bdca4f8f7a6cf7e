#include "cli/progress.h"

#include <cstdio>

namespace otm {

Progress::Progress(bool enabled) : enabled_(enabled)
{
    if (enabled_)
        thread_ = std::thread([this] { run(); });
}

Progress::~Progress()
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable())
        thread_.join();
}

void Progress::step(const std::string& what)
{
    std::lock_guard<std::mutex> lock(mutex_);
    step_ = what;
    started_ = printed_ = std::chrono::steady_clock::now();
    fraction_ = -1.0;
}

void Progress::done()
{
    std::lock_guard<std::mutex> lock(mutex_);
    step_.clear();
}

std::function<void(double)> Progress::fraction()
{
    return [this](double f) { fraction_ = f; };
}

void Progress::run()
{
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
        wake_.wait_for(lock, std::chrono::milliseconds(250));
        if (stop_ || step_.empty())
            continue;
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - printed_).count() < kInterval)
            continue;
        printed_ = now;
        const double elapsed = std::chrono::duration<double>(now - started_).count();
        const double f = fraction_;
        if (f >= 0.0)
            std::fprintf(stderr, "ocio-tonemap: %s: %.0f%% (%.0f s)\n", step_.c_str(), 100.0 * f, elapsed);
        else
            std::fprintf(stderr, "ocio-tonemap: %s (%.0f s)\n", step_.c_str(), elapsed);
    }
}

}  // namespace otm
