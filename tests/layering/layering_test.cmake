# The layering the build enforces (tools/cmake/Layering.cmake), tested:
#   1. the dependencies between families that the build computes are those components/README.md
#      documents;
#   2. the include check refuses a core that includes graph/ or a DDS header, and an adapter that
#      includes a header of a library it does not declare, naming file, include and library;
#      and passes the same files once the dependencies are declared.
# cmake -DBUILD=<build dir> -DROOT=<source dir> -DWORK=<scratch dir> -P layering_test.cmake
cmake_minimum_required(VERSION 3.25)

# 1. The families.
file(READ ${BUILD}/layering/families.txt computed)
file(READ ${ROOT}/components/README.md readme)
string(REGEX MATCH "<!-- family dependencies -->\n```text\n([^`]*)```\n<!-- end family dependencies -->"
       found "${readme}")
if(NOT found)
  message(FATAL_ERROR "components/README.md has no family dependencies block")
endif()
set(documented "${CMAKE_MATCH_1}")
if(NOT documented STREQUAL computed)
  message(FATAL_ERROR "the families' dependencies differ from components/README.md:\n"
                      "documented:\n${documented}\nbuilt (${BUILD}/layering/families.txt):\n${computed}")
endif()

# 2. The include check on files made for it.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/components/fam/core ${WORK}/graph/model)
file(WRITE ${WORK}/components/fam/core/algo.hpp "#pragma once\n")
file(WRITE ${WORK}/components/fam/core/algo.cpp
     "#include \"components/fam/core/algo.hpp\"\n#include <vector>\n#include \"graph/model/doc.hpp\"\n#include <fastdds/dds/core/Entity.hpp>\n")
file(WRITE ${WORK}/graph/model/doc.hpp "#pragma once\n")
file(WRITE ${WORK}/components/fam/adapter.cpp "#include \"components/fam/core/algo.hpp\"\n")
string(CONCAT common "set(PTG_EXTERNAL \"fastdds/=fastdds\")\n"
           "set(PTG_OWNER_components_fam_core_algo_hpp fam_core)\n"
           "set(PTG_OWNER_graph_model_doc_hpp graph_model)\n"
           "list(APPEND PTG_TARGETS fam_core)\n"
           "set(PTG_FILES_fam_core \"${WORK}/components/fam/core/algo.cpp;${WORK}/components/fam/core/algo.hpp\")\n"
           "list(APPEND PTG_TARGETS fam_adapter)\n"
           "set(PTG_FILES_fam_adapter \"${WORK}/components/fam/adapter.cpp\")\n")
file(WRITE ${WORK}/undeclared.cmake "${common}set(PTG_ALLOWED_fam_core fam_core)\nset(PTG_ALLOWED_fam_adapter fam_adapter)\n")
file(WRITE ${WORK}/declared.cmake "${common}set(PTG_ALLOWED_fam_core \"fam_core;graph_model;ptg_dep_fastdds\")\nset(PTG_ALLOWED_fam_adapter \"fam_adapter;fam_core\")\n")
set(check ${ROOT}/tools/cmake/check_layering.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} -DMANIFEST=${WORK}/undeclared.cmake -DROOT=${WORK} -P ${check}
                RESULT_VARIABLE status ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(status EQUAL 0)
  message(FATAL_ERROR "the check passed a core that includes graph/ and Fast DDS undeclared")
endif()
foreach(expected
    "3 include(s) reach past"
    "components/fam/core/algo.cpp: includes \"graph/model/doc.hpp\" of graph_model, which fam_core does not depend on"
    "components/fam/core/algo.cpp: includes <fastdds/dds/core/Entity.hpp> of ptg::dep::fastdds, which fam_core does not link"
    "components/fam/adapter.cpp: includes \"components/fam/core/algo.hpp\" of fam_core, which fam_adapter does not depend on")
  string(FIND "${err}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the check's report lacks '${expected}':\n${err}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -DMANIFEST=${WORK}/declared.cmake -DROOT=${WORK} -P ${check}
                RESULT_VARIABLE status ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the check refused declared dependencies:\n${err}")
endif()
file(REMOVE_RECURSE ${WORK})
message(STATUS "layering: families as documented; undeclared includes refused, declared ones passed")
