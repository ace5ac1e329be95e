// The catalog as an OMG IDL schema, for files that must be readable without ptgraph: MCAP
// recordings carry it with schema encoding "omgidl" and message encoding "cdr", so that standard
// robotics viewers decode the messages.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ptg::msgs {

// Every .idl file of the catalog: (file name, text), common.idl first.
const std::vector<std::pair<std::string_view, std::string_view>>& catalog_idl_files();

// One self-contained IDL text with every type of the catalog: the files in dependency order,
// without their preprocessor lines (#include, include guards), which IDL schema parsers of
// viewers do not resolve.
const std::string& catalog_idl_schema();

// "ptg::msg::DepthImage" for "DepthImage": the schema name of a topic type.
std::string schema_name(std::string_view short_type_name);

}  // namespace ptg::msgs
