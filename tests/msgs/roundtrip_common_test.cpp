// Round-trip properties (roundtrip_cases.hpp) for the structs of idl/common.idl.
#include "tests/msgs/roundtrip_cases.hpp"

namespace ptg::roundtrip {

INSTANTIATE_TYPED_TEST_SUITE_P(Common, RoundTrip,
                               testing::ToTestingTypes<msgs::reflect::by_file::common>::type,
                               testing::CatalogTypeName);

}  // namespace ptg::roundtrip
