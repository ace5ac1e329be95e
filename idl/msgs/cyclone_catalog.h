/* Every struct of the catalog with its idlc topic descriptor (Cyclone DDS's C API), by DDS type
   name ("ptg::msg::Detections"). Generated at build time by ptg_reflect_gen. */
#ifndef PTG_IDL_MSGS_CYCLONE_CATALOG_H
#define PTG_IDL_MSGS_CYCLONE_CATALOG_H

#include <stddef.h>

#include <dds/dds.h>

#ifdef __cplusplus
extern "C" {
#endif

struct ptg_cyclone_type {
  const char* name;
  const dds_topic_descriptor_t* descriptor;
};

extern const struct ptg_cyclone_type ptg_cyclone_catalog[];
extern const size_t ptg_cyclone_catalog_size;

#ifdef __cplusplus
}
#endif

#endif
