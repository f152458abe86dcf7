# SPDX-License-Identifier: MIT
# pic18.asm_prune: pic18_asm_prune drops exactly the static functions nothing references, and keeps the rest whole.
#   cmake -DPRUNE=pic18_asm_prune -DIN=input.asm -DOUT=pruned.asm -P check_prune.cmake
execute_process(COMMAND ${PRUNE} ${IN} ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE said ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pic18_asm_prune failed (exit ${rc}): ${err}")
endif()
file(READ ${OUT} text)
set(fail "")
# referenced by a call, by its address, global, called only by a global, named only as a prefix of another's label
foreach(kept _caller _used_static _by_address _kept_global _prefix_longer "udata_input_0	udata" "CALL	_elsewhere"
        "; Statistics:" "	end")
  string(FIND "${text}" "${kept}" at)
  if(at EQUAL -1)
    string(APPEND fail "'${kept}' was dropped; ")
  endif()
endforeach()
# not referenced; referenced only by a dropped function; named only in a comment; a prefix of a used label only
foreach(dropped _unused_static _only_from_unused "_in_a_comment:" "_prefix:")
  string(FIND "${text}" "${dropped}" at)
  if(NOT at EQUAL -1)
    string(APPEND fail "'${dropped}' was kept; ")
  endif()
endforeach()
foreach(line "pruned _unused_static" "pruned _only_from_unused" "pruned _in_a_comment" "pruned _prefix\n")
  string(FIND "${said}" "${line}" at)
  if(at EQUAL -1)
    string(APPEND fail "no '${line}' line; ")
  endif()
endforeach()
if(NOT fail STREQUAL "")
  message(FATAL_ERROR "pic18_asm_prune on ${IN}: ${fail}\noutput:\n${said}")
endif()
message(STATUS "pic18_asm_prune: ${said}")
