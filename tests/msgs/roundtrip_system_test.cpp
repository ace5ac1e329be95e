// Round-trip properties (roundtrip_cases.hpp) for the structs of idl/system.idl.
#include "tests/msgs/roundtrip_cases.hpp"

namespace ptg::roundtrip {

INSTANTIATE_TYPED_TEST_SUITE_P(System, RoundTrip,
                               testing::ToTestingTypes<msgs::reflect::by_file::system>::type,
                               testing::CatalogTypeName);

}  // namespace ptg::roundtrip
