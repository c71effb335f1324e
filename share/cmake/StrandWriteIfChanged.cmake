# strand_write_if_changed(PATH TEXT): writes TEXT to PATH unless PATH holds it already, so a
# generated file keeps its time stamp (and what includes it is not rebuilt) when nothing changed.
function(strand_write_if_changed path text)
  set(old "")
  if(EXISTS "${path}")
    file(READ "${path}" old)
  endif()
  if(NOT old STREQUAL text)
    file(WRITE "${path}" "${text}")
  endif()
endfunction()
