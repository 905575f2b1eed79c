# Fails when a UI string of the studio has no Japanese translation: runs lupdate over the
# sources into a copy of translations/viewseq_ja.ts and looks for unfinished entries.
# -DLUPDATE=... -DTS=... -DOUT=... -DINCLUDE=dir -DSOURCES=a;b;c
file(COPY_FILE "${TS}" "${OUT}")
execute_process(COMMAND "${LUPDATE}" -no-obsolete -locations none -I "${INCLUDE}" ${SOURCES} -ts "${OUT}"
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lupdate failed (${rc}): ${err}")
endif()
file(STRINGS "${OUT}" unfinished REGEX "type=\"unfinished\"")
list(LENGTH unfinished count)
if(count GREATER 0)
  file(READ "${OUT}" text)
  string(REGEX MATCHALL "<source>[^<]*</source>[ \n\r\t]*<translation type=\"unfinished\""
         missing "${text}")
  string(REPLACE "<translation type=\"unfinished\"" "" missing "${missing}")
  message(FATAL_ERROR "${count} strings lack a Japanese translation in ${TS} "
                      "(run the viewseq-studio_lupdate target, then translate): ${missing}")
endif()
message(STATUS "every UI string is translated")
