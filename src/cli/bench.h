#pragma once

#include <chrono>
#include <string>

namespace otm {

double seconds_since(std::chrono::steady_clock::time_point t0);
std::string machine_description();
// Times direct, fft and fast bloom at r = 8, 32, 128 on 1080p and 4K; writes a Markdown table.
int bench_bloom(const std::string& out_path, bool quick);

}  // namespace otm
