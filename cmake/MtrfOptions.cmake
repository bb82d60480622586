# Project-wide compile flags, applied through the interface target mtrf::options that every
# component links privately.
add_library(mtrf_options INTERFACE)
add_library(mtrf::options ALIAS mtrf_options)
target_compile_options(mtrf_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                               -Wold-style-cast -Wcast-align -Wnull-dereference)
if(MTRF_WERROR)
  target_compile_options(mtrf_options INTERFACE -Werror)
endif()
if(MTRF_NATIVE_ARCH)
  target_compile_options(mtrf_options INTERFACE -march=native)
endif()

if(MTRF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MTRF_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
