/// @file
/// hyperarm/rules.hpp — the rule a number must obey, written once and read by every check.
///
/// A field's Range is part of its row in its struct's field table (fields.hpp); validate() checks
/// with it, and the configuration keys, the Python keywords and the reference print the same row,
/// so a range lives in one place.
///
///   constexpr hyperarm::Range r = hyperarm::Range::closed(2, 2000);
///   r.check("nodes", 16);   // passes; r.check("nodes", 1) throws std::invalid_argument(
///                           //   "nodes must be in [2, 2000], got 1")
///   r.describe();           // "in [2, 2000]"
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyperarm {

/// A rule's violation: the field as named to the check, and the rest of the message
/// ("must be > 0, got -1"); what() is both. A caller that knows the field by another name (the
/// configuration key the user wrote) rebuilds the message with its own.
struct FieldError : std::invalid_argument {
  /// what() is "<field> <rest>".
  FieldError(const std::string& field, const std::string& rest)
      : std::invalid_argument(field + " " + rest), field(field), rest(rest) {}
  std::string field;  ///< the field as named to the check ("kernel.grid", "GoursatOptions::grid")
  std::string rest;   ///< the message after the field's name
};

/// i as an index of a sequence of n `what`s ("segment", "environment"); std::out_of_range naming
/// i and n when it is outside [0, n) (a negative i is not wrapped round to a huge one).
inline std::size_t index_in(long long i, std::size_t n, const std::string& what) {
  if (i < 0 || static_cast<unsigned long long>(i) >= n)
    throw std::out_of_range(what + " index " + std::to_string(i) + " is outside [0, " + std::to_string(n) + ")");
  return static_cast<std::size_t>(i);
}

/// "prefix.name", or "name" alone for an empty prefix.
inline std::string field_name(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

/// A field's rule: a finite number between two bounds, each open or closed, and perhaps whole.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();  ///< lower bound (-inf: none)
  double hi = std::numeric_limits<double>::infinity();   ///< upper bound (+inf: none)
  bool lo_open = false;                   ///< > lo rather than >= lo
  bool hi_open = false;                   ///< < hi rather than <= hi
  bool integer = false;                   ///< a whole number

  static constexpr Range finite() { return {}; }  ///< any finite number
  /// > 0
  static constexpr Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  /// < 0
  static constexpr Range negative() { return {-std::numeric_limits<double>::infinity(), 0.0, false, true}; }
  /// >= 0
  static constexpr Range nonnegative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  /// >= lo
  static constexpr Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  /// > lo
  static constexpr Range above(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), true, false};
  }
  static constexpr Range closed(double lo, double hi) { return {lo, hi}; }  ///< in [lo, hi]
  static constexpr Range open(double lo, double hi) { return {lo, hi, true, true}; }  ///< in (lo, hi)
  /// Whole numbers in [lo, hi].
  static constexpr Range count(double lo, double hi) { return {lo, hi, false, false, true}; }

  /// Finite, inside the bounds and (for counts) whole.
  [[nodiscard]] bool contains(double v) const;
  /// "finite", "> 0", ">= 0", "< 0", "in [2, 2000]", ... (whole numbers are said by check()).
  [[nodiscard]] std::string describe() const;
  /// Throws FieldError("<field>", "must be <describe()>, got <v>") when !contains(v); a
  /// non-finite value reads "<field> must be finite, got nan".
  void check(const std::string& field, double v) const;
  /// The same, for a rule that holds in one case only: `which` says it, between the field and the
  /// rest ("N (the spectral degree) must be in [4, 400], got 500").
  void check(const std::string& field, double v, const std::string& which) const;
};

/// The number as the messages print it (17 significant digits, shortest form).
std::string format_number(double v);

/// Whether every entry of `v` is a finite number (no NaN, no Inf).
bool all_finite(const std::vector<double>& v);

///@{
/// Shorthands for a value that is no field of a table (an argument): Range::finite() and
/// positive() checked on v (FieldError naming `field`).
void require_finite(const std::string& field, double v);
void require_positive(const std::string& field, double v);
///@}

}  // namespace hyperarm
