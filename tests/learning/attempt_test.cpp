#include "binpick/learning/attempt.h"

#include <gtest/gtest.h>

#include <set>

namespace binpick {
namespace {

TEST(FailureReason, NamesRoundTripAndAreSnakeCase) {
  std::set<std::string> names;
  for (FailureReason r : all_failure_reasons()) {
    const std::string n = to_string(r);
    EXPECT_TRUE(names.insert(n).second) << n;
    EXPECT_EQ(failure_reason_from_string(n), r);
    for (char c : n) EXPECT_TRUE((c >= 'a' && c <= 'z') || c == '_') << n;
  }
  EXPECT_EQ(names.size(), 18u);
  EXPECT_STREQ(to_string(FailureReason::ApproachBlocked), "approach_blocked");
  EXPECT_STREQ(to_string(FailureReason::CollisionDuringExecution), "collision_during_execution");
  EXPECT_STREQ(to_string(FailureReason::None), "none");
  EXPECT_FALSE(failure_reason_from_string("Approach_Blocked"));
  EXPECT_FALSE(failure_reason_from_string(""));
}

TEST(Candidates, RoundTripIncludingAwkwardIds) {
  const std::vector<CandidateGrasp> c = {{"g001", 1}, {"wide:7", 2}, {"a;b%c", 3}, {"x", -1}};
  const std::string text = format_candidates(c);
  EXPECT_EQ(text, "g001:1;wide%3A7:2;a%3Bb%25c:3;x:-1");
  const auto back = parse_candidates(text);
  ASSERT_TRUE(back);
  ASSERT_EQ(back->size(), c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ((*back)[i].grasp_id, c[i].grasp_id);
    EXPECT_EQ((*back)[i].priority, c[i].priority);
  }
  EXPECT_TRUE(parse_candidates("")->empty());
  EXPECT_FALSE(parse_candidates("g001"));
  EXPECT_FALSE(parse_candidates("g001:"));
  EXPECT_FALSE(parse_candidates("g001:x"));
  EXPECT_FALSE(parse_candidates("g001:1;"));
  EXPECT_FALSE(parse_candidates("g%4:1"));
}

TEST(Time, Iso8601Utc) {
  const std::string t = utc_now_iso8601();
  ASSERT_EQ(t.size(), 24u) << t;
  EXPECT_EQ(t[4], '-');
  EXPECT_EQ(t[10], 'T');
  EXPECT_EQ(t[19], '.');
  EXPECT_EQ(t.back(), 'Z');
}

}  // namespace
}  // namespace binpick
