// Text made safe for the HTML pages the command line writes (report.html, campaign.html).
#pragma once

#include <string>
#include <string_view>

namespace aerie::cli {

// `s` with &, <, >, " and ' replaced by their character references, so that it can stand in
// HTML text and in a quoted attribute value. Bytes are copied as they are otherwise (UTF-8 stays
// UTF-8).
std::string html_escape(std::string_view s);

}  // namespace aerie::cli
