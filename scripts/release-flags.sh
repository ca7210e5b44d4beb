# The release build's CMake flags, sourced by scripts/test.sh and scripts/main-job.sh so that
# both configure build/release alike (a change of flags would rebuild it whole).
# RelWithDebInfo with line tables only (-g1): a failing test's backtrace still has files and
# lines, and the build takes about a quarter less CPU than with the full -g (types and locals).
# shellcheck disable=SC2034  # used by the scripts that source this file
release_flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
               "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" -DCSPZ_BUILD_PYTHON=ON)
