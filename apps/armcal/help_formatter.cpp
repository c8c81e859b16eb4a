#include "help_formatter.hpp"

#include <sstream>

#include "armcal/report/table.hpp"

namespace armcal::cli {
namespace {

/// `text` wrapped to the columns right of a name column of `name_width`.
std::string wrapDescription(const std::string& text, std::size_t name_width) {
  const std::size_t width = kConsoleColumns > name_width + 20 ? kConsoleColumns - name_width : 20;
  return wrapText(text, width);
}

}  // namespace

std::string HelpFormatter::make_option_desc(const CLI::Option* opt) const {
  return wrapDescription(CLI::Formatter::make_option_desc(opt), get_column_width());
}

std::string HelpFormatter::make_subcommand(const CLI::App* sub) const {
  std::ostringstream out;
  CLI::detail::format_help(out, sub->get_display_name(true),
                           wrapDescription(sub->get_description(), get_column_width()), get_column_width());
  return out.str();
}

}  // namespace armcal::cli
