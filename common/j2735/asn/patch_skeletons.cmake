# Fixes in the support code asn1c 0.9.28 copies next to what it generates,
# each one what a later asn1c release changed.
# Replaces `old` by `new` in one generated file; fails the configuration if
# `old` is not there (a different asn1c).
function(vil_replace_in_skeleton file old new)
  file(READ ${file} text)
  string(FIND "${text}" "${old}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "asn1c skeleton ${file} changed: '${old}' is no longer there to fix")
  endif()
  string(REPLACE "${old}" "${new}" text "${text}")
  file(WRITE ${file} "${text}")
endfunction()

function(vil_patch_asn1c_skeletons dir)
  # Skipping an unknown extension addition: the skip reads 24 bits at a time
  # and stops with up to 23 bits of the addition unread, which the caller
  # then rejects as "too large padding". Reading the rest one bit at a time
  # lets a message with extension additions from a later J2735 edition
  # decode (vector 30 of ../shared/vectors has one).
  set(old "while(per_get_few_bits(pd, 24) >= 0)")
  vil_replace_in_skeleton(${dir}/per_opentype.c "${old}" "${old};\n\twhile(per_get_few_bits(pd, 1) >= 0)")
endfunction()

# Constraint checks of constrained types: the generated *_inherit_TYPE_descriptor(),
# run by the first encode, decode or free of a type, overwrites the type's own
# check (TimeMark's 0..36001, say) with its base type's, which checks nothing;
# from then on an out-of-range value passes. The type's descriptor already
# holds the right check, so the overwrite is dropped.
function(vil_patch_asn1c_inherited_checks dir)
  file(GLOB sources ${dir}/*.c)
  set(patched 0)
  foreach(file ${sources})
    file(READ ${file} text)
    string(REGEX REPLACE "\ttd->check_constraints = asn_DEF_[A-Za-z0-9_]+\\.check_constraints;\n(\ttd->ber_decoder)"
                         "\\1" new "${text}")
    if(NOT new STREQUAL text)
      file(WRITE ${file} "${new}")
      math(EXPR patched "${patched} + 1")
    endif()
  endforeach()
  if(patched EQUAL 0)
    message(FATAL_ERROR "asn1c output changed: no inherited constraint check found to fix")
  endif()
endfunction()

# Undefined behaviour in the PER and INTEGER support code (found by gcc's
# UBSan on the interoperability vectors): a byte promoted to int shifted
# into the sign bit (240 << 24), and a negative long shifted left. Both are
# done in unsigned arithmetic instead; the results are the same bits.

function(vil_patch_asn1c_shifts dir)
  vil_replace_in_skeleton(${dir}/per_support.c "accum = ((buf[0] << 24) + (buf[1] << 16)"
                          "accum = (((uint32_t)buf[0] << 24) + ((uint32_t)buf[1] << 16)")
  vil_replace_in_skeleton(${dir}/INTEGER.c "l = (l << 8) | *b" "l = (long)(((unsigned long)l << 8) | *b)")
endfunction()

# With debugging off, ASN_DEBUG is a function, so its arguments are still
# evaluated: the PER bit reader's passes pd->buffer[0] after the buffer's
# end (ASan, one byte). A macro that drops its arguments evaluates nothing.
function(vil_patch_asn1c_debug_macro dir)
  vil_replace_in_skeleton(${dir}/asn_internal.h "static void ASN_DEBUG(const char *fmt, ...) { (void)fmt; }"
                          "#define ASN_DEBUG(...) do {} while(0)")
endfunction()
