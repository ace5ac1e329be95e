/* Every struct of the catalog with its idlc topic descriptor (Cyclone DDS's C API), by DDS type
   name ("ptg::msg::Detections"). Generated at build time by ptg_reflect_gen. */
#ifndef PTG_IDL_MSGS_CYCLONE_CATALOG_H
#define PTG_IDL_MSGS_CYCLONE_CATALOG_H

#include <stddef.h>

/* Cyclone's descriptor, declared only: this header stays free of DDS headers (only graph/
   talks to DDS); what reads a descriptor includes <dds/dds.h>. */
struct dds_topic_descriptor;

#ifdef __cplusplus
extern "C" {
#endif

struct ptg_cyclone_type {
  const char* name;
  const struct dds_topic_descriptor* descriptor;
};

extern const struct ptg_cyclone_type ptg_cyclone_catalog[];
extern const size_t ptg_cyclone_catalog_size;

#ifdef __cplusplus
}
#endif

#endif
