# The message catalog. Code is generated at build time into ${PTG_GENERATED_DIR}/idl/:
#   fastdds/   fastddsgen: C++ types + CDR (ptg_msgs), PubSubTypes (ptg_msgs_pubsub, graph only)
#   cyclone/   idlc -l c: C types for Cyclone-based tools and the interop tests
#   reflect.hpp, pubsub_traits.hpp   ptg_reflect_gen: field lists and type lists of the catalog
set(PTG_IDL_NAMES common sensors perception system plain)

set(fast_dir ${PTG_GENERATED_DIR}/idl/fastdds)
set(cyclone_dir ${PTG_GENERATED_DIR}/idl/cyclone)
set(idl_files)
set(fast_types_src)
set(fast_pubsub_src)
set(fast_outputs)
set(cyclone_src)
foreach(n IN LISTS PTG_IDL_NAMES)
  list(APPEND idl_files ${CMAKE_CURRENT_SOURCE_DIR}/${n}.idl)
  list(APPEND fast_types_src ${fast_dir}/${n}.cxx)
  list(APPEND fast_pubsub_src ${fast_dir}/${n}PubSubTypes.cxx)
  list(APPEND fast_outputs ${fast_dir}/${n}.h ${fast_dir}/${n}.cxx ${fast_dir}/${n}PubSubTypes.h
       ${fast_dir}/${n}PubSubTypes.cxx)
  list(APPEND cyclone_src ${cyclone_dir}/${n}.c)
endforeach()

# No -typeobject: Cyclone refuses readers' TYPE_INFORMATION when it is present.
add_custom_command(
  OUTPUT ${fast_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${fast_dir}
  COMMAND ${PTG_FASTDDSGEN} -replace -d ${fast_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_files}
          > ${fast_dir}/fastddsgen.log
  DEPENDS ${idl_files}
  COMMENT "fastddsgen: C++ types for ${PTG_IDL_NAMES}"
  VERBATIM)

set(cyclone_outputs)
foreach(n IN LISTS PTG_IDL_NAMES)
  list(APPEND cyclone_outputs ${cyclone_dir}/${n}.c ${cyclone_dir}/${n}.h)
  add_custom_command(
    OUTPUT ${cyclone_dir}/${n}.c ${cyclone_dir}/${n}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_dir}
    COMMAND ${PTG_IDLC} -l c -x final -I ${CMAKE_CURRENT_SOURCE_DIR} -o ${cyclone_dir}
            ${CMAKE_CURRENT_SOURCE_DIR}/${n}.idl
    DEPENDS ${idl_files}
    COMMENT "idlc: C types for ${n}.idl"
    VERBATIM)
endforeach()

ptg_executable(ptg_reflect_gen SOURCES codegen/ptg_reflect_gen.cpp)
add_custom_command(
  OUTPUT ${PTG_GENERATED_DIR}/idl/reflect.hpp ${PTG_GENERATED_DIR}/idl/pubsub_traits.hpp
         ${PTG_GENERATED_DIR}/idl/cyclone_catalog.c
  COMMAND ptg_reflect_gen ${PTG_GENERATED_DIR}/idl "idl/fastdds/" ${idl_files}
  DEPENDS ptg_reflect_gen ${idl_files}
  COMMENT "ptg_reflect_gen: field lists of the catalog"
  VERBATIM)

# ptg_msgs: the catalog's C++ types, CDR serialisation, reflection, header stamping, printer and
# sizes. No DDS entity, no OpenCV, no PCL.
add_library(ptg_msgs_types STATIC ${fast_types_src} ${PTG_GENERATED_DIR}/idl/reflect.hpp)
target_include_directories(ptg_msgs_types SYSTEM PUBLIC ${PTG_GENERATED_DIR})
target_link_libraries(ptg_msgs_types PUBLIC ptg::dep::fastcdr)
# The IDL text itself, for recordings' schemas (OMG IDL in MCAP).
add_custom_command(
  OUTPUT ${PTG_GENERATED_DIR}/idl/catalog_idl.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${PTG_GENERATED_DIR}/idl/catalog_idl.cpp "-DFILES=${idl_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/codegen/embed_idl.cmake
  DEPENDS ${idl_files} ${CMAKE_CURRENT_SOURCE_DIR}/codegen/embed_idl.cmake
  COMMENT "embedding the catalog's IDL text"
  VERBATIM)
ptg_library(ptg_msgs SOURCES msgs/print.cpp msgs/serialize.cpp msgs/schema.cpp msgs/value.cpp
            ${PTG_GENERATED_DIR}/idl/catalog_idl.cpp
            HEADERS msgs/bounds.hpp msgs/escape.hpp msgs/geometry.hpp msgs/header.hpp
                    msgs/traits.hpp
            DEPS ptg_msgs_types ptg::dep::eigen)

# PubSubTypes: what DDS needs to register a type. Only graph/ links it.
add_library(ptg_msgs_pubsub STATIC ${fast_pubsub_src} ${PTG_GENERATED_DIR}/idl/pubsub_traits.hpp)
target_link_libraries(ptg_msgs_pubsub PUBLIC ptg_msgs ptg::dep::fastdds)

# Conversions to OpenCV and PCL/Eigen, separate so that a component links only what it uses.
ptg_library(ptg_msgs_cv SOURCES msgs/cv.cpp DEPS ptg_msgs ptg::dep::opencv)
ptg_library(ptg_msgs_pcl SOURCES msgs/pcl.cpp DEPS ptg_msgs ptg::dep::eigen
            PRIVATE_DEPS ptg::dep::pcl)

# C types for Cyclone DDS (interop tests, the spy), and every type's descriptor by name.
add_library(ptg_msgs_cyclone STATIC ${cyclone_src} ${PTG_GENERATED_DIR}/idl/cyclone_catalog.c)
set_source_files_properties(${PTG_GENERATED_DIR}/idl/cyclone_catalog.c PROPERTIES
                            OBJECT_DEPENDS "${cyclone_outputs}")
target_include_directories(ptg_msgs_cyclone SYSTEM PUBLIC ${PTG_GENERATED_DIR})
target_include_directories(ptg_msgs_cyclone PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptg_msgs_cyclone PUBLIC ptg::dep::cyclonedds)
