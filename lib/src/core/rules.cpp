#include "hyperarm/rules.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace hyperarm {

std::string format_number(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15) {
    std::ostringstream os;
    os << static_cast<long long>(v);
    return os.str();
  }
  std::ostringstream os;
  os.precision(17);
  os << v;
  std::string s = os.str();
  // Prefer the short form when it reads back exactly (0.1 rather than 0.10000000000000001).
  for (int p = 1; p < 17; ++p) {
    std::ostringstream t;
    t.precision(p);
    t << v;
    if (std::strtod(t.str().c_str(), nullptr) == v) return t.str();  // (stod throws on subnormals)
  }
  return s;
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return !integer || v == std::floor(v);
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  std::string r;
  if (has_lo && has_hi)
    r = std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
        (hi_open ? ")" : "]");
  else if (has_lo)
    r = std::string(lo_open ? "> " : ">= ") + format_number(lo);
  else if (has_hi)
    r = std::string(hi_open ? "< " : "<= ") + format_number(hi);
  else
    r = "finite";
  return r;
}

void Range::check(const std::string& field, double v, const std::string& which) const {
  try {
    check(field, v);
  } catch (const FieldError& e) {
    throw FieldError(e.field, which + " " + e.rest);
  }
}

void Range::check(const std::string& field, double v) const {
  if (!std::isfinite(v)) throw FieldError(field, "must be finite, got " + format_number(v));
  if (integer && v != std::floor(v))
    throw FieldError(field, "must be a whole number " + describe() + ", got " + format_number(v));
  if (!contains(v)) throw FieldError(field, "must be " + describe() + ", got " + format_number(v));
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double a) { return std::isfinite(a); });
}

void require_finite(const std::string& field, double v) { Range::finite().check(field, v); }
void require_positive(const std::string& field, double v) { Range::positive().check(field, v); }

}  // namespace hyperarm
