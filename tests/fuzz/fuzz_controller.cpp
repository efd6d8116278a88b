/// @file
/// libFuzzer target: arbitrary bytes → parameters, gains, options, states and references
/// for both cascade controllers (float and double) and the rotor map. Aborts on the first
/// violated property (see controller_properties.hpp): a non-finite output, a rotor speed
/// outside the limits, or a status that contradicts the output.
///
/// Build and run: tests/fuzz/run_fuzz.sh [seconds]
#include "controller_properties.hpp"

#include <cstdio>
#include <cstdlib>

namespace {

template <class Scalar>
void run(const std::uint8_t* data, std::size_t size, const char* scalar_name) {
  quadctl_fuzz::ByteReader reader(data, size);
  quadctl_fuzz::Coverage coverage;
  const quadctl_fuzz::Failure f =
      quadctl_fuzz::run_case<Scalar>(reader, quadctl_fuzz::kAll, coverage);
  if (f) {
    std::fprintf(stderr, "quadctl fuzz: property violated (%s, %s, step %d): %s\n", scalar_name,
                 f.component, f.step, f.property);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  run<double>(data, size, "double");
  run<float>(data, size, "float");
  return 0;
}
