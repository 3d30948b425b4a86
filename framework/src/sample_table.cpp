// Reading tables of recorded samples (plexus/sample_table.hpp).
#include "plexus/sample_table.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "plexus/error.hpp"
#include "plexus/text_file.hpp"

namespace plexus {
namespace {

constexpr std::size_t kMaxFileBytes = std::size_t{256} << 20;
constexpr std::size_t kMaxLineBytes = 65536;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

}  // namespace

std::size_t SampleTable::nearest(double stamp) const {
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), stamp);
  if (it == stamps.begin()) return 0;
  if (it == stamps.end()) return stamps.size() - 1;
  const std::size_t after = std::size_t(it - stamps.begin());
  return (stamp - stamps[after - 1] <= stamps[after] - stamp) ? after - 1 : after;
}

SampleTable parse_sample_table(const std::string& text, const std::string& file,
                               const std::string& noun) {
  SampleTable t;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  bool header_read = false;
  auto fail = [&](const std::string& why) {
    throw Error(file + ":" + std::to_string(line_no) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.size() > kMaxLineBytes)
      fail("a line of " + std::to_string(line.size()) + " bytes, longer than the " +
           std::to_string(kMaxLineBytes) + " a sample row may have");
    const std::string content = trim(line);
    if (content.empty() || content[0] == '#') continue;
    std::vector<std::string> cells = cells_of(content);
    if (!header_read) {
      header_read = true;
      t.stamped = !cells.empty() && cells[0] == "stamp";
      std::set<std::string> seen;
      for (std::size_t i = t.stamped ? 1 : 0; i < cells.size(); ++i) {
        if (cells[i].empty()) fail("column " + std::to_string(i + 1) + " of the header has no name");
        if (!seen.insert(cells[i]).second) fail(noun + " '" + cells[i] + "' is named twice in the header");
        t.columns.push_back(cells[i]);
      }
      if (t.columns.empty())
        fail("the header names no " + noun + " (expected 'stamp,<" + noun + ">,...' or '<" +
             noun + ">,...')");
      continue;
    }
    const std::size_t expected = t.columns.size() + (t.stamped ? 1 : 0);
    if (cells.size() != expected)
      fail("a row of " + std::to_string(cells.size()) + " cells, but the header has " +
           std::to_string(expected) + " columns" +
           (cells.size() < expected ? " (" + noun + " '" + t.columns[cells.size() - (t.stamped ? 1 : 0)] +
                                          "' and after are missing)"
                                    : ""));
    std::vector<double> values(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const char* begin = cells[i].c_str();
      char* end = nullptr;
      errno = 0;
      values[i] = std::strtod(begin, &end);
      const std::string column = (t.stamped && i == 0) ? "stamp" : noun + " '" +
                                 t.columns[i - (t.stamped ? 1 : 0)] + "'";
      if (cells[i].empty() || end != begin + cells[i].size())
        fail(column + ": '" + cells[i] + "' is not a number");
      if (!std::isfinite(values[i]) || errno == ERANGE)
        fail(column + ": " + cells[i] + " is not a finite number");
    }
    if (t.stamped) {
      if (!t.stamps.empty() && values[0] <= t.stamps.back())
        fail("stamp " + cells[0] + " does not increase (the previous row's is " +
             std::to_string(t.stamps.back()) + ")");
      t.stamps.push_back(values[0]);
      values.erase(values.begin());
    }
    t.rows.push_back(std::move(values));
    t.lines.push_back(line_no);
  }
  if (!header_read)
    throw Error(file + ": no header row (expected 'stamp,<" + noun + ">,...' or '<" + noun +
                ">,...')");
  if (t.rows.empty()) throw Error(file + ": the header is followed by no sample");
  return t;
}

SampleTable read_sample_table(const std::filesystem::path& file, const std::string& noun) {
  return parse_sample_table(read_input_file(file, kMaxFileBytes), file.string(), noun);
}

std::size_t column_index(const SampleTable& table, const std::string& name,
                         const std::string& file) {
  for (std::size_t i = 0; i < table.columns.size(); ++i)
    if (table.columns[i] == name) return i;
  std::string have;
  for (const auto& c : table.columns) have += (have.empty() ? "" : ", ") + c;
  throw Error(file + ": no column '" + name + "' in the header (it has " + have + ")");
}

}  // namespace plexus
