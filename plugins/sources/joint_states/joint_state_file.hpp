// joint_state_file.hpp — reads a joint-state table: a header row naming the columns, then one
// sample per row, comma-separated.
//
//   stamp,left_s0,left_s1,left_e0          <- with stamps (seconds): sampled at each tick
//   12.000,0.10,-0.40,0.00
//   12.010,0.11,-0.41,0.00
//
//   left_s0,left_s1,left_e0                <- without: one row per frame, in order
//   0.10,-0.40,0.00
//
//   plexus::sources::JointStateTable t = plexus::sources::read_joint_state_file("q.csv");
//   std::size_t row = t.nearest(12.004);   // the row whose stamp is nearest
//
// Blank lines and lines starting with '#' are skipped. Every problem — a cell that is not a
// finite number, a row with too few or too many cells, a duplicate or empty column name,
// stamps that do not increase — is a plexus::Error "FILE:LINE: ...".
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace plexus::sources {

struct JointStateTable {
  std::vector<std::string> joints;     // the columns after `stamp`
  bool stamped = false;                // the first column is `stamp`
  std::vector<double> stamps;          // per row, when stamped
  std::vector<std::vector<double>> rows;  // per row, one position per joint
  std::vector<std::size_t> lines;      // per row, its line in the file

  // The row whose stamp is nearest `stamp` (the earlier on a tie). Needs a stamped, non-empty
  // table.
  std::size_t nearest(double stamp) const;
};

JointStateTable parse_joint_state_table(const std::string& text, const std::string& file);
JointStateTable read_joint_state_file(const std::filesystem::path& file);

}  // namespace plexus::sources
