# Compiler warnings and sanitizers, applied through one interface target every target links.
add_library(gnssguard_build_flags INTERFACE)
target_compile_options(gnssguard_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
if(GNSSGUARD_WERROR)
  target_compile_options(gnssguard_build_flags INTERFACE -Werror)
endif()
if(GNSSGUARD_SANITIZE)
  target_compile_options(gnssguard_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(gnssguard_build_flags INTERFACE -fsanitize=address,undefined)
endif()
