// Round-trip properties (roundtrip_cases.hpp) for the structs of idl/plain.idl.
#include "tests/msgs/roundtrip_cases.hpp"

namespace ptg::roundtrip {

INSTANTIATE_TYPED_TEST_SUITE_P(Plain, RoundTrip,
                               testing::ToTestingTypes<msgs::reflect::by_file::plain>::type,
                               testing::CatalogTypeName);

}  // namespace ptg::roundtrip
