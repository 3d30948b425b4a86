// plexus/run_report.hpp — a finished run as a table for people and as JSON for programs.
//
//   plexus::print_run_summary(std::cout, report);          // per-stage table + results
//   std::ofstream("stats.json") << plexus::stats_json(report);
//
// The JSON has the shape `plexus run --stats` promises:
//   {"frames": N, "frame_ms": {"median": …, "p95": …, "max": …}, "processing_ms": {…},
//    "stages": {"ID": {"type": …, "calls": …, "ms": {"median": …, "p95": …, "max": …},
//                      "results": {…}}}}
// where processing_ms is the frame time without the sources (reading, decoding, rendering),
// and results hold each stage's counters (numbers), per-frame series
// ({"n", "sum", "mean", "median", "min", "max", "last"}) and summaries (number or string).
#pragma once

#include <ostream>
#include <string>

#include "plexus/executor.hpp"

namespace plexus {

std::string stats_json(const RunReport& report);
void print_run_summary(std::ostream& out, const RunReport& report);

}  // namespace plexus
