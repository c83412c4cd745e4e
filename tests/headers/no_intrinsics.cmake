# Fails, naming each file and line, if a public header includes an
# intrinsics header: a program including illum's headers must not be tied to
# the instruction set illum was built for (issue 16).
#   cmake -DINCLUDE_DIR=.../include/illum -P no_intrinsics.cmake
cmake_minimum_required(VERSION 3.25)

file(GLOB_RECURSE headers RELATIVE ${INCLUDE_DIR} ${INCLUDE_DIR}/*.h)
if(NOT headers)
  message(FATAL_ERROR "no headers under ${INCLUDE_DIR}")
endif()
# <emmintrin.h>, <immintrin.h>, <x86intrin.h>, <intrin.h>... and ARM's.
set(intrinsics "^[ \t]*#[ \t]*include[ \t]*[<\"]([A-Za-z0-9_]*intrin|arm_neon|arm_sve|arm_acle)\\.h[>\"]")
set(offenders "")
foreach(header ${headers})
  # One list element a line: semicolons would split lines and empty lines
  # vanish, so both are replaced first to keep the line numbers right.
  file(READ ${INCLUDE_DIR}/${header} text)
  string(REPLACE ";" "," text "${text}")
  string(REPLACE "\n" " ;" lines "${text}")
  set(number 0)
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(line MATCHES "${intrinsics}")
      string(STRIP "${line}" line)
      string(APPEND offenders "\n  include/illum/${header}:${number}: ${line}")
    endif()
  endforeach()
endforeach()
if(offenders)
  message(FATAL_ERROR "public headers include intrinsics headers:${offenders}")
endif()
list(LENGTH headers count)
message(STATUS "${count} public headers, none includes an intrinsics header")
