#include "zmpc/walking/scenario.hpp"

#include <sys/stat.h>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "zmpc/io/problem_json.hpp"  // read_text_file
#include "zmpc/io/text.hpp"

namespace zmpc::walking {

std::string SolverChoice::label() const {
  return active_set.mode == ActiveSetSettings::Mode::approximate ? name + "-approximate" : name;
}

namespace {

constexpr double kPi = 3.14159265358979323846;
// YAML's explicit tags !!float, !!int and !!bool, as yaml-cpp resolves them.
constexpr const char* kFloatTag = "tag:yaml.org,2002:float";
constexpr const char* kIntTag = "tag:yaml.org,2002:int";
constexpr const char* kBoolTag = "tag:yaml.org,2002:bool";

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// Text from the file as it goes into a message: one line of valid UTF-8 whatever a quoted
/// value or key holds (zmpc/io/text.hpp). Idempotent.
std::string printable(const std::string& s) { return printable_text(s); }

/// At most `max` bytes of s, "..." replacing the end when it is cut, never inside a UTF-8
/// sequence.
std::string shortened(const std::string& s, std::size_t max = 40) {
  return shortened_text(s, max);
}

/// A YAML node with its path and where it sits in the source, for messages.
class Field {
 public:
  Field(const std::string* source, YAML::Node node, std::string path, int line)
      : source_(source), node_(std::move(node)), path_(std::move(path)), line_(line) {}

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  int line() const { return line_; }
  std::string where() const {
    return *source_ + (line_ >= 0 ? ":" + std::to_string(line_ + 1) : std::string()) + ": " +
           (path_.empty() ? std::string("(top level)") : path_);
  }
  /// "file:line: path = value: what" (the value when the node is a scalar).
  [[noreturn]] void fail(const std::string& what) const {
    std::string value;
    if (node_.IsScalar()) {
      value = " = " + printable(shortened(node_.Scalar()));
    }
    throw std::invalid_argument(where() + value + ": " + what);
  }
  Field child(YAML::Node node, const std::string& name, int line = -1) const {
    if (line < 0) line = node.Mark().line >= 0 ? node.Mark().line : line_;
    const std::string key = printable(name);
    return Field(source_, std::move(node), path_.empty() ? key : path_ + "." + key, line);
  }
  Field item(YAML::Node node, std::size_t i) const {
    const int line = node.Mark().line >= 0 ? node.Mark().line : line_;
    return Field(source_, std::move(node), path_ + "[" + std::to_string(i) + "]", line);
  }

  const std::string& scalar(const char* expected) const {
    if (!node_.IsScalar()) fail(std::string("must be ") + expected);
    return node_.Scalar();
  }
  /// A plain scalar, or one with an explicit tag of `tags` (yaml-cpp tags a plain scalar
  /// "?" and a quoted one "!").
  const std::string& typed_scalar(const char* expected,
                                  std::initializer_list<const char*> tags) const {
    const std::string& s = scalar(expected);
    const std::string& tag = node_.Tag();
    if (tag == "!") fail(std::string("must be ") + expected + ", not a quoted string");
    if (tag != "?" && std::none_of(tags.begin(), tags.end(),
                                   [&](const char* t) { return tag == t; }))
      fail(std::string("must be ") + expected + " (not tagged " + printable(shortened(tag)) + ")");
    return s;
  }
  /// A number as YAML 1.2's core schema writes one in decimal, plain (or tagged !!float /
  /// !!int): quoted strings, other tags, hex, octal and surrounding blanks are refused, as
  /// the JSON reader refuses them.
  double number() const {
    const std::string& s = typed_scalar("a number", {kFloatTag, kIntTag});
    std::string lower(s);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower == ".inf" || lower == "+.inf" || lower == "-.inf" || lower == ".nan")
      fail("must be finite");
    static const std::regex kDecimal(R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?)");
    if (!std::regex_match(s, kDecimal)) fail("must be a number");
    errno = 0;
    const double v = std::strtod(s.c_str(), nullptr);
    if (!std::isfinite(v)) fail("must be finite");
    if (errno == ERANGE && v != 0.0) fail("out of range");
    return v;
  }
  double positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("must be positive");
    return v;
  }
  double non_negative() const {
    const double v = number();
    if (v < 0.0) fail("must be >= 0");
    return v;
  }
  double in_range(double lo, double hi) const {
    const double v = number();
    if (v < lo || v > hi) fail("must be in [" + fmt(lo) + ", " + fmt(hi) + "]");
    return v;
  }
  long long integer(long long lo, long long hi) const {
    const std::string& s = typed_scalar("an integer", {kIntTag});
    static const std::regex kInteger("[-+]?[0-9]+");
    if (!std::regex_match(s, kInteger)) fail("must be an integer");
    errno = 0;
    const long long v = std::strtoll(s.c_str(), nullptr, 10);
    if (errno == ERANGE || v < lo || v > hi)
      fail("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  bool boolean() const {
    const std::string& s = typed_scalar("true or false", {kBoolTag});
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
    fail("must be true or false");
  }
  std::string text() const { return scalar("a string"); }
  std::string choice(std::initializer_list<const char*> options) const {
    const std::string& s = scalar("a string");
    std::string list;
    for (const char* o : options) {
      if (s == o) return s;
      list += (list.empty() ? "" : ", ") + std::string(o);
    }
    fail("must be one of: " + list);
  }
  /// A duration or time in seconds, as whole ticks.
  Tick ticks() const {
    const double s = number();
    Tick t = 0;
    if (!seconds_to_ticks(s, t)) {
      if (std::fabs(s) * kTicksPerSecond > static_cast<double>(kMaxTicks))
        fail("too large (at most " + fmt(to_seconds(kMaxTicks)) + " s)");
      fail("must be a whole number of microseconds");
    }
    return t;
  }
  std::vector<Field> items() const {
    if (!node_.IsSequence()) fail("must be a list");
    std::vector<Field> out;
    std::size_t i = 0;
    for (const YAML::Node& n : node_) out.push_back(item(n, i++));
    return out;
  }
  Vector2 vector2() const {
    if (!node_.IsSequence() || node_.size() != 2) fail("must be a list of 2 numbers [x, y]");
    const std::vector<Field> v = items();
    return {v[0].number(), v[1].number()};
  }

 private:
  const std::string* source_;
  YAML::Node node_;
  std::string path_;
  int line_;
};

/// The keys of a YAML map, checked against the allowed ones (unknown or duplicate keys are
/// errors).
class Map {
 public:
  Map(const Field& field, std::initializer_list<const char*> allowed) : field_(field) {
    if (!field.node().IsMap()) field.fail("must be a map");
    for (auto it = field.node().begin(); it != field.node().end(); ++it) {
      if (!it->first.IsScalar()) field.child(it->first, "?").fail("keys must be plain names");
      const std::string key = it->first.Scalar();
      bool known = false;
      std::string list;
      for (const char* a : allowed) {
        known = known || key == a;
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      if (!known)
        throw std::invalid_argument(field.child(it->first, key).where() +
                                    ": unknown key (expected one of: " + list + ")");
      for (const auto& e : entries_)
        if (e.first == key)
          throw std::invalid_argument(field.child(it->first, key).where() +
                                      ": duplicate key");
      // Messages about an entry point at its key's line.
      entries_.emplace_back(key, field.child(it->second, key, it->first.Mark().line));
    }
  }
  std::optional<Field> get(const char* key) const {
    for (const auto& e : entries_)
      if (e.first == key) {
        if (e.second.node().IsNull()) e.second.fail("has no value");
        return e.second;
      }
    return std::nullopt;
  }
  Field require(const char* key) const {
    if (auto f = get(key)) return *f;
    throw std::invalid_argument(field_.where() + ": missing key '" + key + "'");
  }

 private:
  Field field_;
  std::vector<std::pair<std::string, Field>> entries_;
};

Side parse_side(const Field& f) {
  return f.choice({"left", "right"}) == "left" ? Side::left : Side::right;
}

/// A duration that must be a positive multiple of the control period.
Tick duration(const Field& f, Tick dt) {
  const Tick t = f.ticks();
  if (t <= 0) f.fail("must be positive");
  if (t % dt != 0)
    f.fail("must be a multiple of control_period (" + fmt(to_seconds(dt)) + " s)");
  return t;
}

void parse_robot(const Field& f, Robot& robot) {
  Map m(f, {"com_height", "mass", "foot", "safety_margin"});
  robot.com_height = m.require("com_height").in_range(0.01, 10.0);
  if (auto v = m.get("mass")) robot.mass = v->in_range(1e-3, 1e6);
  const Field foot = m.require("foot");
  Map fm(foot, {"length", "width"});
  robot.foot.length = fm.require("length").in_range(1e-3, 10.0);
  robot.foot.width = fm.require("width").in_range(1e-3, 10.0);
  robot.foot.safety_margin = 0.0;
  if (auto v = m.get("safety_margin")) {
    robot.foot.safety_margin = v->non_negative();
    if (2.0 * robot.foot.safety_margin >= std::min(robot.foot.length, robot.foot.width))
      v->fail("must be less than half the foot's width and length");
  }
}

std::vector<Footstep> parse_footsteps(const Field& f) {
  if (f.node().IsSequence()) {
    std::vector<Footstep> steps;
    const std::vector<Field> items = f.items();
    if (items.size() < 2) f.fail("must list at least the 2 initial feet");
    if (items.size() > static_cast<std::size_t>(kMaxFootsteps))
      f.fail("too many footsteps (at most " + std::to_string(kMaxFootsteps) + ")");
    for (const Field& item : items) {
      Map m(item, {"x", "y", "theta", "side"});
      Footstep s;
      s.x = m.require("x").in_range(-1e5, 1e5);
      s.y = m.require("y").in_range(-1e5, 1e5);
      if (auto v = m.get("theta")) s.theta = v->in_range(-1e3, 1e3);
      s.side = parse_side(m.require("side"));
      steps.push_back(s);
    }
    return steps;
  }
  if (!f.node().IsMap()) f.fail("must be a list of footsteps or a generator map");
  Map m(f, {"steps", "step_length", "step_width", "turn", "first_swing", "start"});
  FootstepGenerator g;
  g.steps = static_cast<int>(m.require("steps").integer(0, kMaxFootsteps - 2));
  g.step_length = m.require("step_length").in_range(-10.0, 10.0);
  g.step_width = m.require("step_width").in_range(0.0, 10.0);
  if (auto v = m.get("turn")) {
    g.turn = v->number();
    if (!(std::fabs(g.turn) < kPi / 2.0)) v->fail("must be less than pi/2 in magnitude");
  }
  if (auto v = m.get("first_swing")) g.first_swing = parse_side(*v);
  if (auto start = m.get("start")) {
    Map s(*start, {"x", "y", "theta"});
    if (auto v = s.get("x")) g.x = v->in_range(-1e5, 1e5);
    if (auto v = s.get("y")) g.y = v->in_range(-1e5, 1e5);
    if (auto v = s.get("theta")) g.theta = v->in_range(-1e3, 1e3);
  }
  return generate_footsteps(g);
}

/// Generated footsteps must lie within the ranges of an explicit list (x, y within 1e5 m,
/// theta within 1e3 rad), so that every preview window keeps its coordinates and angles
/// well inside ProblemLimits::max_abs_coordinate.
void check_generated(const Field& f, const std::vector<Footstep>& steps) {
  if (f.node().IsSequence()) return;  // explicit: checked item by item
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Footstep& s = steps[i];
    if (std::fabs(s.x) > 1e5 || std::fabs(s.y) > 1e5 || std::fabs(s.theta) > 1e3)
      f.fail("generated footstep " + std::to_string(i) + " at (x, y, theta) = (" + fmt(s.x) +
             ", " + fmt(s.y) + ", " + fmt(s.theta) +
             "): outside |x|, |y| <= 1e5 m, |theta| <= 1e3 rad");
  }
}

void parse_timing(const Field& f, Tick dt, Timing& timing) {
  Map m(f, {"single_support", "double_support", "initial_double_support",
            "final_double_support"});
  timing.single_support = duration(m.require("single_support"), dt);
  timing.double_support = duration(m.require("double_support"), dt);
  timing.initial_double_support = duration(m.require("initial_double_support"), dt);
  timing.final_double_support = duration(m.require("final_double_support"), dt);
}

void parse_preview(const Field& f, Tick dt, PreviewSettings& preview, Field& period_field) {
  Map m(f, {"samples", "period", "sampling", "first_sample"});
  preview.samples = static_cast<int>(m.require("samples").integer(1, kMaxPreviewSamples));
  period_field = m.require("period");
  preview.period = duration(period_field, dt);
  if (auto v = m.get("sampling"))
    preview.sampling = v->choice({"uniform", "aligned"}) == "uniform" ? Sampling::uniform
                                                                      : Sampling::aligned;
  if (auto v = m.get("first_sample"))
    preview.first_sample = v->choice({"regular", "control"}) == "regular"
                               ? FirstSample::regular
                               : FirstSample::control;
}

HeightProfile parse_height(const Field& f) {
  Map m(f, {"interpolation", "knots"});
  auto interpolation = HeightProfile::Interpolation::smooth;
  if (auto v = m.get("interpolation"))
    interpolation = v->choice({"smooth", "linear"}) == "smooth"
                        ? HeightProfile::Interpolation::smooth
                        : HeightProfile::Interpolation::linear;
  const Field knots = m.require("knots");
  const std::vector<Field> items = knots.items();
  if (items.empty()) knots.fail("must hold at least one knot");
  if (items.size() > 100000) knots.fail("too many knots (at most 100000)");
  std::vector<HeightProfile::Knot> out;
  for (const Field& item : items) {
    Map k(item, {"t", "z"});
    const Field tf = k.require("t");
    HeightProfile::Knot knot;
    knot.t = tf.ticks();
    if (knot.t < 0) tf.fail("must be >= 0");
    if (!out.empty() && knot.t <= out.back().t)
      tf.fail("must be later than the previous knot's");
    knot.z = k.require("z").in_range(0.01, 10.0);
    out.push_back(knot);
  }
  return HeightProfile(std::move(out), interpolation);
}

void parse_weights(const Field& f, Weights& w) {
  Map m(f, {"zmp", "velocity", "acceleration", "jerk"});
  const double kMax = ProblemLimits{}.max_weight;
  auto positive = [&](const Field& x) {
    const double v = x.positive();
    if (v > kMax) x.fail("must be at most " + fmt(kMax));
    return v;
  };
  if (auto v = m.get("zmp")) w.zmp = positive(*v);
  if (auto v = m.get("velocity")) w.velocity = positive(*v);
  if (auto v = m.get("acceleration")) w.acceleration = v->in_range(0.0, kMax);
  if (auto v = m.get("jerk")) w.jerk = positive(*v);
}

void parse_solver(const Field& f, SolverChoice& solver) {
  Map m(f, {"name", "mode", "max_iterations", "multiplier_tolerance", "step_tolerance",
            "regularization", "guess_violation_peaks", "check_kkt", "hot_start"});
  if (auto v = m.get("name")) solver.name = v->choice({"as"});
  ActiveSetSettings& s = solver.active_set;
  if (auto v = m.get("mode"))
    s.mode = v->choice({"exact", "approximate"}) == "exact"
                 ? ActiveSetSettings::Mode::exact
                 : ActiveSetSettings::Mode::approximate;
  if (auto v = m.get("max_iterations"))
    s.max_iterations = static_cast<int>(v->integer(1, 1000000));
  if (auto v = m.get("multiplier_tolerance")) s.multiplier_tolerance = v->in_range(0.0, 1.0);
  if (auto v = m.get("step_tolerance")) s.step_tolerance = v->in_range(0.0, 1.0);
  if (auto v = m.get("regularization")) s.regularization = v->in_range(0.0, 1.0);
  if (auto v = m.get("guess_violation_peaks")) s.guess_violation_peaks = v->boolean();
  if (auto v = m.get("check_kkt")) s.check_kkt = v->boolean();
  if (auto v = m.get("hot_start")) solver.hot_start = v->boolean();
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(f.where() + ": " + e.what());
  }
}

void parse_disturbances(const Field& f, Tick dt, const Robot& robot,
                        std::vector<Disturbance>& out) {
  const std::vector<Field> items = f.items();
  if (items.size() > 100000) f.fail("too many disturbances (at most 100000)");
  for (const Field& item : items) {
    Map m(item, {"t", "impulse", "velocity"});
    Disturbance d;
    const Field tf = m.require("t");
    d.t = tf.ticks();
    if (d.t < 0) tf.fail("must be >= 0");
    if (d.t % dt != 0)
      tf.fail("must be a multiple of control_period (" + fmt(to_seconds(dt)) + " s)");
    auto impulse = m.get("impulse");
    auto velocity = m.get("velocity");
    if (impulse.has_value() == velocity.has_value())
      item.fail("needs exactly one of 'impulse' [N s] or 'velocity' [m/s]");
    if (impulse) {
      if (robot.mass <= 0.0)
        impulse->fail("needs robot.mass to turn an impulse into a velocity");
      const Vector2 j = impulse->vector2();
      if (j.cwiseAbs().maxCoeff() > 1e6) impulse->fail("too large");
      d.delta_velocity = j / robot.mass;
      // The same limit as a velocity given directly.
      if (d.delta_velocity.cwiseAbs().maxCoeff() > 100.0)
        impulse->fail("too large: a velocity jump of " +
                      fmt(d.delta_velocity.cwiseAbs().maxCoeff()) + " m/s for robot.mass = " +
                      fmt(robot.mass) + " kg (at most 100 m/s per axis)");
    } else {
      d.delta_velocity = velocity->vector2();
      if (d.delta_velocity.cwiseAbs().maxCoeff() > 100.0)
        velocity->fail("too large (at most 100 m/s per axis)");
    }
    out.push_back(d);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Disturbance& a, const Disturbance& b) { return a.t < b.t; });
}

/// `adaptation:` (docs/walking.md, Sec. 11).
void parse_adaptation(const Field& f, Tick dt, FootstepAdaptation& a) {
  Map m(f, {"enabled", "weight", "shift", "footsteps", "freeze_before_landing", "carry"});
  a.enabled = true;
  if (auto v = m.get("enabled")) a.enabled = v->boolean();
  if (auto v = m.get("weight")) {
    a.weight = v->positive();
    if (a.weight > ProblemLimits{}.max_weight)
      v->fail("must be at most " + fmt(ProblemLimits{}.max_weight));
  }
  if (auto v = m.get("shift")) {
    Map sm(*v, {"x", "y", "mirror_right"});
    if (auto mr = sm.get("mirror_right")) a.mirror_right = mr->boolean();
    const char* axes[2] = {"x", "y"};
    for (int k = 0; k < 2; ++k) {
      const Field r = sm.require(axes[k]);
      if (!r.node().IsSequence() || r.node().size() != 2)
        r.fail("must be a list of 2 numbers [min, max]");
      const std::vector<Field> lim = r.items();
      a.shift_min(k) = lim[0].in_range(-10.0, 0.0);
      a.shift_max(k) = lim[1].in_range(0.0, 10.0);
    }
  }
  if (auto v = m.get("footsteps")) {
    if (v->node().IsScalar() && v->node().Scalar() == "all")
      a.max_footsteps = 0;
    else
      a.max_footsteps = static_cast<int>(v->integer(1, kMaxActiveSetFootsteps));
  }
  if (auto v = m.get("freeze_before_landing")) {
    a.freeze_before = v->ticks();
    if (a.freeze_before < 0) v->fail("must be >= 0");
    if (a.freeze_before % dt != 0)
      v->fail("must be a multiple of control_period (" + fmt(to_seconds(dt)) + " s)");
  }
  if (auto v = m.get("carry")) a.carry = v->boolean();
}

/// The end of the quoted scalar that opens at text[open] (' or "), one past its closing
/// quote; npos when it does not close on the same line.
std::size_t quoted_end(const std::string& text, std::size_t open) {
  const char quote = text[open];
  for (std::size_t i = open + 1; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') return std::string::npos;
    if (quote == '"' && c == '\\') {
      ++i;  // the escaped character, whatever it is (\" included); a newline still ends
      if (i < text.size() && (text[i] == '\n' || text[i] == '\r')) return std::string::npos;
      continue;
    }
    if (c == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;  // '' is an escaped quote
        continue;
      }
      return i + 1;
    }
  }
  return std::string::npos;
}

void check_nesting(const std::string& text, const std::string& source) {
  // yaml-cpp recurses per nesting level; refuse absurd depths before it does. Brackets in
  // comments and quoted scalars are text, not nesting, so they are skipped. The scan errs
  // on the side of counting: a quote opens a quoted scalar only where a node starts (at the
  // start of a block line, after [ { , in a flow, after ": ", "- ", "? " and after an anchor
  // or tag), and only when it closes on the same line; anything else is counted.
  int depth = 0, worst = 0;
  bool node_start = true;  // the next character may start a node
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    const bool space_before = i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' ||
                              text[i - 1] == '\n' || text[i - 1] == '\r';
    const bool space_after =
        i + 1 >= n || text[i + 1] == ' ' || text[i + 1] == '\t' || text[i + 1] == '\n' ||
        text[i + 1] == '\r';
    switch (c) {
      case '\n':
        if (depth == 0) node_start = true;  // in a flow, a line break is a space
        break;
      case ' ':
      case '\t':
      case '\r':
        break;
      case '#':
        if (space_before) {
          while (i + 1 < n && text[i + 1] != '\n') ++i;  // a comment, to the end of the line
        } else {
          node_start = false;
        }
        break;
      case '[':
      case '{':
        worst = std::max(worst, ++depth);
        node_start = true;
        break;
      case ']':
      case '}':
        depth = std::max(0, depth - 1);
        node_start = false;
        break;
      case ',':
        node_start = depth > 0;
        break;
      case ':':
      case '-':
      case '?':
        node_start = space_after && (node_start || c == ':');
        break;
      case '&':
      case '!':
        if (node_start) {  // an anchor or a tag: the node follows it
          while (i + 1 < n && text[i + 1] != ' ' && text[i + 1] != '\t' &&
                 text[i + 1] != '\n' && text[i + 1] != '\r' && text[i + 1] != '[' &&
                 text[i + 1] != '{' && text[i + 1] != ']' && text[i + 1] != '}' &&
                 text[i + 1] != ',')
            ++i;
        }
        break;
      case '\'':
      case '"':
        if (node_start) {
          const std::size_t end = quoted_end(text, i);
          if (end != std::string::npos) i = end - 1;
        }
        node_start = false;
        break;
      default:
        node_start = false;
        break;
    }
  }
  if (worst > 64)
    throw std::invalid_argument(source + ": nesting deeper than 64 levels: not a scenario");
}

/// Counts the documents of a YAML stream and notes where the second one starts; builds
/// nothing.
class DocumentCounter : public YAML::EventHandler {
 public:
  int documents = 0;
  YAML::Mark second;

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 2) second = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// A scenario is one YAML document: YAML::Load reads the first and ignores the rest, so a
/// second one (after ---) is refused, naming its line. Throws YAML::Exception for a syntax
/// error before the second document starts.
void check_one_document(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentCounter counter;
  try {
    if (parser.HandleNextDocument(counter)) parser.HandleNextDocument(counter);
  } catch (const YAML::Exception&) {
    if (counter.documents < 2) throw;  // within the first document, or before the second
  }
  if (counter.documents >= 2)
    throw std::invalid_argument(source + ":" + std::to_string(counter.second.line + 1) +
                                ": a second YAML document (after ---): a scenario file "
                                "holds one document");
}

}  // namespace

namespace {

Scenario parse_text(const std::string& text, const std::string& source) {
  if (text.size() > kMaxScenarioBytes)
    throw std::invalid_argument(source + ": " + std::to_string(text.size()) +
                                " bytes: larger than the limit of " +
                                std::to_string(kMaxScenarioBytes));
  check_nesting(text, source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
    check_one_document(text, source);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                                std::to_string(e.mark.column + 1) + ": YAML error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    throw std::invalid_argument(source + ": empty scenario");

  Scenario sc;
  sc.source = source;
  const Field top(&sc.source, root, "", 0);
  try {
    Map m(top, {"name", "robot", "footsteps", "timing", "control_period", "preview", "height",
                "weights", "solver", "disturbances", "fall", "adaptation"});
    if (auto v = m.get("name")) sc.name = v->text();
    parse_robot(m.require("robot"), sc.robot);

    const Field dt_field = m.require("control_period");
    sc.control_period = dt_field.ticks();
    if (sc.control_period <= 0) dt_field.fail("must be positive");
    if (sc.control_period > kTicksPerSecond) dt_field.fail("must be at most 1 s");
    const Tick dt = sc.control_period;

    parse_timing(m.require("timing"), dt, sc.timing);
    const Field footsteps = m.require("footsteps");
    try {
      sc.footsteps = parse_footsteps(footsteps);
      check_generated(footsteps, sc.footsteps);
      (void)WalkPlan(sc.footsteps, sc.timing, sc.robot.foot);  // validates the sequence
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      if (what.rfind(sc.source, 0) == 0) throw;
      throw std::invalid_argument(footsteps.where() + ": " + what);
    }

    Field period_field = top;
    parse_preview(m.require("preview"), dt, sc.preview, period_field);
    // The sample lengths within the problems' limits (ProblemLimits::min_T, max_T): T is
    // preview.period, and down to one control period for the first sample (first_sample =
    // control) or within a phase (sampling = aligned).
    const ProblemLimits limits;
    const double period = to_seconds(sc.preview.period);
    if (period < limits.min_T || period > limits.max_T)
      period_field.fail("must be in [" + fmt(limits.min_T) + ", " + fmt(limits.max_T) +
                        "] s (the problems' sample length, ProblemLimits::min_T, max_T)");
    const bool control_long = sc.preview.sampling == Sampling::aligned ||
                              sc.preview.first_sample == FirstSample::control;
    if (control_long && to_seconds(dt) < limits.min_T)
      dt_field.fail("must be at least " + fmt(limits.min_T) +
                    " s (ProblemLimits::min_T) with preview.sampling = aligned or "
                    "first_sample = control, where a sample can last one control period");
    sc.height = HeightProfile(sc.robot.com_height);
    if (auto v = m.get("height")) sc.height = parse_height(*v);
    // h = c^z / g within ProblemLimits::min_h, max_h (the ranges of com_height and the
    // knots' z keep it there; checked in case either changes).
    if (sc.height.min() / kGravity < limits.min_h || sc.height.max() / kGravity > limits.max_h)
      m.get("height").value_or(m.require("robot")).fail(
          "CoM heights from " + fmt(sc.height.min()) + " to " + fmt(sc.height.max()) +
          " m: h = c^z / g must be in [" + fmt(limits.min_h) + ", " + fmt(limits.max_h) +
          "] s^2 (ProblemLimits::min_h, max_h)");
    if (auto v = m.get("weights")) parse_weights(*v, sc.weights);
    if (auto v = m.get("solver")) parse_solver(*v, sc.solver);
    if (auto v = m.get("disturbances")) parse_disturbances(*v, dt, sc.robot, sc.disturbances);
    if (auto v = m.get("adaptation")) parse_adaptation(*v, dt, sc.adaptation);
    if (auto v = m.get("fall")) {
      Map f(*v, {"margin", "stop_after"});
      if (auto x = f.get("margin")) sc.fall.margin = x->in_range(0.0, 100.0);
      if (auto x = f.get("stop_after")) {
        sc.fall.stop_after = x->ticks();
        if (sc.fall.stop_after < 0) x->fail("must be >= 0");
      }
    }

    // The sample length must keep b1 = T^3/6 - h T well away from 0 (Sec. V-A): T^2 / 6 at
    // most half of the smallest h, i.e. T <= sqrt(3 c^z_min / g).
    const double h_min = sc.height.min() / kGravity;
    const double t_max = std::sqrt(3.0 * h_min);
    if (to_seconds(sc.preview.period) > t_max)
      period_field.fail("too long for the CoM height (at most sqrt(3 c^z / g) = " +
                        fmt(t_max) + " s, so that T^3/6 - h T stays away from 0)");

    const WalkPlan plan = sc.plan();
    const Tick steps = plan.end() / dt;
    if (steps > kMaxControlSteps)
      top.fail("the walk lasts " + fmt(to_seconds(plan.end())) + " s, " +
               std::to_string(steps) + " control steps: more than the limit of " +
               std::to_string(kMaxControlSteps));
    for (std::size_t i = 0; i < sc.disturbances.size(); ++i)
      if (sc.disturbances[i].t > plan.end())
        throw std::invalid_argument(sc.source + ": disturbances: t = " +
                                    fmt(to_seconds(sc.disturbances[i].t)) +
                                    " s: after the end of the walk (" +
                                    fmt(to_seconds(plan.end())) + " s)");

    // Warnings: valid but doubtful.
    const Tick horizon = plan.end() > 0 ? static_cast<Tick>(sc.preview.samples) *
                                              sc.preview.period
                                        : 0;
    const Tick step = sc.timing.single_support + sc.timing.double_support;
    if (plan.footsteps().size() > 2 && horizon < step)
      sc.warnings.push_back("the preview (" + fmt(to_seconds(horizon)) +
                            " s) is shorter than one step (" + fmt(to_seconds(step)) +
                            " s): the walk may lose balance");
    if (sc.preview.sampling == Sampling::uniform &&
        sc.preview.first_sample == FirstSample::regular && sc.control_period < sc.preview.period)
      sc.warnings.push_back(
          "preview.sampling = uniform with a control period shorter than preview.period: the "
          "samples slide with the clock, so the ZMP at most control ticks is not a QP sample "
          "and the hot start matches poorly; 'aligned' keeps the samples on a fixed grid "
          "(docs/walking.md, Sec. 5.3)");
    if (sc.preview.first_sample == FirstSample::control && sc.control_period < sc.preview.period)
      sc.warnings.push_back(
          "preview.first_sample = control with a control period (" +
          fmt(to_seconds(sc.control_period)) + " s) shorter than preview.period (" +
          fmt(to_seconds(sc.preview.period)) +
          " s): the objective weighs the short first sample like a full one, which delays "
          "the response and can make the walk fall (docs/walking.md, Sec. 5.4)");
    if (sc.adaptation.enabled && sc.adaptation.freeze_before >= sc.timing.single_support)
      sc.warnings.push_back(
          "adaptation.freeze_before_landing (" + fmt(to_seconds(sc.adaptation.freeze_before)) +
          " s) is not shorter than single_support (" +
          fmt(to_seconds(sc.timing.single_support)) +
          " s): a footstep freezes before its swing starts");
    // About 0.43 kB of trajectory.csv and solver.csv per control step (the paper's walk).
    if (steps > kLongWalkControlSteps)
      sc.warnings.push_back("the walk lasts " + fmt(to_seconds(plan.end())) + " s, " +
                            std::to_string(steps) + " control steps: expect about " +
                            fmt(std::round(static_cast<double>(steps) * 0.43e-3)) +
                            " MB of CSV output and a long run (plots are slow above 10^6 rows)");
    const double acc = sc.height.max_vertical_acceleration();
    if (acc > 0.05 * kGravity)
      sc.warnings.push_back("the height profile accelerates the CoM vertically by up to " +
                            fmt(acc) + " m/s^2, which the LIPM ignores");
    const double jump = sc.height.max_speed_jump();
    if (jump > 0.05)
      sc.warnings.push_back("the linear height profile changes vertical speed abruptly (" +
                            fmt(jump) + " m/s), which the LIPM ignores");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind(sc.source, 0) == 0) throw;
    throw std::invalid_argument(sc.source + ": " + what);
  }
  return sc;
}

static_assert(kMaxPreviewSamples <= ProblemLimits{}.max_samples,
              "a scenario's preview must fit the problems' sample limit");

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& source) {
  try {
    return parse_text(text, source);
  } catch (const std::invalid_argument& e) {
    // Every message one line, whatever the file, its name or yaml-cpp put into it (the
    // values and keys quoted above are escaped already: printable is idempotent).
    throw std::invalid_argument(printable(e.what()));
  }
}

Scenario load_scenario(const std::string& path) {
  const std::string name = printable(path);
  // stat, not the stream's size: a directory has none, a pipe or a device (/dev/stdin, a
  // FIFO, bash's <(...)) is read as a stream, up to the size limit.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw std::invalid_argument(name + ": cannot open: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode))
    throw std::invalid_argument(name + ": is a directory, not a scenario file");
  if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > kMaxScenarioBytes)
    throw std::invalid_argument(name + ": " + std::to_string(st.st_size) +
                                " bytes: larger than the limit of " +
                                std::to_string(kMaxScenarioBytes));
  return parse_scenario(read_text_file(path, kMaxScenarioBytes), path);
}

}  // namespace zmpc::walking
