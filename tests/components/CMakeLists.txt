ptg_test(components_util_core_test SOURCES util_core_test.cpp DEPS ptg_util_core
         LABELS "components;sanitize")
