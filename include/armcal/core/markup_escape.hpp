// armcal/core/markup_escape.hpp — text placed inside XML or HTML.
//
// The URDF writer (kinematics) and the HTML report and SVG titles (report) put user text — robot
// and joint names, table cells, captions — into markup. The four characters that could end a
// text node or an attribute are replaced by entities, the rest is kept byte for byte (UTF-8
// passes through):
//
//   out << "<joint name=\"" << armcal::escapeMarkup(name) << "\">";
#pragma once

#include <string>

namespace armcal {

/// `text` with & < > " replaced by &amp; &lt; &gt; &quot; — safe inside an XML/HTML text node and
/// a double-quoted attribute. Every other byte is copied unchanged.
std::string escapeMarkup(const std::string& text);

}  // namespace armcal
