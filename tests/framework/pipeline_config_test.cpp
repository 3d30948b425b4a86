// Tests of reading pipeline files: located YAML errors, duplicate keys, extends, --set.
#include "plexus/pipeline_config.hpp"

#include <sys/stat.h>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace plexus {
namespace {

using test::TempDir;

PipelineConfig parse(const std::string& yaml, Diagnostics& d) {
  return parse_pipeline_config(yaml, "p.yaml", "/base", d);
}

TEST(PipelineConfig, ReadsStagesInOrderWithLocations) {
  Diagnostics d;
  auto c = parse(
      "pipeline: demo\n"
      "threads: 3\n"
      "frames: 40\n"
      "on_error: skip_frame\n"
      "stages:\n"
      "  src:\n"
      "    use: counter_source\n"
      "    params: { count: 4 }\n"
      "  acc:\n"
      "    use: accumulate\n"
      "    inputs: { value: src.value }\n",
      d);
  ASSERT_TRUE(d.ok()) << d.text();
  EXPECT_EQ(c.name, "demo");
  EXPECT_EQ(c.threads, 3);
  EXPECT_EQ(c.frames, 40);
  EXPECT_EQ(c.on_error, OnError::skip_frame);
  ASSERT_EQ(c.stages.size(), 2u);
  EXPECT_EQ(c.stages[0].id, "src");
  EXPECT_EQ(c.stages[0].use_where.line, 7);
  EXPECT_EQ(c.stages[0].use_where.column, 10);
  const ParamSetting& count = c.stages[0].params.at("count");
  EXPECT_EQ(count.value.scalar, "4");
  EXPECT_EQ(count.key_where.line, 8);
  EXPECT_EQ(count.key_where.column, 15);
  EXPECT_EQ(count.value.where.column, 22);
  EXPECT_EQ(c.stages[1].inputs.at("value").stage, "src");
  EXPECT_EQ(c.stages[1].inputs.at("value").port, "value");
}

TEST(PipelineConfig, YamlSyntaxErrorIsLocatedOneBased) {
  Diagnostics d;
  parse("pipeline: x\nstages:\n  a: [1, 2\n", d);
  ASSERT_EQ(d.items().size(), 1u) << d.text();
  EXPECT_EQ(d.items()[0].where.file, "p.yaml");
  EXPECT_EQ(d.items()[0].where.line, 4);  // yaml-cpp notices at the end of the text
  EXPECT_NE(d.items()[0].message.find("invalid YAML"), std::string::npos);
}

TEST(PipelineConfig, DuplicateKeyIsAnErrorAtTheSecondOne) {
  Diagnostics d;
  parse(
      "pipeline: x\n"
      "stages:\n"
      "  a:\n"
      "    use: counter_source\n"
      "    params:\n"
      "      count: 1\n"
      "      count: 2\n",
      d);
  ASSERT_EQ(d.items().size(), 1u) << d.text();
  EXPECT_EQ(d.items()[0].where.line, 7);
  EXPECT_EQ(d.items()[0].where.column, 7);
  EXPECT_NE(d.items()[0].message.find("duplicate key 'count' (first written at p.yaml:6:7)"),
            std::string::npos)
      << d.text();
}

TEST(PipelineConfig, UnknownKeysAreErrorsWithSuggestions) {
  Diagnostics d;
  parse(
      "pipeline: x\n"
      "stagse: {}\n"
      "stages:\n"
      "  a:\n"
      "    use: counter_source\n"
      "    parms: { count: 1 }\n",
      d);
  ASSERT_EQ(d.items().size(), 2u) << d.text();
  EXPECT_EQ(d.items()[0].str(),
            "p.yaml:2:1: error: unknown key 'stagse' (did you mean 'stages'?); a pipeline file "
            "has pipeline, doc, extends, threads, frames, on_error, clock, stages");
  EXPECT_EQ(d.items()[1].where.line, 6);
  EXPECT_EQ(d.items()[1].where.column, 5);
  EXPECT_NE(d.items()[1].message.find("did you mean 'params'?"), std::string::npos);
}

TEST(PipelineConfig, BadShapesAreErrors) {
  Diagnostics d;
  parse(
      "pipeline: x\n"
      "threads: many\n"
      "on_error: continue\n"
      "stages:\n"
      "  a:\n"
      "    use: [x]\n"
      "    enabled: maybe\n"
      "    inputs: { value: nodot }\n"
      "  b:\n"
      "    params: { n: 1 }\n",
      d);
  const std::string t = d.text();
  EXPECT_NE(t.find("p.yaml:2:10: error: 'threads' must be an integer"), std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:3:11: error: 'on_error' must be 'stop' or 'skip_frame'"),
            std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:6:10: error: stage 'a': 'use' must be a string"), std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:7:14: error: stage 'a': 'enabled' must be true or false"),
            std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:8:22: error: stage 'a': input 'value' must name an output as STAGE.PORT"),
            std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:9:3: error: stage 'b' has no 'use:'"), std::string::npos) << t;
}

// Shapes found by fuzzing mutated pipeline files: each crashed or hung before, each is now a
// located error.
TEST(PipelineConfigHostile, AnAliasInsideTheValueItNamesIsAnError) {
  Diagnostics d;
  parse("pipeline: x\nstages: &s\n  a:\n    use: counter_source\n    params: *s\n", d);
  ASSERT_EQ(d.items().size(), 1u) << d.text();
  EXPECT_EQ(d.items()[0].str(),
            "p.yaml:2:9: error: invalid YAML: an alias refers to a value that contains it, "
            "which would never end");
}

TEST(PipelineConfigHostile, AnAliasBombStopsAtTheValueBudget) {
  std::string yaml = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i)
    yaml += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" +
            [&] {
              std::string items;
              for (int k = 0; k < 10; ++k)
                items += (k ? ", *a" : "*a") + std::to_string(i - 1);
              return items;
            }() +
            "]\n";
  yaml += "pipeline: x\nstages: {}\n";
  Diagnostics d;
  parse(yaml, d);
  ASSERT_EQ(d.items().size(), 1u) << d.text();
  EXPECT_NE(d.items()[0].message.find("invalid YAML: more than 200000 values (aliases "
                                      "expanded): is an alias repeating itself"),
            std::string::npos) << d.text();
}

TEST(PipelineConfigHostile, DeepNestingIsAnErrorNotACrash) {
  for (int depth : {100, 5000}) {
    Diagnostics d;
    parse("pipeline: x\nstages: {}\ndoc: " + std::string(std::size_t(depth), '[') +
              std::string(std::size_t(depth), ']') + "\n",
          d);
    ASSERT_EQ(d.items().size(), 1u) << depth << ": " << d.text();
    EXPECT_NE(d.items()[0].message.find("invalid YAML: nested more than 64 levels deep"),
              std::string::npos) << d.text();
    EXPECT_EQ(d.items()[0].where.line, 3) << d.text();
  }
}

TEST(PipelineConfigHostile, KeysMustBeNames) {
  Diagnostics d;
  parse("pipeline: x\n[a, b]: 1\nstages:\n  s:\n    use: counter_source\n"
        "    params: { {n: 1}: 2 }\n    inputs: { [v]: src.value }\n",
        d);
  const std::string t = d.text();
  EXPECT_NE(t.find("p.yaml:2:1: error: a key must be a name, not a list"), std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:6:15: error: a key must be a name, not a mapping"),
            std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:7:15: error: a key must be a name, not a list"), std::string::npos) << t;
}

TEST(PipelineConfigHostile, AnExtendsThatIsNotARegularFileIsRefusedWithoutReadingIt) {
  TempDir dir;
  const auto fifo = dir.path() / "base.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string base : {std::string("/dev/zero"), fifo.string()}) {
    const auto p = dir.write("p.yaml", "extends: '" + base + "'\nstages: {}\n");
    Diagnostics d;
    load_pipeline_config(p, d);  // would block on the FIFO, or read /dev/zero forever
    ASSERT_EQ(d.items().size(), 1u) << d.text();
    EXPECT_NE(d.text().find("p.yaml:1:10: error: cannot read pipeline file: '" + base + "' is a " +
                            (base == "/dev/zero" ? "character device" : "FIFO") +
                            ", not a regular file"),
              std::string::npos) << d.text();
  }
}

TEST(PipelineConfigExtends, MergesParamsByKeyAndInputsByPort) {
  TempDir dir;
  dir.write("base/base.yaml",
            "pipeline: base\n"
            "threads: 2\n"
            "stages:\n"
            "  src: { use: counter_source, params: { count: 5, start: 1 } }\n"
            "  acc:\n"
            "    use: add\n"
            "    inputs: { a: src.value, b: src.value }\n"
            "  sink: { use: text_sink, inputs: { value: acc.sum } }\n");
  const auto derived = dir.write("derived.yaml",
                                 "extends: base/base.yaml\n"
                                 "pipeline: derived\n"
                                 "stages:\n"
                                 "  src: { params: { count: 9 } }\n"
                                 "  acc: { inputs: { b: other.value } }\n"
                                 "  sink: { enabled: false }\n"
                                 "  other: { use: counter_source }\n");
  Diagnostics d;
  auto c = load_pipeline_config(derived, d);
  ASSERT_TRUE(d.ok()) << d.text();
  EXPECT_EQ(c.name, "derived");
  EXPECT_EQ(c.threads, 2);  // kept from the base
  ASSERT_EQ(c.stages.size(), 4u);
  const StageConfig* src = c.find_stage("src");
  EXPECT_EQ(src->use, "counter_source");
  EXPECT_EQ(src->params.at("count").value.scalar, "9");
  EXPECT_EQ(src->params.at("start").value.scalar, "1");
  // Each value resolves against the folder of the file that wrote it.
  EXPECT_EQ(src->params.at("start").base_dir, std::filesystem::canonical(dir.path() / "base"));
  EXPECT_EQ(src->params.at("count").base_dir, std::filesystem::canonical(dir.path()));
  const StageConfig* acc = c.find_stage("acc");
  EXPECT_EQ(acc->inputs.at("a").stage, "src");
  EXPECT_EQ(acc->inputs.at("b").stage, "other");
  EXPECT_FALSE(c.find_stage("sink")->enabled);
  EXPECT_EQ(c.stages.back().id, "other");
}

TEST(PipelineConfigExtends, AChangedUseReplacesTheStageWhole) {
  TempDir dir;
  dir.write("base.yaml",
            "pipeline: base\n"
            "stages:\n"
            "  src: { use: counter_source, params: { count: 5, start: 1 } }\n");
  const auto derived = dir.write("derived.yaml",
                                 "extends: base.yaml\n"
                                 "stages:\n"
                                 "  src: { use: other_source, params: { rate: 2 } }\n");
  Diagnostics d;
  auto c = load_pipeline_config(derived, d);
  ASSERT_TRUE(d.ok()) << d.text();
  const StageConfig* src = c.find_stage("src");
  EXPECT_EQ(src->use, "other_source");
  EXPECT_EQ(src->params.size(), 1u);
  EXPECT_EQ(src->params.count("count"), 0u);
}

TEST(PipelineConfigExtends, CyclesAndMissingBasesAreErrors) {
  TempDir dir;
  dir.write("a.yaml", "extends: b.yaml\nstages: {}\n");
  const auto b = dir.write("b.yaml", "extends: a.yaml\nstages: {}\n");
  Diagnostics d;
  load_pipeline_config(b, d);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.text().find("'extends' makes a cycle"), std::string::npos) << d.text();
  EXPECT_NE(d.text().find("a.yaml:1:10"), std::string::npos) << d.text();

  const auto c = dir.write("c.yaml", "extends: nowhere.yaml\nstages: {}\n");
  Diagnostics d2;
  load_pipeline_config(c, d2);
  EXPECT_NE(d2.text().find("c.yaml:1:10: error: cannot read pipeline file"), std::string::npos)
      << d2.text();
  EXPECT_NE(d2.text().find("no such file"), std::string::npos);
}

TEST(PipelineConfigOverride, LocatesValuesInTheArgument) {
  Diagnostics d;
  auto c = parse("pipeline: x\nstages:\n  voxel: { use: voxel_grid }\n", d);
  apply_override(c, "voxel.leaf=0.02", d);
  apply_override(c, "threads=4", d);
  apply_override(c, "voxel.enabled=false", d);
  ASSERT_TRUE(d.ok()) << d.text();
  const ParamSetting& leaf = c.find_stage("voxel")->params.at("leaf");
  EXPECT_TRUE(leaf.from_command_line);
  EXPECT_EQ(leaf.value.scalar, "0.02");
  EXPECT_EQ(leaf.value.where.file, "--set 'voxel.leaf=0.02'");
  EXPECT_EQ(leaf.value.where.line, 1);
  EXPECT_EQ(leaf.value.where.column, 12);
  EXPECT_EQ(leaf.key_where.column, 7);
  EXPECT_EQ(leaf.base_dir, std::filesystem::current_path());
  EXPECT_EQ(c.threads, 4);
  EXPECT_FALSE(c.find_stage("voxel")->enabled);
}

TEST(PipelineConfigOverride, ReportsBadAssignments) {
  Diagnostics d;
  auto c = parse("pipeline: x\nstages:\n  voxel: { use: voxel_grid }\n", d);
  apply_override(c, "voxl.leaf=1", d);
  apply_override(c, "noequals", d);
  apply_override(c, "voxel.leaf=[1", d);
  apply_override(c, "threads=0", d);
  ASSERT_EQ(d.items().size(), 4u) << d.text();
  EXPECT_EQ(d.items()[0].str(),
            "--set 'voxl.leaf=1':1:1: error: the pipeline has no stage 'voxl' (did you mean "
            "'voxel'?)");
  EXPECT_EQ(d.items()[1].where.file, "--set 'noequals'");
  EXPECT_EQ(d.items()[2].where.column, 12);
  EXPECT_EQ(d.items()[3].where.column, 9);
  EXPECT_EQ(c.find_stage("voxel")->params.count("leaf"), 0u);
}

}  // namespace
}  // namespace plexus
