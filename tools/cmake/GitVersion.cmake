# Writes the version header at build time (not configure time), so that a binary names the
# revision it was built from: `ptgraph --version`, each host's status and the Debian package's
# version. Rewrites OUT only when the text changes, so an unchanged tree rebuilds nothing.
#
#   cmake -DSOURCE_DIR=... -DTEMPLATE=version.hpp.in -DOUT=version.hpp
#         -DPROJECT_VERSION=X.Y.Z -DCMAKE_BUILD_TYPE=Release -P GitVersion.cmake
execute_process(COMMAND git -C ${SOURCE_DIR} describe --always --dirty
                OUTPUT_VARIABLE PTG_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR PTG_GIT_DESCRIBE STREQUAL "")
  set(PTG_GIT_DESCRIBE "unknown")
endif()
configure_file(${TEMPLATE} ${OUT}.new @ONLY)
file(COPY_FILE ${OUT}.new ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.new)
