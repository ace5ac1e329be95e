// Round-trip properties (roundtrip_cases.hpp) for the structs of idl/sensors.idl.
#include "tests/msgs/roundtrip_cases.hpp"

namespace ptg::roundtrip {

INSTANTIATE_TYPED_TEST_SUITE_P(Sensors, RoundTrip,
                               testing::ToTestingTypes<msgs::reflect::by_file::sensors>::type,
                               testing::CatalogTypeName);

}  // namespace ptg::roundtrip
