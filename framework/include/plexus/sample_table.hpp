// plexus/sample_table.hpp — reads a table of recorded samples (joint states, IMU readings): a
// header row naming the columns, then one sample per row, comma-separated numbers.
//
//   stamp,left_s0,left_s1,left_e0          <- with stamps (seconds): sampled by time
//   12.000,0.10,-0.40,0.00
//   12.010,0.11,-0.41,0.00
//
//   left_s0,left_s1,left_e0                <- without: one row per frame, in order
//   0.10,-0.40,0.00
//
//   plexus::SampleTable t = plexus::read_sample_table("q.csv", "joint");
//   std::size_t row = t.nearest(12.004);   // the row whose stamp is nearest
//
// `noun` names what a column is in messages ("joint 'left_s1': 'x' is not a number").
//
// Blank lines and lines starting with '#' are skipped. Every problem — a cell that is not a
// finite number, a row with too few or too many cells, a duplicate or empty column name,
// stamps that do not increase — is a plexus::Error "FILE:LINE: ...".
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace plexus {

struct SampleTable {
  std::vector<std::string> columns;    // the columns after `stamp`
  bool stamped = false;                // the first column is `stamp`
  std::vector<double> stamps;          // per row, when stamped
  std::vector<std::vector<double>> rows;  // per row, one position per joint
  std::vector<std::size_t> lines;      // per row, its line in the file

  // The row whose stamp is nearest `stamp` (the earlier on a tie). Needs a stamped, non-empty
  // table.
  std::size_t nearest(double stamp) const;
};

SampleTable parse_sample_table(const std::string& text, const std::string& file,
                               const std::string& noun);
SampleTable read_sample_table(const std::filesystem::path& file, const std::string& noun);

// The index of column `name` in `table.columns`; throws plexus::Error naming the file and the
// columns it has when there is none.
std::size_t column_index(const SampleTable& table, const std::string& name,
                         const std::string& file);

}  // namespace plexus
