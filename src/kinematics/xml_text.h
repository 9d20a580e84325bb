// The text of an XML file (URDF, SRDF) from outside, through the input gate and checked
// for a shape no robot description has (nesting deeper than 32 levels, more than 200,000
// elements), which would exhaust TinyXML's recursion. Throws InputError naming the file
// and line.
#pragma once

#include <string>

namespace binpick::kinematics_internal {

std::string read_xml_text(const std::string& path);

}  // namespace binpick::kinematics_internal
