ptg_test(msgs_roundtrip_test
         SOURCES roundtrip_common_test.cpp roundtrip_sensors_test.cpp roundtrip_perception_test.cpp
                 roundtrip_system_test.cpp roundtrip_plain_test.cpp roundtrip_bounds_test.cpp
         DEPS ptg_msgs ptg_msgs_pubsub ptg_test_support LABELS "msgs;sanitize" TIMEOUT 600 FASTDDS)
ptg_test(msgs_print_test SOURCES print_test.cpp DEPS ptg_msgs ptg_test_support
         LABELS "msgs;sanitize")
ptg_test(msgs_cv_test SOURCES cv_test.cpp DEPS ptg_msgs_cv LABELS "msgs;sanitize")
ptg_test(msgs_pcl_test SOURCES pcl_test.cpp DEPS ptg_msgs_pcl ptg::dep::pcl LABELS "msgs")
