# irpos_warnings: an interface target every irpos target links, so warning flags live in one place.
add_library(irpos_warnings INTERFACE)
target_compile_options(irpos_warnings INTERFACE
  # (-Wnull-dereference is left out: GCC 12 reports false positives inside libstdc++.)
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wdouble-promotion -Wimplicit-fallthrough -Wformat=2
  $<$<BOOL:${IRPOS_WERROR}>:-Werror>)
