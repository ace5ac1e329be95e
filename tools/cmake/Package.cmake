# What `cmake --install` and the Debian package (tools/package: CPack DEB) hold: the four tools,
# their man pages made from their --help pages, the example configs, the systemd template unit
# and the docs. The components are linked into ptgraph (`ptgraph components` lists them).
include(GNUInstallDirs)

set(PTG_PACKAGE_TOOLS ptgraph ptsim pteval ptfloor)
install(TARGETS ${PTG_PACKAGE_TOOLS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# man pages: `TOOL --help` through tools/cmake/help_to_man.awk, gzip -9n as Debian ships them.
set(man_dir ${PROJECT_BINARY_DIR}/man)
set(man_pages "")
foreach(tool IN LISTS PTG_PACKAGE_TOOLS)
  set(page ${man_dir}/${tool}.1.gz)
  add_custom_command(
    OUTPUT ${page}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${man_dir}
    COMMAND sh -c "set -e; \"$1\" --help > \"$3.txt\"; awk -v tool=$2 -v section=1 -v version=$4 -f \"$5\" \"$3.txt\" | gzip -9n > \"$3\"; rm -f \"$3.txt\""
            help_to_man $<TARGET_FILE:${tool}> ${tool} ${page} ${PROJECT_VERSION}
            ${PROJECT_SOURCE_DIR}/tools/cmake/help_to_man.awk
    DEPENDS ${tool} ${PROJECT_SOURCE_DIR}/tools/cmake/help_to_man.awk
    COMMENT "man page ${tool}.1" VERBATIM)
  list(APPEND man_pages ${page})
endforeach()
add_custom_target(man_pages ALL DEPENDS ${man_pages})
install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# Example configs, as the repository lays them out: graphs name their scenarios, zones and cube
# models as configs/..., relative to the directory ptgraph runs in (/usr/share/ptgraph).
install(DIRECTORY configs DESTINATION ${CMAKE_INSTALL_DATADIR}/ptgraph
        PATTERN configs/invalid EXCLUDE)
install(FILES deploy/inventory.example.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/ptgraph/deploy)
# Debian 12 keeps units under /lib (merged with /usr/lib on usrmerge systems).
install(FILES deploy/systemd/ptgraph@.service DESTINATION /lib/systemd/system)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES deploy/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME README.deploy.md)
install(FILES deploy/debian/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ptgraph)
set(CPACK_PACKAGE_VENDOR "ptgraph")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "distributed dataflow graph tracking people and robots")
# CPack puts the summary first and indents these lines itself; a blank line parts paragraphs.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "ptgraph tracks people and robots in shared human-robot workspaces with many
depth, ToF and colour cameras on several computers. Typed components (people
detectors, a ToF propagator, marker fusion, a multi-camera tracker, flow
counting) exchange IDL messages over DDS; a YAML graph file places each
component on a host, so that images and point clouds stay on their camera's
machine.

This package holds ptgraph (validate, plan, run, status, spy), ptsim, pteval
and ptfloor, their manuals, example graphs and the ptgraph@.service unit.")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "ptgraph maintainers <ptgraph@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# Run-time dependencies from the linked libraries (dpkg-shlibdeps), plus what the maintainer
# scripts call.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "chrony")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "graphviz")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/deploy/debian/postinst ${PROJECT_SOURCE_DIR}/deploy/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGE_CONTACT "ptgraph maintainers <ptgraph@localhost>")
# The package's version is the one the binaries were built with (the version header's), read
# when cpack runs, so that a tree changed since the build cannot rename the package.
set(CPACK_PROJECT_CONFIG_FILE ${PROJECT_BINARY_DIR}/CPackVersion.cmake)
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/CPackVersion.cmake CONTENT [[
file(STRINGS "@PTG_GENERATED_DIR@/tools/ptgraph/version.hpp" line REGEX "kPackageVersion = ")
string(REGEX REPLACE ".*kPackageVersion = \"([^\"]*)\".*" "\\1" version "${line}")
if(version STREQUAL "")
  message(FATAL_ERROR "no kPackageVersion in the version header: build ptgraph first")
endif()
set(CPACK_DEBIAN_PACKAGE_VERSION "${version}")
]] @ONLY)
include(CPack)
