#include "zmpc/io/problem_json.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "zmpc/io/text.hpp"
#include "zmpc/model/kkt.hpp"

namespace zmpc {
namespace {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------
// The schema: what each object may hold and what each array holds (docs/io.md).

enum class Kind {
  root, weights, initial, preview, sample, vec2, bounds, number, number_or_null,
  footsteps, footstep, shares, share  // the optional footstep variables (Sec. IV-C)
};

struct Field {
  const char* key;
  Kind kind;
};

constexpr Field kRootFields[] = {{"weights", Kind::weights},
                                 {"initial_state", Kind::initial},
                                 {"preview", Kind::preview},
                                 {"footsteps", Kind::footsteps}};
constexpr Field kWeightFields[] = {{"zmp", Kind::number},
                                   {"velocity", Kind::number},
                                   {"acceleration", Kind::number},
                                   {"jerk", Kind::number}};
constexpr Field kInitialFields[] = {{"h", Kind::number},
                                    {"zmp", Kind::vec2},
                                    {"com", Kind::vec2},
                                    {"velocity", Kind::vec2},
                                    {"acceleration", Kind::vec2}};
constexpr Field kSampleFields[] = {{"T", Kind::number},       {"h", Kind::number},
                                   {"theta", Kind::number},   {"zmp_ref", Kind::vec2},
                                   {"zmp_min", Kind::bounds}, {"zmp_max", Kind::bounds},
                                   {"footsteps", Kind::shares}};
constexpr Field kFootstepFields[] = {{"weight", Kind::number},
                                     {"theta", Kind::number},
                                     {"shift_min", Kind::bounds},
                                     {"shift_max", Kind::bounds}};
constexpr Field kShareFields[] = {{"index", Kind::number}, {"share", Kind::number}};

struct Fields {
  const Field* begin = nullptr;
  const Field* end = nullptr;
};

Fields fields_of(Kind kind) {
  switch (kind) {
    case Kind::root: return {std::begin(kRootFields), std::end(kRootFields)};
    case Kind::weights: return {std::begin(kWeightFields), std::end(kWeightFields)};
    case Kind::initial: return {std::begin(kInitialFields), std::end(kInitialFields)};
    case Kind::sample: return {std::begin(kSampleFields), std::end(kSampleFields)};
    case Kind::footstep: return {std::begin(kFootstepFields), std::end(kFootstepFields)};
    case Kind::share: return {std::begin(kShareFields), std::end(kShareFields)};
    default: return {};
  }
}

bool is_object_kind(Kind k) {
  return k == Kind::root || k == Kind::weights || k == Kind::initial || k == Kind::sample ||
         k == Kind::footstep || k == Kind::share;
}
bool is_array_kind(Kind k) {
  return k == Kind::preview || k == Kind::vec2 || k == Kind::bounds || k == Kind::footsteps ||
         k == Kind::shares;
}

Kind element_kind(Kind array_kind) {
  switch (array_kind) {
    case Kind::preview: return Kind::sample;
    case Kind::bounds: return Kind::number_or_null;
    case Kind::footsteps: return Kind::footstep;
    case Kind::shares: return Kind::share;
    default: return Kind::number;
  }
}

std::string expected(Kind kind) {
  switch (kind) {
    case Kind::root:
    case Kind::weights:
    case Kind::initial: return "an object";
    case Kind::sample: return "an object (one preview sample)";
    case Kind::preview: return "an array of samples";
    case Kind::vec2: return "an array of 2 numbers";
    case Kind::bounds: return "an array of 2 numbers or nulls (null: unbounded)";
    case Kind::number: return "a number";
    case Kind::number_or_null: return "a number or null (unbounded)";
    case Kind::footsteps: return "an array of footstep variables";
    case Kind::footstep: return "an object (one footstep variable)";
    case Kind::shares: return "an array of at most 2 footstep shares";
    case Kind::share: return "an object (one footstep share)";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------
// Message pieces. Everything that comes from the input is escaped and shortened, so that a
// message is always one short line.

std::string shorten(std::string s, std::size_t max = 40) {
  if (s.size() > max) s = s.substr(0, max - 4) + "...";
  return s;
}

/// A double as the shortest text that reads back to it; inf and nan spelled out.
std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return json(v).dump();
}

/// What a JSON value is, for "expected X, got Y".
std::string describe(const json& v) {
  switch (v.type()) {
    case json::value_t::object: return "an object";
    case json::value_t::array: {
      const std::size_t n = v.size();
      return "an array of " + std::to_string(n) + (n == 1 ? " element" : " elements");
    }
    case json::value_t::string: return shorten(v.dump(-1, ' ', true));
    case json::value_t::number_float: return format_number(v.get<double>());
    default: return v.dump();
  }
}

/// A key as it appears in a path: bare if it is a plain identifier, else quoted.
std::string key_text(const std::string& key) {
  bool plain = !key.empty() && key.size() <= 40;
  for (const char c : key)
    plain = plain && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                      (c >= '0' && c <= '9') || c == '_');
  return plain ? key : shorten(json(key).dump(-1, ' ', true));
}

std::string append_key(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// Vector elements are named .x/.y, as in check_problem(); other indices [i].
std::string append_index(const std::string& path, Kind array_kind, std::size_t i) {
  if ((array_kind == Kind::vec2 || array_kind == Kind::bounds) && i < 2)
    return append_key(path, i == 0 ? "x" : "y");
  return path + "[" + std::to_string(i) + "]";
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument((path.empty() ? std::string("top level") : path) + ": " + what);
}

// ---------------------------------------------------------------------------------------
// Parse-time checks, in the parser's callback: unknown and duplicate keys, containers where
// the schema has none, and array lengths. They keep the document the size of a valid
// problem whatever the input (no deep nesting, no huge arrays), and they know the position
// of a parse error in the document.

class Tracker {
 public:
  Tracker(int max_samples, int max_footsteps)
      : max_samples_(static_cast<std::size_t>(max_samples < 0 ? 0 : max_samples)),
        max_footsteps_(static_cast<std::size_t>(max_footsteps < 0 ? 0 : max_footsteps)) {}

  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: start_element(true); break;
      case json::parse_event_t::array_start: start_element(false); break;
      case json::parse_event_t::value: element_kind_here(); break;
      case json::parse_event_t::key: key(parsed.get_ref<const std::string&>()); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end: stack_.pop_back(); break;
    }
    return true;
  }

  /// The path of the element being parsed (for parse errors): for the innermost container,
  /// the element that comes next.
  std::string position() const { return path(stack_.size(), true); }

 private:
  struct Frame {
    explicit Frame(Kind k) : kind(k) {}
    Kind kind;
    std::size_t count = 0;    // elements so far (arrays)
    std::string key;          // the current key (objects)
    Kind value_kind = Kind::number;
    std::uint32_t seen = 0;   // the keys seen so far, one bit per schema field
  };

  std::string path(std::size_t depth, bool pending) const {
    std::string p;
    for (std::size_t i = 0; i < depth; ++i) {
      const Frame& f = stack_[i];
      if (is_array_kind(f.kind)) {
        const bool last = i + 1 == depth;
        if (last && pending)
          p = append_index(p, f.kind, f.count);
        else if (f.count > 0)
          p = append_index(p, f.kind, f.count - 1);
      } else if (!f.key.empty() || i + 1 < depth) {
        p = append_key(p, key_text(f.key));
      }
    }
    return p;
  }

  /// Counts a new element of the innermost container and returns its schema kind.
  Kind element_kind_here() {
    if (stack_.empty()) return Kind::root;
    Frame& f = stack_.back();
    if (!is_array_kind(f.kind)) return f.value_kind;
    ++f.count;
    if (f.kind == Kind::preview && f.count > max_samples_)
      fail(path(stack_.size() - 1, false),
           "more than " + std::to_string(max_samples_) + " samples (max_samples)");
    if (f.kind == Kind::footsteps && f.count > max_footsteps_)
      fail(path(stack_.size() - 1, false),
           "more than " + std::to_string(max_footsteps_) + " footsteps (max_footsteps)");
    if (f.kind != Kind::preview && f.kind != Kind::footsteps && f.count > 2)
      fail(path(stack_.size() - 1, false),
           "expected " + expected(f.kind) + ", got an array of more than 2 elements");
    return element_kind(f.kind);
  }

  void start_element(bool object) {
    const Kind kind = element_kind_here();
    const std::string got = object ? "an object" : "an array";
    if (object ? !is_object_kind(kind) : !is_array_kind(kind))
      fail(path(stack_.size(), false), "expected " + expected(kind) + ", got " + got);
    stack_.emplace_back(kind);
  }

  void key(const std::string& k) {
    Frame& f = stack_.back();
    f.key = k;
    const Fields fields = fields_of(f.kind);
    for (const Field* it = fields.begin; it != fields.end; ++it) {
      if (k != it->key) continue;
      const std::uint32_t bit = 1u << (it - fields.begin);
      if (f.seen & bit) fail(path(stack_.size(), false), "duplicate key");
      f.seen |= bit;
      f.value_kind = it->kind;
      return;
    }
    std::string allowed;
    for (const Field* it = fields.begin; it != fields.end; ++it)
      allowed += (allowed.empty() ? "" : ", ") + std::string(it->key);
    fail(path(stack_.size(), false), "unknown key (expected one of: " + allowed + ")");
  }

  std::size_t max_samples_, max_footsteps_;
  std::vector<Frame> stack_;
};

/// Input quoted by nlohmann's messages ("last read: '...'") holds the raw bytes: shortened to
/// `max` without cutting a character, then escaped (printable_text), so that the message is
/// valid UTF-8 on one line (the Python bindings need valid UTF-8 to make a str of it).
std::string quoted_input(const std::string& s, std::size_t max) {
  return printable_text(shortened_text(s, max));
}

/// "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ..."
/// becomes "invalid JSON at line 3, column 5 (near FIELD): syntax error ...".
std::string parse_error_message(const json::parse_error& e, const std::string& where) {
  std::string what = e.what();
  const std::string marker = "parse error ";
  const std::size_t at = what.find(marker);
  if (at != std::string::npos) what = what.substr(at + marker.size());
  // nlohmann names the position first ("at line L, column C: ..."); insert the field.
  const std::size_t colon = what.find(": ");
  if (!where.empty() && colon != std::string::npos && what.compare(0, 3, "at ") == 0)
    what = what.substr(0, colon) + " (near " + where + ")" + what.substr(colon);
  else if (!where.empty())
    what = "(near " + where + "): " + what;
  // The "last read" excerpt may be long: keep the line short; its bytes escaped.
  return "invalid JSON " + quoted_input(what, 300);
}

// ---------------------------------------------------------------------------------------
// The document, already shaped by the Tracker, into a Problem. Paths are built only when a
// check fails.

struct Where {
  const Where* parent = nullptr;
  const char* key = nullptr;  // nullptr: an array element
  std::size_t index = 0;

  std::string str() const {
    const std::string p = parent ? parent->str() : std::string();
    if (key) return append_key(p, key);
    return parent ? append_index(p, Kind::preview, index) : p;
  }
};

const json& member(const json& object, const char* key, const Where& where) {
  const auto it = object.find(key);
  if (it == object.end()) fail(Where{&where, key}.str(), "required key is missing");
  return *it;
}

double number(const json& v, const Where& where, double null_value = NAN) {
  if (v.is_null() && !std::isnan(null_value)) return null_value;
  if (!v.is_number())
    fail(where.str(), "expected " + expected(std::isnan(null_value) ? Kind::number
                                                                     : Kind::number_or_null) +
                          ", got " + describe(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(where.str() + " = " + format_number(d), "must be finite");
  return d;
}

Vector2 vector2(const json& v, const Where& where, Kind kind = Kind::vec2,
                double null_value = NAN) {
  if (!v.is_array() || v.size() != 2)
    fail(where.str(), "expected " + expected(kind) + ", got " + describe(v));
  return {number(v[0], Where{&where, "x"}, null_value),
          number(v[1], Where{&where, "y"}, null_value)};
}

const json& object(const json& v, const Where& where, Kind kind) {
  if (!v.is_object()) fail(where.str(), "expected " + expected(kind) + ", got " + describe(v));
  return v;
}

/// An integer-valued number (a footstep index), within [-1, max_index].
int index_number(const json& v, const Where& where) {
  const double d = number(v, where);
  if (d != std::floor(d) || d < -1.0 || d > 1e9)
    fail(where.str() + " = " + format_number(d), "must be an integer (a footstep index)");
  return static_cast<int>(d);
}

Problem problem_from_document(const json& doc) {
  const Where top;
  object(doc, top, Kind::root);
  Problem p;

  const Where w{&top, "weights"};
  const json& weights = object(member(doc, "weights", top), w, Kind::weights);
  p.weights.zmp = number(member(weights, "zmp", w), Where{&w, "zmp"});
  p.weights.velocity = number(member(weights, "velocity", w), Where{&w, "velocity"});
  p.weights.acceleration =
      number(member(weights, "acceleration", w), Where{&w, "acceleration"});
  p.weights.jerk = number(member(weights, "jerk", w), Where{&w, "jerk"});

  const Where s{&top, "initial_state"};
  const json& init = object(member(doc, "initial_state", top), s, Kind::initial);
  const double h = number(member(init, "h", s), Where{&s, "h"});
  const bool has_zmp = init.contains("zmp"), has_com = init.contains("com");
  if (has_zmp && has_com) fail(s.str(), "give either zmp or com, not both");
  if (!has_zmp && !has_com) fail(Where{&s, "zmp"}.str(), "required key is missing (or com)");
  const Vector2 velocity = vector2(member(init, "velocity", s), Where{&s, "velocity"});
  const Vector2 acceleration =
      vector2(member(init, "acceleration", s), Where{&s, "acceleration"});
  if (has_zmp) {
    p.initial = {h, vector2(init.at("zmp"), Where{&s, "zmp"}), velocity, acceleration};
  } else {
    p.initial = InitialState::from_com(h, vector2(init.at("com"), Where{&s, "com"}), velocity,
                                       acceleration);
  }

  const Where pw{&top, "preview"};
  const json& preview = member(doc, "preview", top);
  if (!preview.is_array())
    fail(pw.str(), "expected " + expected(Kind::preview) + ", got " + describe(preview));
  p.preview.resize(preview.size());
  for (std::size_t i = 0; i < preview.size(); ++i) {
    const Where k{&pw, nullptr, i};
    const json& q = object(preview[i], k, Kind::sample);
    PreviewSample& out = p.preview[i];
    out.T = number(member(q, "T", k), Where{&k, "T"});
    out.h = number(member(q, "h", k), Where{&k, "h"});
    out.theta = number(member(q, "theta", k), Where{&k, "theta"});
    out.zmp_ref = vector2(member(q, "zmp_ref", k), Where{&k, "zmp_ref"});
    out.zmp_min = vector2(member(q, "zmp_min", k), Where{&k, "zmp_min"}, Kind::bounds,
                          -INFINITY);
    out.zmp_max = vector2(member(q, "zmp_max", k), Where{&k, "zmp_max"}, Kind::bounds,
                          INFINITY);
    // Optional: the footstep variables that move this sample's support (eq. 7.1).
    const auto shares = q.find("footsteps");
    if (shares != q.end()) {
      const Where fw{&k, "footsteps"};
      if (!shares->is_array() || shares->size() > kMaxFootstepsPerSample)
        fail(fw.str(), "expected " + expected(Kind::shares) + ", got " + describe(*shares));
      for (std::size_t j = 0; j < shares->size(); ++j) {
        const Where jw{&fw, nullptr, j};
        const json& a = object((*shares)[j], jw, Kind::share);
        out.footsteps[j].index = index_number(member(a, "index", jw), Where{&jw, "index"});
        out.footsteps[j].share = number(member(a, "share", jw), Where{&jw, "share"});
        if (out.footsteps[j].index < 0)
          fail(Where{&jw, "index"}.str() + " = " + std::to_string(out.footsteps[j].index),
               "must index a footstep variable (>= 0)");
      }
    }
  }

  const auto footsteps = doc.find("footsteps");
  if (footsteps != doc.end()) {
    const Where fw{&top, "footsteps"};
    if (!footsteps->is_array())
      fail(fw.str(), "expected " + expected(Kind::footsteps) + ", got " + describe(*footsteps));
    p.footsteps.resize(footsteps->size());
    for (std::size_t i = 0; i < footsteps->size(); ++i) {
      const Where iw{&fw, nullptr, i};
      const json& f = object((*footsteps)[i], iw, Kind::footstep);
      FootstepVariable& out = p.footsteps[i];
      out.weight = number(member(f, "weight", iw), Where{&iw, "weight"});
      out.theta = number(member(f, "theta", iw), Where{&iw, "theta"});
      out.shift_min = vector2(member(f, "shift_min", iw), Where{&iw, "shift_min"},
                              Kind::bounds, -INFINITY);
      out.shift_max = vector2(member(f, "shift_max", iw), Where{&iw, "shift_max"},
                              Kind::bounds, INFINITY);
    }
  }
  return p;
}

// ---------------------------------------------------------------------------------------
// Writing.

ordered_json pair(const Vector2& v) { return ordered_json::array({v.x(), v.y()}); }

/// A number of the problem as written: JSON has no NaN or infinity (nlohmann would write
/// null, which reads back as another problem or not at all), so the writer refuses them,
/// naming the field as the reader does.
double finite(double v, const std::string& field) {
  if (!std::isfinite(v))
    throw std::invalid_argument(field + " = " + format_number(v) +
                                ": not finite, JSON cannot hold it");
  return v;
}
ordered_json finite_pair(const Vector2& v, const std::string& field) {
  return ordered_json::array({finite(v.x(), field + ".x"), finite(v.y(), field + ".y")});
}

/// Bounds: infinite components as null (unbounded), NaN refused.
ordered_json bound_pair(const Vector2& v, const std::string& field) {
  ordered_json a = ordered_json::array();
  for (int i = 0; i < 2; ++i) {
    if (std::isinf(v(i)))
      a.push_back(nullptr);
    else
      a.push_back(finite(v(i), field + (i == 0 ? ".x" : ".y")));
  }
  return a;
}

// The layout of written files: containers of scalars (vectors, weights) and the records of
// an array (preview samples, solution samples) on one line each, the rest one item a line.
// indent < 0: everything on one line.
void write_json(std::string& out, const ordered_json& v, int indent, int level, bool record) {
  if (!v.is_structured()) {
    out += v.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
    return;
  }
  bool flat = indent < 0 || (record && v.is_object());
  if (!flat) {
    flat = true;
    for (const auto& child : v) flat = flat && !child.is_structured();
  }
  const bool object = v.is_object();
  const char* open = object ? "{" : "[";
  const char* close = object ? "}" : "]";
  if (v.empty()) {
    out += open;
    out += close;
    return;
  }
  const std::string pad(static_cast<std::size_t>(flat ? 0 : indent * (level + 1)), ' ');
  out += open;
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += flat ? ", " : ",";
    first = false;
    if (!flat) out += "\n" + pad;
    if (object) out += ordered_json(it.key()).dump() + ": ";
    write_json(out, it.value(), indent, level + 1, !object);
  }
  if (!flat) out += "\n" + std::string(static_cast<std::size_t>(indent * level), ' ');
  out += close;
}

std::string format_json(const ordered_json& doc, int indent) {
  std::string out;
  write_json(out, doc, indent, 0, false);
  out += "\n";
  return out;
}

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

[[noreturn]] void write_failed(const std::string& path, const std::string& tmp, int error,
                               bool remove_tmp = true) {
  if (remove_tmp) std::remove(tmp.c_str());
  throw std::runtime_error(path + ": cannot write: " + std::strerror(error));
}

}  // namespace

Problem problem_from_json(std::string_view text, const ProblemLimits& limits) {
  if (text.size() > kMaxJsonBytes)
    throw std::invalid_argument("input of " + std::to_string(text.size()) +
                                " bytes is larger than the limit of " +
                                std::to_string(kMaxJsonBytes) + " bytes");
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    throw std::invalid_argument("invalid JSON: the input is empty");
  Tracker tracker(limits.max_samples, limits.max_footsteps);
  json doc;
  try {
    const char* begin = text.empty() ? "" : text.data();
    doc = json::parse(begin, begin + text.size(), std::ref(tracker));
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(parse_error_message(e, tracker.position()));
  } catch (const json::out_of_range& e) {
    // 406: a number literal that overflows a double (1e999); nlohmann quotes it.
    std::string what = e.what();
    const std::size_t open = what.find('\''), close = what.rfind('\'');
    if (e.id == 406 && open != std::string::npos && close > open)
      fail(tracker.position() + " = " + quoted_input(what.substr(open + 1, close - open - 1), 40),
           "must be finite (the number overflows a double)");
    throw std::invalid_argument("invalid JSON: " + quoted_input(what, 200));
  } catch (const json::exception& e) {
    throw std::invalid_argument("invalid JSON: " + quoted_input(e.what(), 200));
  }
  Problem problem = problem_from_document(doc);
  validate(problem, limits);
  return problem;
}

Problem read_problem_file(const std::string& path, const ProblemLimits& limits) {
  const std::string text = read_text_file(path);
  try {
    return problem_from_json(text, limits);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(display_name(path) + ": " + e.what());
  }
}

std::string problem_to_json(const Problem& p, int indent) {
  ordered_json doc;
  const Weights& w = p.weights;
  doc["weights"] = {{"zmp", finite(w.zmp, "weights.zmp")},
                    {"velocity", finite(w.velocity, "weights.velocity")},
                    {"acceleration", finite(w.acceleration, "weights.acceleration")},
                    {"jerk", finite(w.jerk, "weights.jerk")}};
  const InitialState& s0 = p.initial;
  doc["initial_state"] = {{"h", finite(s0.h, "initial_state.h")},
                          {"zmp", finite_pair(s0.zmp, "initial_state.zmp")},
                          {"velocity", finite_pair(s0.velocity, "initial_state.velocity")},
                          {"acceleration",
                           finite_pair(s0.acceleration, "initial_state.acceleration")}};
  if (p.footstep_count() > 0) {
    ordered_json footsteps = ordered_json::array();
    for (int i = 0; i < p.footstep_count(); ++i) {
      const FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
      const std::string at = "footsteps[" + std::to_string(i) + "].";
      footsteps.push_back({{"weight", finite(f.weight, at + "weight")},
                           {"theta", finite(f.theta, at + "theta")},
                           {"shift_min", bound_pair(f.shift_min, at + "shift_min")},
                           {"shift_max", bound_pair(f.shift_max, at + "shift_max")}});
    }
    doc["footsteps"] = std::move(footsteps);
  }
  ordered_json preview = ordered_json::array();
  for (int k = 0; k < p.size(); ++k) {
    const PreviewSample& s = p.preview[static_cast<std::size_t>(k)];
    const std::string at = "preview[" + std::to_string(k) + "].";
    ordered_json sample = {{"T", finite(s.T, at + "T")},
                           {"h", finite(s.h, at + "h")},
                           {"theta", finite(s.theta, at + "theta")},
                           {"zmp_ref", finite_pair(s.zmp_ref, at + "zmp_ref")},
                           {"zmp_min", bound_pair(s.zmp_min, at + "zmp_min")},
                           {"zmp_max", bound_pair(s.zmp_max, at + "zmp_max")}};
    ordered_json shares = ordered_json::array();
    for (int j = 0; j < kMaxFootstepsPerSample; ++j) {
      const FootstepShare& f = s.footsteps[static_cast<std::size_t>(j)];
      if (f.index >= 0)
        shares.push_back(
            {{"index", f.index},
             {"share", finite(f.share, at + "footsteps[" + std::to_string(j) + "].share")}});
    }
    if (!shares.empty()) sample["footsteps"] = std::move(shares);
    preview.push_back(std::move(sample));
  }
  doc["preview"] = std::move(preview);
  return format_json(doc, indent);
}

std::string solution_to_json(const Problem& problem, const Solution& solution,
                             const SolveInfo& info, std::string_view solver, int indent) {
  const int n = problem.size(), m = problem.footstep_count();
  const bool samples_match = solution.size() == n && solution.jerk.cols() == n &&
                             solution.dynamics_multiplier.cols() == n &&
                             solution.bound_multiplier.cols() == n;
  const bool footsteps_match =
      solution.footstep_shift.cols() == m && solution.footstep_multiplier.cols() == m;
  ordered_json doc;
  doc["status"] = to_string(info.status);
  doc["solver"] = std::string(solver);
  if (!samples_match || !footsteps_match) {
    // A solver that rejected the problem left no solution of its size: status and message.
    if (info.status == SolveStatus::invalid_problem) {
      doc["iterations"] = info.iterations;
      doc["added"] = info.added;
      doc["removed"] = info.removed;
      doc["active_set_size"] = info.active_set_size;
      doc["time_us"] = info.solve_time_us;
      if (info.message != nullptr && info.message[0] != '\0') doc["message"] = info.message;
      return format_json(doc, indent);
    }
    if (!samples_match)
      throw std::invalid_argument("solution has " + std::to_string(solution.size()) +
                                  " samples, the problem " + std::to_string(n));
    throw std::invalid_argument("solution has " +
                                std::to_string(solution.footstep_shift.cols()) +
                                " footstep shifts, the problem " + std::to_string(m) +
                                " footstep variables");
  }
  const KktResiduals kkt = compute_kkt_residuals(problem, solution);
  doc["objective"] = objective(problem, solution);
  doc["iterations"] = info.iterations;
  doc["added"] = info.added;
  doc["removed"] = info.removed;
  doc["active_set_size"] = info.active_set_size;
  doc["kkt"] = {{"stationarity", kkt.stationarity},
                {"dynamics", kkt.dynamics},
                {"bound_violation", kkt.bound_violation},
                {"complementarity", kkt.complementarity},
                {"stationarity_relative", kkt.stationarity_relative},
                {"dynamics_relative", kkt.dynamics_relative}};
  doc["time_us"] = info.solve_time_us;
  if (info.message != nullptr && info.message[0] != '\0') doc["message"] = info.message;
  ordered_json samples = ordered_json::array();
  for (int k = 0; k < n; ++k) {
    samples.push_back({{"jerk", pair(solution.jerk.col(k))},
                       {"zmp", pair(solution.zmp(k + 1))},
                       {"com", pair(solution.com(problem, k + 1))},
                       {"velocity", pair(solution.velocity(k + 1))},
                       {"acceleration", pair(solution.acceleration(k + 1))}});
  }
  doc["samples"] = std::move(samples);
  if (m > 0) {
    ordered_json footsteps = ordered_json::array();
    for (int i = 0; i < m; ++i) {
      const Vector2 shift = solution.footstep_shift.col(i);
      footsteps.push_back(
          {{"shift", pair(shift)},
           {"world_shift", pair(problem.footsteps[static_cast<std::size_t>(i)].world_shift(shift))},
           {"multiplier", pair(solution.footstep_multiplier.col(i))}});
    }
    doc["footsteps"] = std::move(footsteps);
  }
  return format_json(doc, indent);
}

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  const std::string name = display_name(path);
  const bool use_stdin = path == "-";
  std::FILE* f = use_stdin ? stdin : std::fopen(path.c_str(), "rb");
  if (f == nullptr)
    throw std::invalid_argument(name + ": cannot open: " + std::strerror(errno));
  std::string text;
  char buffer[1 << 16];
  bool too_large = false;
  for (;;) {
    const std::size_t got = std::fread(buffer, 1, sizeof buffer, f);
    if (got > 0) {
      if (text.size() + got > max_bytes) {
        too_large = true;
        break;
      }
      text.append(buffer, got);
    }
    if (got < sizeof buffer) break;
  }
  const int error = std::ferror(f) ? errno : 0;
  if (!use_stdin) std::fclose(f);
  if (too_large)
    throw std::invalid_argument(name + ": larger than the limit of " +
                                std::to_string(max_bytes) + " bytes");
  if (error != 0) throw std::invalid_argument(name + ": cannot read: " + std::strerror(error));
  return text;
}

void require_replaceable(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw std::runtime_error(printable_text(path) +
                             ": exists and is not a regular file: not replaced");
}

void write_text_file(const std::string& path, std::string_view text) {
  const std::string tmp = path + ".tmp";
  require_replaceable(tmp);  // a FIFO would block fopen; a symlink would be renamed to PATH
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) write_failed(path, tmp, errno, false);
  if (std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fflush(f) != 0 ||
      ::fsync(::fileno(f)) != 0) {
    const int error = errno;
    std::fclose(f);
    write_failed(path, tmp, error);
  }
  if (std::fclose(f) != 0) write_failed(path, tmp, errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) write_failed(path, tmp, errno);
}

}  // namespace zmpc
