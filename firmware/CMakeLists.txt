# SPDX-License-Identifier: MIT
# Firmware: portable drivers and the application (C99), built here for the host; the PIC18 build is
# Makefile.xc8 (and, with SDCC, tests/pic18). Each subdirectory with a CMakeLists.txt is added.

# Every source of the PIC18 image, relative to the project, from pic18_sources.mk (which Makefile.xc8 includes): one
# list for the XC8 build and the SDCC build of tests/pic18.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/pic18_sources.mk _pic18_lines REGEX "^PIC18_SOURCES \\+= ")
set(_pic18_sources)
foreach(l IN LISTS _pic18_lines)
  string(REGEX REPLACE "^PIC18_SOURCES \\+= *" "" f "${l}")
  list(APPEND _pic18_sources ${f})
endforeach()
set(DR_PIC18_FIRMWARE_SOURCES_REL ${_pic18_sources}
  CACHE INTERNAL "The on-chip sources of the PIC18 firmware, relative to the project")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pic18_sources.mk)
file(GLOB _fw_subdirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d IN LISTS _fw_subdirs)
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
