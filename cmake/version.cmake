# Writes OUT (core/version.hpp) from TEMPLATE with the commit the build is made from, at every build: the commit
# checked at configure time goes stale as soon as a later commit is built in the same folder, and every run's
# summary.json and fields/index.json name it. "-dirty": tracked files differ from that commit. configure_file
# rewrites OUT only when its text changes, so an unchanged commit recompiles nothing.
# cmake -DSRC=… -DOUT=… -DTEMPLATE=… -DPROJECT_VERSION=… [-DGIT=…] -P version.cmake
set(VB_GIT_COMMIT "unknown")
if(GIT)
  execute_process(COMMAND ${GIT} -C ${SRC} rev-parse --short=12 HEAD OUTPUT_VARIABLE commit
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND NOT commit STREQUAL "")
    set(VB_GIT_COMMIT ${commit})
    execute_process(COMMAND ${GIT} -C ${SRC} status --porcelain --untracked-files=no OUTPUT_VARIABLE changes
                    ERROR_QUIET RESULT_VARIABLE rc)
    if(rc EQUAL 0 AND NOT changes STREQUAL "")
      set(VB_GIT_COMMIT "${commit}-dirty")
    endif()
  endif()
endif()
configure_file(${TEMPLATE} ${OUT} @ONLY)
