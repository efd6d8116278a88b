// What the conformance test templates share.
#pragma once

#include <string>

namespace quadctl_conformance {

/// Names an instance by its index, as GoogleTest's default does; given explicitly because the
/// variadic argument of INSTANTIATE_TYPED_TEST_SUITE_P must not be empty (clang -Wpedantic).
struct CaseIndexName {
  template <class T>
  static std::string GetName(int index) {
    return std::to_string(index);
  }
};

}  // namespace quadctl_conformance
