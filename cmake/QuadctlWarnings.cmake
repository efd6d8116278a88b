# A private target carrying the strict warning set for the project's own tests, examples and
# benchmarks. It is never attached to the INTERFACE target that users link.
add_library(quadctl_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(
    quadctl_warnings
    INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
              -Wdouble-promotion -Wold-style-cast -Wnon-virtual-dtor -Woverloaded-virtual)
  if(QUADCTL_STRICT_WARNINGS)
    target_compile_options(quadctl_warnings INTERFACE -Werror)
  endif()
elseif(MSVC)
  target_compile_options(quadctl_warnings INTERFACE /W4 $<$<BOOL:${QUADCTL_STRICT_WARNINGS}>:/WX>)
endif()
