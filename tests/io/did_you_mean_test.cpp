#include "rendezvous/io/did_you_mean.hpp"

#include <algorithm>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rendezvous {
namespace {

// The optimal string alignment distance by its recursive definition (no table),
// the independent computation edit_distance() is held to.
std::size_t osa_by_recursion(const std::string& a, const std::string& b, std::size_t i, std::size_t j) {
  if (i == 0) return j;
  if (j == 0) return i;
  std::size_t d = std::min({osa_by_recursion(a, b, i - 1, j) + 1, osa_by_recursion(a, b, i, j - 1) + 1,
                            osa_by_recursion(a, b, i - 1, j - 1) + (a[i - 1] == b[j - 1] ? 0 : 1)});
  if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
    d = std::min(d, osa_by_recursion(a, b, i - 2, j - 2) + 1);
  }
  return d;
}

TEST(EditDistance, MatchesTheRecursiveDefinitionOnRandomWords) {
  std::mt19937_64 rng(18);
  std::uniform_int_distribution<int> length(0, 6), letter(0, 3);
  for (int trial = 0; trial < 400; ++trial) {
    std::string a, b;
    for (int k = length(rng); k > 0; --k) a += static_cast<char>('a' + letter(rng));
    for (int k = length(rng); k > 0; --k) b += static_cast<char>('a' + letter(rng));
    ASSERT_EQ(edit_distance(a, b), osa_by_recursion(a, b, a.size(), b.size())) << a << " / " << b;
  }
}

TEST(EditDistance, KnownValues) {
  EXPECT_EQ(edit_distance("kc", "k_c"), 1u);
  EXPECT_EQ(edit_distance("delat", "delta"), 1u);  // a swap costs 1
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
}

TEST(ClosestMatch, SuggestsOnlyLikelyTypos) {
  const std::vector<std::string> keys = {"k_c", "gamma", "timing", "rate_hz", "isolated"};
  EXPECT_EQ(closest_match("kc", keys), "k_c");
  EXPECT_EQ(closest_match("gama", keys), "gamma");
  EXPECT_EQ(closest_match("ratehz", keys), "rate_hz");
  EXPECT_EQ(closest_match("colour", keys), std::nullopt);
  EXPECT_EQ(closest_match("k_c", keys), std::nullopt);  // not a typo
  EXPECT_EQ(closest_match("--no-plot", {"--no-plots", "--no-timing"}), "--no-plots");
  EXPECT_EQ(did_you_mean("gama", keys), "; did you mean gamma?");
  EXPECT_EQ(did_you_mean("zzz", keys), "");
}

}  // namespace
}  // namespace rendezvous
