// `plexus compare`: a pipeline whose branches end in evaluator stages (segmentation_eval, or
// self_identification_eval), run once on one thread, then one table — quality from each
// evaluator's published results, cost from the per-frame timings of the stages that belong to
// that branch alone — and a report folder.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "args.hpp"
#include "commands.hpp"

namespace plexus::cli {

namespace fs = std::filesystem;

namespace {

// A score column: a summary the evaluator publishes at the end, or the sum of a series.
struct Score {
  const char* name;    // its name in the evaluator's results
  const char* header;  // the table's column
  const char* json;    // its key in report.json
  int decimals;
  bool series_sum = false;
};

// What compare knows of each evaluator stage type: the input whose producer names the branch,
// and the scores it reads. The first score is the chart's y axis (0..1).
struct EvaluatorKind {
  const char* type;
  const char* branch_input;
  const char* branch_header;  // the column naming the branch stage's type
  const char* title;          // report.md's heading
  std::vector<Score> scores;
};

const std::vector<EvaluatorKind> kEvaluators = {
    {"segmentation_eval", "clusters", "segmenter", "Segmenter comparison",
     {{"mean_f1", "mean F1", "mean_f1", 3},
      {"pooled_f1", "pooled F1", "pooled_f1", 3},
      {"pooled_precision", "precision", "precision", 3},
      {"pooled_recall", "recall", "recall", 3},
      {"over", "over", "over", 0, true},
      {"under", "under", "under", 0, true}}},
    // seed 001, Table 1: detection accuracy first.
    {"self_identification_eval", "categories", "method", "Self-identification comparison",
     {{"detection_accuracy", "detection", "detection_accuracy", 3},
      {"robot_accuracy", "robot acc.", "robot_accuracy", 3},
      {"obstacle_recall", "obstacle recall", "obstacle_recall", 3},
      {"distance_error_median", "dist. err. m", "distance_error_median", 3}}},
};

const char* kCompareHelp =
    "usage: plexus compare PIPELINE --out DIR [--set STAGE.PARAM=VALUE]... [--frames N]\n"
    "\n"
    "Runs PIPELINE on one thread. Each evaluator stage closes a branch: the stages upstream\n"
    "of it that feed no other evaluator (sources excluded). Prints one row per branch — its\n"
    "scores and the median and p95 ms per frame of the branch — and writes DIR/report.md,\n"
    "report.csv, report.json and chart.png (the first score against time per frame).\n"
    "Evaluators: segmentation_eval (segmenters: mean F1 per frame, pooled F1, precision,\n"
    "recall, over- and under-segmented counts) or self_identification_eval (seed 001's\n"
    "Table 1: detection accuracy, robot accuracy, obstacle recall, median clearance error).\n"
    "Ctrl-C stops after the current frame and reports the frames done (exit code 130).\n";

struct BranchRow {
  std::string branch;     // the stage whose output the evaluator scores
  std::string segmenter;  // its type
  std::string evaluator;  // the evaluator stage's id
  std::vector<std::string> stages;
  std::vector<double> scores;  // per EvaluatorKind::scores; NaN when not published
  double median_ms = 0, p95_ms = 0;
  std::int64_t frames = 0;
};

std::set<std::size_t> ancestors(const ValidatedPipeline& p, std::size_t stage) {
  std::set<std::size_t> out;
  std::vector<std::size_t> todo{stage};
  while (!todo.empty()) {
    const std::size_t s = todo.back();
    todo.pop_back();
    for (const auto& c : p.stages[s].inputs)
      if (c && out.insert(c->stage).second) todo.push_back(c->stage);
  }
  return out;
}

// A summary the evaluator must publish (its first score: without it the branch has no row).
double summary(const Results& r, const std::string& evaluator, const std::string& name) {
  auto it = r.summaries().find(name);
  if (it == r.summaries().end() || !std::holds_alternative<double>(it->second))
    throw Error("stage '" + evaluator + "' published no number '" + name +
                "' (did it see at least one frame after its warm-up?)");
  return std::get<double>(it->second);
}

double score_of(const Results& r, const std::string& evaluator, const Score& score,
                bool required) {
  if (score.series_sum) {
    auto it = r.series().find(score.name);
    return it == r.series().end() ? 0.0 : it->second.sum();
  }
  if (required) return summary(r, evaluator, score.name);
  auto it = r.summaries().find(score.name);
  if (it == r.summaries().end() || !std::holds_alternative<double>(it->second))
    return std::nan("");  // e.g. no obstacle point in any frame: no recall to speak of
  return std::get<double>(it->second);
}

// The evaluator kind the pipeline's evaluators are of; an error when it has none or mixes two.
const EvaluatorKind& evaluator_kind(const ValidatedPipeline& p) {
  const EvaluatorKind* found = nullptr;
  std::string first_stage;
  for (const auto& s : p.stages)
    for (const auto& kind : kEvaluators) {
      if (s.type->contract.name != kind.type) continue;
      if (found && found != &kind)
        throw Error("the pipeline mixes evaluators: stage '" + first_stage + "' is a " +
                    found->type + " and stage '" + s.id + "' a " + kind.type +
                    "; `plexus compare` puts the branches of one kind in one table");
      found = &kind;
      if (first_stage.empty()) first_stage = s.id;
    }
  if (!found) {
    std::string types;
    for (const auto& kind : kEvaluators) types += (types.empty() ? "" : " or ") + std::string(kind.type);
    throw Error("the pipeline has no " + types +
                " stage: `plexus compare` compares the branches that end in one");
  }
  return *found;
}

std::vector<BranchRow> branches(const ValidatedPipeline& p, const RunReport& report,
                                const EvaluatorKind& kind) {
  std::vector<std::size_t> evaluators;
  for (std::size_t i = 0; i < p.stages.size(); ++i)
    if (p.stages[i].type->contract.name == kind.type) evaluators.push_back(i);
  std::vector<std::set<std::size_t>> up;
  for (auto e : evaluators) up.push_back(ancestors(p, e));

  std::vector<BranchRow> rows;
  for (std::size_t k = 0; k < evaluators.size(); ++k) {
    const ValidatedStage& eval = p.stages[evaluators[k]];
    BranchRow row;
    row.evaluator = eval.id;
    const auto& ports = eval.type->contract.inputs;
    for (std::size_t i = 0; i < ports.size(); ++i)
      if (ports[i].name == kind.branch_input && eval.inputs[i]) {
        const ValidatedStage& seg = p.stages[eval.inputs[i]->stage];
        row.branch = seg.id;
        row.segmenter = seg.type->contract.name;
      }
    std::vector<std::size_t> own;
    for (auto s : up[k]) {
      if (p.stages[s].type->contract.kind == StageKind::source) continue;
      bool shared = false;
      for (std::size_t j = 0; j < evaluators.size(); ++j)
        shared = shared || (j != k && up[j].count(s));
      if (!shared) own.push_back(s);
    }
    std::sort(own.begin(), own.end());
    // A branch's time per frame is the sum of its stages' times on that frame. Each stage
    // runs once per frame, and every Series samples the same slots for the same count, so
    // even sampled series stay aligned frame by frame.
    std::vector<double> per_frame;
    for (auto s : own) {
      row.stages.push_back(p.stages[s].id);
      const auto& ms = report.stages[s].ms.values();
      per_frame.resize(std::max(per_frame.size(), ms.size()), 0.0);
      for (std::size_t f = 0; f < ms.size(); ++f) per_frame[f] += ms[f];
    }
    row.median_ms = percentile(per_frame, 50);
    row.p95_ms = percentile(per_frame, 95);
    row.frames = report.frames;
    const Results& r = report.stages[evaluators[k]].results;
    for (std::size_t c = 0; c < kind.scores.size(); ++c)
      row.scores.push_back(score_of(r, eval.id, kind.scores[c], c == 0));
    rows.push_back(row);
  }
  return rows;
}

std::string fixed(double v, int decimals) {
  if (std::isnan(v)) return "n/a";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(decimals);
  o << v;
  return o.str();
}

std::vector<std::vector<std::string>> table(const std::vector<BranchRow>& rows,
                                            const EvaluatorKind& kind) {
  std::vector<std::string> header = {"branch", kind.branch_header};
  for (const auto& score : kind.scores) header.push_back(score.header);
  header.push_back("median ms");
  header.push_back("p95 ms");
  std::vector<std::vector<std::string>> t = {header};
  for (const auto& r : rows) {
    std::vector<std::string> line = {r.branch, r.segmenter};
    for (std::size_t c = 0; c < kind.scores.size(); ++c)
      line.push_back(fixed(r.scores[c], kind.scores[c].decimals));
    line.push_back(fixed(r.median_ms, 2));
    line.push_back(fixed(r.p95_ms, 2));
    t.push_back(line);
  }
  return t;
}

std::string text_table(const std::vector<std::vector<std::string>>& t) {
  std::vector<std::size_t> width(t[0].size(), 0);
  for (const auto& row : t)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  std::ostringstream o;
  for (const auto& row : t) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string pad(width[c] - row[c].size(), ' ');
      o << (c ? "  " : "") << (c < 2 ? row[c] + pad : pad + row[c]);
    }
    o << "\n";
  }
  return o.str();
}

std::string markdown_table(const std::vector<std::vector<std::string>>& t) {
  std::ostringstream o;
  for (std::size_t r = 0; r < t.size(); ++r) {
    o << "|";
    for (const auto& cell : t[r]) o << " " << cell << " |";
    o << "\n";
    if (r == 0) {
      o << "|";
      for (std::size_t c = 0; c < t[0].size(); ++c) o << (c < 2 ? " --- |" : " ---: |");
      o << "\n";
    }
  }
  return o.str();
}

// The first score (y, 0..1) against median ms per frame (x, from 0): one labelled point per
// branch.
void write_chart(const fs::path& file, const std::vector<BranchRow>& rows,
                 const EvaluatorKind& kind) {
  const int w = 900, h = 560, left = 80, right = 40, top = 50, bottom = 70;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  double max_ms = 1;
  for (const auto& r : rows) max_ms = std::max(max_ms, r.median_ms);
  max_ms = std::ceil(max_ms * 1.15 / 5.0) * 5.0;
  auto px = [&](double ms) { return left + int((w - left - right) * ms / max_ms); };
  auto py = [&](double f1) { return h - bottom - int((h - top - bottom) * f1); };
  const cv::Scalar grid(225, 225, 225), ink(40, 40, 40);
  for (int i = 0; i <= 10; ++i) {
    const double f1 = i / 10.0;
    cv::line(img, {left, py(f1)}, {w - right, py(f1)}, grid, 1);
    cv::putText(img, fixed(f1, 1), {left - 40, py(f1) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1,
                cv::LINE_AA);
  }
  for (int i = 0; i <= 5; ++i) {
    const double ms = max_ms * i / 5.0;
    cv::line(img, {px(ms), top}, {px(ms), h - bottom}, grid, 1);
    cv::putText(img, fixed(ms, 0), {px(ms) - 10, h - bottom + 22}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                ink, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {left, top}, {w - right, h - bottom}, ink, 1);
  cv::putText(img, "median ms per frame (one thread)", {w / 2 - 150, h - 20},
              cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1, cv::LINE_AA);
  cv::putText(img, kind.scores[0].header, {10, top - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1,
              cv::LINE_AA);
  const cv::Scalar colours[] = {{200, 80, 30}, {40, 150, 40}, {30, 60, 200}, {160, 40, 160},
                                {20, 140, 200}, {120, 120, 0}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const cv::Point p(px(rows[i].median_ms), py(std::clamp(rows[i].scores[0], 0.0, 1.0)));
    const cv::Scalar c = colours[i % 6];
    cv::circle(img, p, 7, c, cv::FILLED, cv::LINE_AA);
    cv::putText(img, rows[i].branch, p + cv::Point(10, -8), cv::FONT_HERSHEY_SIMPLEX, 0.5, c, 1,
                cv::LINE_AA);
  }
  if (!cv::imwrite(file.string(), img)) throw Error("cannot write " + file.string());
}

}  // namespace

int compare_command(const GlobalOptions& global, const std::vector<std::string>& raw) {
  Args args(raw, kCompareHelp);
  if (args.wants_help()) {
    std::cout << kCompareHelp;
    return 0;
  }
  const auto sets = args.values("--set");
  const auto frames = args.value("--frames");
  const auto out_dir = args.value("--out");
  const bool quiet = args.flag("--quiet");
  const std::string file = args.positionals(1, "PIPELINE")[0];
  if (!out_dir) throw UsageError("--out DIR is required: the report goes there");
  const std::int64_t max_frames = frames ? parse_count(*frames, "--frames", 1) : -1;

  const PluginRegistry registry = load_registry(global);
  auto pipeline = load_pipeline(registry, file, sets, out_dir);
  if (!pipeline) return 1;
  pipeline->threads = 1;  // per-branch times are only comparable on one thread
  const EvaluatorKind& kind = evaluator_kind(*pipeline);  // before a long run, not after
  const auto report = execute_pipeline(registry, *pipeline, max_frames, quiet);
  if (!report) return 1;
  if (!report->failure.empty()) return 1;

  const auto rows = branches(*pipeline, *report, kind);
  const auto t = table(rows, kind);
  std::cout << text_table(t);

  const fs::path dir = pipeline->output_dir;
  nlohmann::json j;
  j["pipeline"] = pipeline->config.file.string();
  j["frames"] = report->frames;
  j["interrupted"] = report->interrupted;
  j["branches"] = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json b = {{"branch", r.branch}, {kind.branch_header, r.segmenter},
                        {"evaluator", r.evaluator}, {"stages", r.stages}};
    for (std::size_t c = 0; c < kind.scores.size(); ++c)
      b[kind.scores[c].json] = std::isnan(r.scores[c]) ? nlohmann::json() : nlohmann::json(r.scores[c]);
    b["median_ms"] = r.median_ms;
    b["p95_ms"] = r.p95_ms;
    j["branches"].push_back(b);
  }
  write_file(dir / "report.json", j.dump(2) + "\n");
  std::string csv;
  for (const auto& row : t) {
    for (std::size_t c = 0; c < row.size(); ++c) csv += (c ? "," : "") + row[c];
    csv += "\n";
  }
  write_file(dir / "report.csv", csv);
  std::ostringstream md;
  md << "# " << kind.title << ": " << pipeline_name(pipeline->config) << "\n\n"
     << report->frames << " frames of `" << pipeline->config.file.string() << "`"
     << (report->interrupted ? " (stopped by Ctrl-C before the sources ended)" : "")
     << ", one thread. Quality from each branch's " << kind.type
     << " stage; time per frame of the stages that belong to that branch alone.\n\n"
     << markdown_table(t) << "\n![" << kind.scores[0].header
     << " against time per frame](chart.png)\n\nBranch stages:\n\n";
  for (const auto& r : rows) {
    md << "- " << r.branch << ":";
    for (const auto& s : r.stages) md << " `" << s << "`";
    md << "\n";
  }
  write_file(dir / "report.md", md.str());
  write_chart(dir / "chart.png", rows, kind);
  if (!quiet) std::cout << "\nreport: " << (dir / "report.md").string() << "\n";
  return report->interrupted ? kExitInterrupted : 0;
}

}  // namespace plexus::cli
