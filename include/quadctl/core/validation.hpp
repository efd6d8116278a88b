/// @file
/// Result of validating a parameter or gain set: which field is wrong and why.
#pragma once

namespace quadctl {

/// Outcome of a validate() call. `field` names the first offending member, `problem`
/// says what is wrong with it; both are static strings (no allocation).
struct Validation {
  bool ok = true;
  const char* field = "";
  const char* problem = "";

  static constexpr Validation pass() noexcept { return Validation{}; }
  static constexpr Validation fail(const char* field_name, const char* what) noexcept {
    return Validation{false, field_name, what};
  }
  explicit constexpr operator bool() const noexcept { return ok; }
};

}  // namespace quadctl
