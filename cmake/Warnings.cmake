# Strict warnings, as errors, for the code that flies (firmware/ and hal/).
function(rdv_strict_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Werror
    -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
    -Wmisleading-indentation)
  # GCC-only checks (clang, used by the fuzz preset, does not know them).
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wduplicated-cond -Wlogical-op>)
  # Clang-only diagnostics stay warnings under clang (GCC is the gate for firmware/): its
  # -Wdouble-promotion also flags float arguments passed to double parameters, and it has
  # -Wunused-private-field, which GCC lacks.
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:Clang>:-Wno-error=double-promotion -Wno-error=unused-private-field>)
endfunction()
