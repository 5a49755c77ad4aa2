// The spelling of fields in the library's messages (fields.hpp).
#include <atomic>

#include "hyperarm/fields.hpp"

namespace hyperarm {
namespace {
std::atomic<FieldSpeller> installed{nullptr};
}  // namespace

void set_field_speller(FieldSpeller speller) { installed.store(speller); }

std::string spell_field(std::string_view type, std::string_view member) {
  if (const FieldSpeller s = installed.load()) return s(type, member);
  return std::string(type) + "::" + std::string(member);
}

}  // namespace hyperarm
