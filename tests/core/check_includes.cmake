# SPDX-License-Identifier: MIT
# Fails if a file under DIR includes anything but the allowed standard headers and the core's own headers.
set(allowed stdint.h stddef.h limits.h) # freestanding C99 headers only
file(GLOB files ${DIR}/*.c ${DIR}/*.h ${DIR}/*/*.S) # and a port's .S assembly in a subdirectory, if any
file(GLOB own RELATIVE ${DIR} ${DIR}/*.h)
list(APPEND allowed ${own})
set(bad "")
foreach(f IN LISTS files)
  file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include")
  foreach(l IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*" "\\1" h "${l}")
    list(FIND allowed "${h}" idx)
    if(idx EQUAL -1)
      list(APPEND bad "${f}: includes <${h}>")
    endif()
  endforeach()
endforeach()
if(bad)
  list(JOIN bad "\n" msg)
  message(FATAL_ERROR "dead_reckoning/ must not include hardware or other headers:\n${msg}")
endif()
message(STATUS "includes ok: ${files}")
