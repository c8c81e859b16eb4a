#include "armcal/calibration/pattern_spec.hpp"

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

namespace {

/// The fields by name, each once, all known to the type; `type` removed.
class FieldReader {
 public:
  FieldReader(const PatternFields& fields, const std::string& where) : fields_(fields), where_(where) {}

  void checkKnown(const std::vector<std::string>& known) const {
    std::set<std::string> seen;
    for (const auto& [k, v] : fields_) {
      if (!seen.insert(k).second) throw InputError(where_ + ": field '" + k + "' given twice");
      bool ok = k == "type";
      for (const auto& n : known) ok = ok || k == n;
      if (ok) continue;
      std::string list = "type";
      for (const auto& n : known) list += ", " + n;
      throw InputError(where_ + ": unknown field '" + k + "' (expected one of: " + list + ")");
    }
  }
  std::string text(const std::string& key) const {
    for (const auto& [k, v] : fields_)
      if (k == key) return v;
    throw InputError(where_ + ": missing field '" + key + "'");
  }
  int integer(const std::string& key) const {
    const std::string v = text(key);
    char* end = nullptr;
    const long n = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || n < -1000000 || n > 1000000) {
      throw InputError(where_ + ": field '" + key + "': expected an integer, got '" + v + "'");
    }
    return static_cast<int>(n);
  }
  double number(const std::string& key) const {
    const std::string v = text(key);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x)) {
      throw InputError(where_ + ": field '" + key + "': expected a finite number (metres), got '" + v + "'");
    }
    return x;
  }

 private:
  const PatternFields& fields_;
  const std::string& where_;
};

/// The shortest of 15–17 significant digits that reads back as `v`.
std::string exact(double v) {
  std::string out;
  for (int digits = 15; digits <= 17; ++digits) {
    std::ostringstream s;
    s.precision(digits);
    s << v;
    out = s.str();
    if (std::strtod(out.c_str(), nullptr) == v) break;
  }
  return out;
}

}  // namespace

CalibrationPattern patternFromFields(const PatternFields& fields, const std::string& where) {
  const FieldReader f(fields, where);
  const std::string type = f.text("type");
  CalibrationPattern p;
  if (type == "chessboard") {
    f.checkKnown({"cols", "rows", "square"});
    p = CalibrationPattern::chessboard(f.integer("cols"), f.integer("rows"), f.number("square"));
  } else if (type == "charuco") {
    f.checkKnown({"squares_x", "squares_y", "square", "marker", "dictionary"});
    const std::string dict = f.text("dictionary");
    cv::Ptr<cv::aruco::Dictionary> d;
    try {
      d = loadDictionary(dict);
    } catch (const InputError& e) {
      throw InputError(where + ": field 'dictionary': " + e.what());
    }
    p = CalibrationPattern::charuco(f.integer("squares_x"), f.integer("squares_y"), f.number("square"),
                                    f.number("marker"), d, dict);
  } else {
    throw InputError(where + ": field 'type': expected 'chessboard' or 'charuco', got '" + type + "'");
  }
  p.validate(where);
  return p;
}

CalibrationPattern parsePatternSpec(const std::string& spec, const std::string& where) {
  const std::string w = where + " '" + spec + "'";
  const auto colon = spec.find(':');
  if (colon == std::string::npos || colon == 0) {
    throw InputError(w +
                     ": expected 'chessboard:cols=..,rows=..,square=..' or 'charuco:squares_x=..,squares_y=..,"
                     "square=..,marker=..,dictionary=..'");
  }
  PatternFields fields{{"type", spec.substr(0, colon)}};
  std::istringstream items(spec.substr(colon + 1));
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError(w + ": expected name=value, got '" + item + "'");
    fields.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return patternFromFields(fields, w);
}

PatternFields patternFields(const CalibrationPattern& p) {
  if (p.kind == PatternKind::kChessboard) {
    return {{"type", "chessboard"},
            {"cols", std::to_string(p.cols)},
            {"rows", std::to_string(p.rows)},
            {"square", exact(p.square)}};
  }
  return {{"type", "charuco"},
          {"squares_x", std::to_string(p.squares_x)},
          {"squares_y", std::to_string(p.squares_y)},
          {"square", exact(p.square)},
          {"marker", exact(p.marker)},
          {"dictionary", p.dictionary_name}};
}

std::string patternSpec(const CalibrationPattern& p) {
  const PatternFields f = patternFields(p);
  std::string s = f[0].second + ":";
  for (std::size_t i = 1; i < f.size(); ++i) s += (i > 1 ? "," : "") + f[i].first + "=" + f[i].second;
  return s;
}

}  // namespace armcal
