/* The C API header alone, compiled as C89 (-std=c89 -pedantic-errors -Werror): it must not need
 * anything newer. Every type is used once. */
#include <quadctl/c/quadctl_c.h>

int quadctl_header_c89_check(void);

int quadctl_header_c89_check(void) {
  quadctl_controller controller;
  quadctl_params params;
  quadctl_config config;
  quadctl_state state;
  quadctl_reference reference;
  quadctl_output output;
  quadctl_validation validation;
  unsigned long size = (unsigned long)sizeof controller + sizeof params + sizeof config +
                       sizeof state + sizeof reference + sizeof output + sizeof validation;
  uint32_t bits = QUADCTL_STATUS_NON_FINITE_STATE | QUADCTL_STATUS_INVALID_ARGUMENT;
  return (int)(size % 7u) + QUADCTL_STATUS_IS_ERROR(bits) + QUADCTL_KIND_COUNT;
}
