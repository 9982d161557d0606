# SPDX-License-Identifier: Apache-2.0
# agronav_target_warnings(<target>): the project's warning set, applied PRIVATE to one target.
# -Werror is added only when AGRONAV_WERROR is ON (CI), never by default.
function(agronav_target_warnings target)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4 $<$<BOOL:${AGRONAV_WERROR}>:/WX>)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                                             -Wnon-virtual-dtor
                                             $<$<BOOL:${AGRONAV_WERROR}>:-Werror>)
  endif()
endfunction()
