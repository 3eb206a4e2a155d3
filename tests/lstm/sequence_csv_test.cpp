// phm::lstm sequence CSV reader: sequences cut at id changes, per-sequence target/split/group,
// and the errors naming the row.
#include <phm/lstm/sequence_csv.hpp>

#include <catch2/catch.hpp>

namespace {

phm::lstm::SequenceTable parse(const std::string& text, bool need_target = true) {
  return phm::lstm::sequences_from_table(phm::io::parse_csv(text), need_target, "test.csv");
}

}  // namespace

TEST_CASE("sequence CSV: ids cut sequences, features in file order, step ignored", "[lstm][sequence_csv]") {
  const auto t = parse("sequence,step,f0,target,f1,group,split\n"
                       "a,0,1,0.5,10,3,train\n"
                       "a,1,2,0.5,20,3,train\n"
                       "b,0,3,0.25,30,4,test\n");
  REQUIRE(t.features == std::vector<std::string>{"f0", "f1"});
  REQUIRE(t.set.size() == 2);
  REQUIRE(t.ids == std::vector<std::string>{"a", "b"});
  REQUIRE(t.splits == std::vector<std::string>{"train", "test"});
  REQUIRE(t.has_target);
  REQUIRE(t.has_group);
  REQUIRE(t.set.frames(0).rows() == 2);
  REQUIRE(t.set.frames(0)(1, 1) == 20.0);
  REQUIRE(t.set.target(1) == 0.25);
  REQUIRE(t.set.group(1) == 4);
}

TEST_CASE("sequence CSV: bad files are refused with the row", "[lstm][sequence_csv]") {
  REQUIRE_THROWS_WITH(parse("id,f0,target\n1,2,3\n"), Catch::Contains("missing column \"sequence\""));
  REQUIRE_THROWS_WITH(parse("sequence,f0\n1,2\n"), Catch::Contains("missing column \"target\""));
  REQUIRE_NOTHROW(parse("sequence,f0\n1,2\n", false));
  REQUIRE_THROWS_WITH(parse("sequence,f0,target\na,1,0.5\na,2,0.6\n"),
                      Catch::Contains("different targets") && Catch::Contains("row 3"));
  REQUIRE_THROWS_WITH(parse("sequence,f0,target,group\na,1,0.5,1.5\n"), Catch::Contains("group must be an integer"));
}
