# SPDX-License-Identifier: Apache-2.0
# agronav_target_warnings(<target>): the project's warning set, applied PRIVATE to one target.
# -Werror is added only when AGRONAV_WERROR is ON (CI), never by default.
function(agronav_target_warnings target)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4 $<$<BOOL:${AGRONAV_WERROR}>:/WX>)
  else()
    # -Wshadow=local is gcc's; clang's -Wshadow also flags members and globals.
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                                             $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
                                             -Wnon-virtual-dtor
                                             $<$<BOOL:${AGRONAV_WERROR}>:-Werror>)
  endif()
endfunction()
