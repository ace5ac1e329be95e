# components/: the component API (contracts, registry) and every component family's adapters.
ptg_library(ptg_component_api SOURCES api/contract.cpp api/registry.cpp api/component.cpp
  DEPS ptg_msgs ptg::dep::eigen)
ptg_library(ptg_util_core SOURCES util/core/probe_check.cpp util/core/test_pattern.cpp)

# Every adapter, in one library. Link it with $<LINK_LIBRARY:WHOLE_ARCHIVE,ptg_components>:
# adapters are reached only through their static registrations, which a plain static link drops.
ptg_library(ptg_components
  SOURCES sim/sim_components.cpp detector/detector_components.cpp
          fusion/fusion_components.cpp tof/tof_components.cpp marker/marker_components.cpp
          tracker/tracker_components.cpp counter/counter_components.cpp
          safety/safety_components.cpp util/util_components.cpp
  DEPS ptg_component_api ptg_util_core)
