/// @file
/// hyperarm/members.hpp — the description of a result's members, beside them: one declaration per
/// member (name, member, unit, one help text), from which the Python attributes, their docstrings,
/// repr and pickling, the command line's JSON and the Doxygen briefs all derive.
///
/// A result lists its members as `static constexpr auto members()`, a std::tuple of member(...);
/// an Outcome's status, message and wall time come first, from Outcome::members() (status.hpp):
///
///   struct Margin {
///     double rise = 0;
///     static constexpr auto members() {
///       return std::tuple{hyperarm::member("rise", &Margin::rise, "", "s_p may go up to 1 + rise")};
///     }
///   };
#pragma once

#include <tuple>
#include <type_traits>

namespace hyperarm {

/// One described member of a result: its name as users read it, the member, its unit ("" for
/// counts, names, flags and ratios) and one line of help.
template <class S, class T>
struct Member {
  const char* name;  ///< as users read it
  T S::*member;      ///< the member
  const char* unit;  ///< its unit, or ""
  const char* help;  ///< one line
  using type = T;    ///< the member's type
};
/// The described member `name` for `m`.
template <class S, class T>
constexpr Member<S, T> member(const char* name, T S::*m, const char* unit, const char* help) {
  return {name, m, unit, help};
}

/// Whether S describes its members (S::members()).
template <class S>
concept DescribedResult = requires { S::members(); };

}  // namespace hyperarm
