#include "armcal/report/workbook.hpp"

#include <xlsxwriter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>

#include "armcal/core/error.hpp"

namespace armcal {

namespace {

// Number of UTF-8 code points in s.
std::size_t utf8Length(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

// The first `count` code points of s.
std::string utf8Prefix(const std::string& s, std::size_t count) {
  std::size_t i = 0, n = 0;
  while (i < s.size()) {
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) {
      if (n == count) break;
      ++n;
    }
    ++i;
  }
  return s.substr(0, i);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t'");
  if (a == std::string::npos) return {};
  const std::size_t b = s.find_last_not_of(" \t'");
  return s.substr(a, b - a + 1);
}

std::string numberFormat(int precision) {
  if (precision < 0) return "General";
  if (precision == 0) return "0";
  return "0." + std::string(static_cast<std::size_t>(std::min(precision, 15)), '0');
}

}  // namespace

namespace {
// At most `n` code points of `s`, ending at a word boundary when one lies in the second half (so a
// sheet name is not cut mid-word), else cut hard.
std::string wordPrefix(const std::string& s, std::size_t n) {
  std::string p = utf8Prefix(s, n);
  if (p.size() < s.size() && s[p.size()] != ' ') {
    const std::size_t space = p.rfind(' ');
    if (space != std::string::npos && space >= p.size() / 2) p.resize(space);
  }
  return trim(p);
}
}  // namespace

std::string excelSheetName(const std::string& wanted, const std::vector<std::string>& taken) {
  std::string s;
  for (char c : wanted) {
    switch (c) {
      case '[':
        s += '(';
        break;
      case ']':
        s += ')';
        break;
      case ':':
      case '\\':
      case '/':
      case '?':
      case '*':
        break;
      case '\n':
      case '\r':
      case '\t':
        s += ' ';
        break;
      default:
        s += c;
    }
  }
  // Collapse runs of spaces left by removed characters.
  std::string collapsed;
  for (char c : s) {
    if (c == ' ' && !collapsed.empty() && collapsed.back() == ' ') continue;
    collapsed += c;
  }
  std::string base = trim(collapsed);
  if (base.empty() || lower(base) == "history") base = base.empty() ? "Sheet" : base + " 1";
  auto isTaken = [&](const std::string& name) {
    const std::string l = lower(name);
    return std::any_of(taken.begin(), taken.end(), [&](const std::string& t) { return lower(t) == l; });
  };
  std::string name = wordPrefix(base, 31);
  for (int k = 2; isTaken(name); ++k) {
    const std::string suffix = " (" + std::to_string(k) + ")";
    name = wordPrefix(base, 31 - suffix.size()) + suffix;
  }
  return name;
}

Workbook& Workbook::add(const Table& table, const std::string& sheet_name) {
  names_.push_back(excelSheetName(sheet_name.empty() ? table.title() : sheet_name, names_));
  tables_.push_back(table);
  return *this;
}

void Workbook::write(const std::filesystem::path& path, Overwrite policy) const {
  writeAtomically(
      path,
      [&](const std::filesystem::path& tmp) {
        lxw_workbook* wb = workbook_new(tmp.string().c_str());
        if (!wb) throw Error(path.string() + ": libxlsxwriter could not create the workbook");
        // A fixed creation time (2000-01-01 00:00 UTC; 0 would mean "now"): the same tables give the
        // same file, byte for byte.
        lxw_doc_properties props{};
        props.created = 946684800;
        workbook_set_properties(wb, &props);
        // workbook_close frees the workbook; make sure it runs on every path.
        struct Closer {
          lxw_workbook* wb;
          bool closed = false;
          lxw_error close() {
            closed = true;
            return workbook_close(wb);
          }
          ~Closer() {
            if (!closed) workbook_close(wb);
          }
        } closer{wb};

        lxw_format* title_fmt = workbook_add_format(wb);
        format_set_bold(title_fmt);
        format_set_font_size(title_fmt, 13);
        lxw_format* header_fmt = workbook_add_format(wb);
        format_set_bold(header_fmt);
        format_set_bottom(header_fmt, LXW_BORDER_THIN);
        format_set_bg_color(header_fmt, 0xE8EEF4);
        format_set_text_wrap(header_fmt);
        lxw_format* note_fmt = workbook_add_format(wb);
        format_set_italic(note_fmt);
        format_set_font_color(note_fmt, 0x555555);

        if (tables_.empty()) {
          workbook_add_worksheet(wb, "Empty");  // a workbook needs one sheet
        }
        for (std::size_t t = 0; t < tables_.size(); ++t) {
          const Table& table = tables_[t];
          lxw_worksheet* ws = workbook_add_worksheet(wb, names_[t].c_str());
          if (!ws) throw Error(path.string() + ": libxlsxwriter rejected the sheet name '" + names_[t] + "'");
          const auto& cols = table.columns();
          std::vector<lxw_format*> num_fmt(cols.size());
          std::vector<double> width(cols.size(), 8.0);
          for (std::size_t c = 0; c < cols.size(); ++c) {
            num_fmt[c] = workbook_add_format(wb);
            format_set_num_format(num_fmt[c], numberFormat(cols[c].precision).c_str());
            width[c] = std::max(width[c], static_cast<double>(utf8Length(table.headerText(c))) + 2.0);
          }
          lxw_row_t row = 0;
          if (!table.title().empty()) {
            worksheet_write_string(ws, row, 0, table.title().c_str(), title_fmt);
            ++row;
          }
          const lxw_row_t header_row = row;
          for (std::size_t c = 0; c < cols.size(); ++c) {
            worksheet_write_string(ws, header_row, static_cast<lxw_col_t>(c), table.headerText(c).c_str(), header_fmt);
          }
          ++row;
          for (std::size_t r = 0; r < table.rows().size(); ++r, ++row) {
            for (std::size_t c = 0; c < cols.size(); ++c) {
              const Cell& cell = table.rows()[r][c];
              const auto col = static_cast<lxw_col_t>(c);
              if (const auto* s = std::get_if<std::string>(&cell)) {
                worksheet_write_string(ws, row, col, s->c_str(), nullptr);
              } else if (const auto* v = std::get_if<double>(&cell)) {
                if (std::isfinite(*v))
                  worksheet_write_number(ws, row, col, *v, num_fmt[c]);
                else
                  worksheet_write_string(ws, row, col, table.cellText(r, c).c_str(), nullptr);
              }
              width[c] = std::max(width[c], static_cast<double>(utf8Length(table.cellText(r, c))) + 2.0);
            }
          }
          if (!table.notes().empty()) ++row;
          for (const std::string& note : table.notes()) {
            worksheet_write_string(ws, row++, 0, note.c_str(), note_fmt);
          }
          for (std::size_t c = 0; c < cols.size(); ++c) {
            worksheet_set_column(ws, static_cast<lxw_col_t>(c), static_cast<lxw_col_t>(c), std::min(width[c], 60.0),
                                 nullptr);
          }
          worksheet_freeze_panes(ws, header_row + 1, 0);
        }
        const lxw_error err = closer.close();
        if (err != LXW_NO_ERROR) {
          throw Error(path.string() + ": libxlsxwriter failed: " + lxw_strerror(err));
        }
      },
      policy);
}

}  // namespace armcal
