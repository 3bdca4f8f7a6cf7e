#pragma once

#include "util/clock.h"

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace otm {

std::string machine_description();
// The median of a sample of timings (0 for none), and the seconds one call of f takes
double bench_median(std::vector<double> v);
double bench_seconds(const std::function<void()>& f);
// Times direct, fft and fast bloom at r = 8, 32, 128 on 1080p and 4K; writes a Markdown table.
int bench_bloom(const std::string& out_path, bool quick);
// Every look through every engine / LUT method against a double reference; statistics
// subsampling; the memcpy floor. Markdown to out_md, one CSV row per (look, path) to out_csv.
int bench_engines(const std::string& out_md, const std::string& out_csv, bool quick);
// Peers on the same files: pfstmo_reinhard02, oiiotool --ociolook, our CLI, and the I/O floor.
int bench_peers(const std::string& cli, const std::string& shared_hdr, const std::string& work,
                const std::string& out_md, bool quick);

// Local adaptation on a 4K frame: extra time over the global operator, ours and pfstmo_reinhard02
// side by side, and the Gaussians against a direct convolution (docs/local.md).
int bench_local(const std::string& out_md, const std::string& work, bool quick);

// Every global operator's statistics + curve + apply on a 4K frame in process, against reinhard
// and memcpy, side by side in one run (docs/curves-bench.md).
int bench_curves(const std::string& out_md, bool quick);
// A per-image curve's grade file, its size against its error (docs/curve-grades.md)
int bench_curve_grades(const std::string& shared, const std::string& out_md);

}  // namespace otm
