// "Did you mean": the closest of a list of names by edit distance (registry.hpp).
#include <algorithm>
#include <string>
#include <vector>

#include "hyperarm/config/registry.hpp"

namespace hyperarm::config {
namespace {

// The Levenshtein distance of a and b (insertions, deletions and substitutions of one character).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

}  // namespace

std::string closest_name(const std::string& word, const std::vector<std::string>& names,
                         std::size_t max_distance) {
  std::string best;
  std::size_t bd = max_distance + 1;
  for (const auto& n : names)
    if (const std::size_t d = edit_distance(word, n); d < bd) {
      bd = d;
      best = n;
    }
  return best;
}

}  // namespace hyperarm::config
