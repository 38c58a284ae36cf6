# Writes OUT (a header defining DECANT_GIT_COMMIT: the commit of SOURCE, and whether its
# tracked files have uncommitted changes), run at every build; the file is rewritten only
# when that changes, so nothing recompiles otherwise. Outside a git checkout the commit is
# "". `status` runs without optional locks: a build never writes the repository's index.
execute_process(COMMAND git -C "${SOURCE}" rev-parse HEAD OUTPUT_VARIABLE commit
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
if(failed)
  set(commit "")
else()
  execute_process(COMMAND git --no-optional-locks -C "${SOURCE}" status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE changes
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT changes STREQUAL "")
    string(APPEND commit " (with uncommitted changes)")
  endif()
endif()
set(text "#define DECANT_GIT_COMMIT \"${commit}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
