# The revision a build comes from, at build time (not configure time): PTG_GIT_DESCRIBE
# (`git describe --always --dirty`) and PTG_PACKAGE_VERSION, the Debian package's version
# (PROJECT_VERSION+gREVISION, "-" as "."), which `ptgraph --version`, each host's status, the
# package and `ptgraph deploy` all name.
#
# Writes the version header, rewriting OUT only when the text changes, so that an unchanged
# tree rebuilds nothing (the package reads its version from the header, tools/cmake/Package.cmake):
#   cmake -DSOURCE_DIR=... -DTEMPLATE=version.hpp.in -DOUT=version.hpp
#         -DPROJECT_VERSION=X.Y.Z -DCMAKE_BUILD_TYPE=Release -P GitVersion.cmake
execute_process(COMMAND git -C ${SOURCE_DIR} describe --always --dirty
                OUTPUT_VARIABLE PTG_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR PTG_GIT_DESCRIBE STREQUAL "")
  set(PTG_GIT_DESCRIBE "unknown")
  set(PTG_PACKAGE_VERSION "${PROJECT_VERSION}")
else()
  string(REGEX REPLACE "[^A-Za-z0-9.+~]" "." revision "${PTG_GIT_DESCRIBE}")
  set(PTG_PACKAGE_VERSION "${PROJECT_VERSION}+g${revision}")
endif()
configure_file(${TEMPLATE} ${OUT}.new @ONLY)
file(COPY_FILE ${OUT}.new ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.new)
