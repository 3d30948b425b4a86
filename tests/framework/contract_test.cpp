// Tests of contract building: the builder refuses contracts that could not be used.
#include "plexus/contract.hpp"

#include <gtest/gtest.h>

namespace plexus {
namespace {

struct Dummy {};
}  // namespace
}  // namespace plexus
PLEXUS_PORT_TYPE(plexus::Dummy, "Dummy")

namespace plexus {
namespace {

TEST(ContractBuilder, BuildsWhatWasDeclared) {
  const StageContract c = ContractBuilder("t", StageKind::filter)
                              .doc("d")
                              .input<Dummy>("in", "i")
                              .optional_input<Dummy>("opt", "o")
                              .output<Dummy>("out", "x")
                              .param(ParamSpec::real("leaf", 0.01).unit("m").range(0.001, 1).doc("l"))
                              .build();
  ASSERT_EQ(c.inputs.size(), 2u);
  EXPECT_TRUE(c.inputs[0].required);
  EXPECT_FALSE(c.inputs[1].required);
  EXPECT_EQ(c.inputs[0].type, "Dummy");
  ASSERT_NE(c.find_param("leaf"), nullptr);
  EXPECT_EQ(c.find_param("leaf")->unit_symbol, "m");
  EXPECT_EQ(c.find_param("nope"), nullptr);
}

TEST(ContractBuilder, RefusesBrokenContracts) {
  EXPECT_THROW(ContractBuilder("t", StageKind::filter).build(), std::logic_error);  // no doc
  EXPECT_THROW(ContractBuilder("t", StageKind::filter)
                   .doc("d")
                   .param(ParamSpec::integer("n", 1))
                   .param(ParamSpec::integer("n", 2))
                   .build(),
               std::logic_error);
  EXPECT_THROW(
      ContractBuilder("t", StageKind::filter).doc("d").param(ParamSpec::real("x", 5).range(0, 1)).build(),
      std::logic_error);
  EXPECT_THROW(ContractBuilder("t", StageKind::filter)
                   .doc("d")
                   .param(ParamSpec::choice("mode", "c", {"a", "b"}))
                   .build(),
               std::logic_error);
  EXPECT_THROW(ContractBuilder("s", StageKind::source).doc("d").input<Dummy>("in", "i").build(),
               std::logic_error);
}

TEST(FormatNumber, ShortestRoundTrip) {
  EXPECT_EQ(format_number(10000), "10000");
  EXPECT_EQ(format_number(0.01), "0.01");
  EXPECT_EQ(format_number(-1.5), "-1.5");
  EXPECT_EQ(format_number(1.0 / 3.0), "0.3333333333333333");
}

}  // namespace
}  // namespace plexus
