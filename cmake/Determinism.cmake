# Same seed, same bits on every target: no contraction of a*b+c into FMA (x86 and Arm would then
# round differently), no fast-math in any form. Applied to every target in the project.
add_compile_options(-ffp-contract=off -fno-fast-math)
foreach(_flags CMAKE_CXX_FLAGS CMAKE_C_FLAGS CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_RELWITHDEBINFO)
  if("${${_flags}}" MATCHES "(-ffast-math|-Ofast|-funsafe-math-optimizations)")
    message(FATAL_ERROR "${_flags} contains a fast-math flag (${CMAKE_MATCH_1}); it breaks host/vehicle determinism")
  endif()
endforeach()
