# Run at every build (cmake -P): writes OUT, a header with the git revision the binary is built from,
# and rewrites it only when the revision changed (so that nothing else rebuilds).
#   cmake -DSRC=<source dir> -DOUT=<header> -P build_info.cmake
set(rev "unknown")
find_program(GIT git)
if(GIT AND EXISTS "${SRC}/.git")
  execute_process(COMMAND "${GIT}" -C "${SRC}" rev-parse --short=12 HEAD
    OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc ERROR_QUIET)
  if(rc EQUAL 0 AND head)
    set(rev "${head}")
    execute_process(COMMAND "${GIT}" -C "${SRC}" status --porcelain --untracked-files=no
      OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc2 ERROR_QUIET)
    if(rc2 EQUAL 0 AND dirty)
      string(APPEND rev "-modified")
    endif()
  endif()
endif()
set(text "// Written by cmake/build_info.cmake at build time.\n#pragma once\n#define TERRAINFO_GIT_REVISION \"${rev}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
