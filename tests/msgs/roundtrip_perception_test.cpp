// Round-trip properties (roundtrip_cases.hpp) for the structs of idl/perception.idl.
#include "tests/msgs/roundtrip_cases.hpp"

namespace ptg::roundtrip {

INSTANTIATE_TYPED_TEST_SUITE_P(Perception, RoundTrip,
                               testing::ToTestingTypes<msgs::reflect::by_file::perception>::type,
                               testing::CatalogTypeName);

}  // namespace ptg::roundtrip
