# Fixes in the support code asn1c 0.9.28 copies next to what it generates,
# each one what a later asn1c release changed.
function(vil_patch_asn1c_skeletons dir)
  # Skipping an unknown extension addition: the skip reads 24 bits at a time
  # and stops with up to 23 bits of the addition unread, which the caller
  # then rejects as "too large padding". Reading the rest one bit at a time
  # lets a message with extension additions from a later J2735 edition
  # decode (vector 30 of ../shared/vectors has one).
  set(file ${dir}/per_opentype.c)
  file(READ ${file} text)
  set(old "while(per_get_few_bits(pd, 24) >= 0);")
  string(FIND "${text}" "${old}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "asn1c skeleton per_opentype.c changed: cannot apply the extension-skip fix")
  endif()
  string(REPLACE "${old}" "${old}\n\twhile(per_get_few_bits(pd, 1) >= 0);" text "${text}")
  file(WRITE ${file} "${text}")
endfunction()
