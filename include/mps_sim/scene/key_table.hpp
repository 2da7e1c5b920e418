#pragma once
// One declaration per scene key: its name, type, default, unit, range and a one-line help, bound
// to a member of a plain settings struct (as SOFA declares its Data fields). The default is the
// member's initializer; the table reads a mapping into the struct, failing on an unknown key, a
// wrong type, a value out of range or a key that the settings read so far do not use, and it
// writes its rows of the scene reference (docs/scene-reference.md).
//
//   KeyTable<Viscosity::Settings> keys("viscosity", "Newtonian viscosity nu lap(u) (Eq. 15)");
//   keys.choice("no_slip", &Viscosity::Settings::no_slip,
//               {{"mirror", NoSlip::Mirror}, {"wall_velocity", NoSlip::WallVelocity}},
//               "how wall particles carry the no-slip condition");
//   Viscosity::Settings s;
//   keys.read(params, s);  // params: the effect's mapping
#include <functional>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mps_sim/core/types.hpp"
#include "mps_sim/scene/param_reader.hpp"

namespace mps {

// The interval a number must lie in, and an optional note the error message adds.
struct Range {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  std::string note;

  static Range any() { return {}; }
  static Range positive() { return between(0.0, kInf, true, false); }
  static Range at_least(double lo) { return between(lo, kInf, false, false); }
  static Range above(double lo) { return between(lo, kInf, true, false); }
  static Range closed(double lo, double hi) { return between(lo, hi, false, false); }    // [lo, hi]
  static Range half_open(double lo, double hi) { return between(lo, hi, false, true); }  // [lo, hi)
  static Range open(double lo, double hi) { return between(lo, hi, true, true); }        // (lo, hi)
  static Range positive_at_most(double hi) { return between(0.0, hi, true, false); }     // (0, hi]
  static Range between(double lo, double hi, bool lo_open, bool hi_open) {
    Range r;
    r.lo = lo, r.hi = hi, r.lo_open = lo_open, r.hi_open = hi_open;
    return r;
  }
  Range& because(std::string why) {
    note = std::move(why);
    return *this;
  }

  bool unbounded() const { return lo == -std::numeric_limits<double>::infinity() && hi == -lo; }
  bool contains(double v) const;
  std::string text() const;  // "> 0", ">= 1", "<= 2", "in [0, 1]", "in (-1, 0.5)"
};

// What the reference page shows of one key.
struct KeyDoc {
  std::string name;
  std::string type;
  std::string default_text;
  std::string unit;
  std::string range;
  std::string help;
  std::string condition;  // "model: giesekus": the key is only for that case
};

// Writes a table of keys (markdown), with a heading.
void write_key_docs(std::ostream& out, const std::string& heading, const std::string& help,
                    const std::vector<KeyDoc>& keys);

// Formats a number for the reference page and messages (the shortest form that reads back).
std::string format_number(double v);

// The value a choice stores: the member's type, or T for a std::optional<T> member.
template <class M>
struct ChoiceValue {
  using type = M;
};
template <class T>
struct ChoiceValue<std::optional<T>> {
  using type = T;
};

struct ReadContext {
  int dimension = 3;  // the length of vector keys
};

template <class S>
class KeyTable {
 public:
  using Reader =
      std::function<void(const ParamReader&, const std::string&, S&, const ReadContext&)>;
  using Condition = std::function<bool(const S&)>;

  KeyTable(std::string name, std::string help) : name_(std::move(name)), help_(std::move(help)) {}

  const std::string& name() const { return name_; }
  const std::string& help() const { return help_; }

  KeyTable& number(const char* key, double S::*member, const char* unit, Range range,
                   const char* help) {
    const std::string range_text = range.unbounded() ? "" : range.text();
    add(key, "number", format_number(S{}.*member), unit, range_text, help,
        [member, range](const ParamReader& p, const std::string& k, S& s, const ReadContext&) {
          const double v = p.number(k);
          if (!range.contains(v)) fail_range(p, k, range);
          s.*member = v;
        });
    return *this;
  }

  KeyTable& integer(const char* key, int S::*member, Range range, const char* help) {
    const std::string range_text = range.unbounded() ? "" : range.text();
    add(key, "integer", std::to_string(S{}.*member), "", range_text, help,
        [member, range](const ParamReader& p, const std::string& k, S& s, const ReadContext&) {
          const int v = p.integer(k, 0);
          if (!range.contains(v)) fail_range(p, k, range);
          s.*member = v;
        });
    return *this;
  }

  KeyTable& flag(const char* key, bool S::*member, const char* help) {
    add(key, "true or false", S{}.*member ? "true" : "false", "", "", help,
        [member](const ParamReader& p, const std::string& k, S& s, const ReadContext&) {
          s.*member = p.flag(k, s.*member);
        });
    return *this;
  }

  // A word from a fixed list, stored as the value paired with it (an enum, or a bool; the
  // member may be a std::optional of it).
  template <class M>
  KeyTable& choice(const char* key, M S::*member,
                   std::vector<std::pair<std::string, typename ChoiceValue<M>::type>> values,
                   const char* help) {
    std::string names, fallback;
    for (std::size_t k = 0; k < values.size(); ++k) {
      names += (k == 0 ? "" : k + 1 == values.size() ? " or " : ", ") + values[k].first;
      if (values[k].second == S{}.*member && fallback.empty()) fallback = values[k].first;
    }
    add(key, names, fallback, "", "", help,
        [member, values, names](const ParamReader& p, const std::string& k, S& s,
                                const ReadContext&) {
          const std::string word = p.text(k);
          for (const auto& [name, value] : values) {
            if (name == word) {
              s.*member = value;
              return;
            }
          }
          p.fail(k, "expected " + names + " (got '" + word + "')");
        });
    return *this;
  }

  // `dimension` numbers (z = 0 in 2D).
  KeyTable& vector(const char* key, Vec3 S::*member, const char* unit, const char* help) {
    const Vec3 v = S{}.*member;
    add(key, "list of 2 or 3 numbers", v.isZero() ? "zero" : "[" + format_vector(v) + "]", unit, "",
        help, [member](const ParamReader& p, const std::string& k, S& s, const ReadContext& c) {
          s.*member = p.vector(k, c.dimension);
        });
    return *this;
  }

  KeyTable& text(const char* key, std::string S::*member, const char* help) {
    add(key, "word", S{}.*member, "", "", help,
        [member](const ParamReader& p, const std::string& k, S& s, const ReadContext&) {
          s.*member = p.text(k);
        });
    return *this;
  }

  KeyTable& names(const char* key, std::vector<std::string> S::*member, const char* help) {
    add(key, "list of names", "[]", "", "", help,
        [member](const ParamReader& p, const std::string& k, S& s, const ReadContext&) {
          s.*member = p.names(k);
        });
    return *this;
  }

  // A key that the caller reads itself (material names, a nested mapping): declared here for the
  // unknown-key check and the reference page.
  KeyTable& other(const char* key, const char* type, const char* default_text, const char* unit,
                  const char* help) {
    add(key, type, default_text, unit, "", help, nullptr);
    return *this;
  }

  // Every key of `inner`, read into the member `part` (shared groups of keys, such as a shape's).
  // The reference page shows them as one row pointing to `see` (where inner's own table is).
  template <class T>
  KeyTable& nest(T S::*part, const KeyTable<T>& inner, const char* see) {
    Key row;
    row.doc = KeyDoc{inner.name() + " keys", "", "", "", "", see, ""};
    row.row_only = true;
    keys_.push_back(std::move(row));
    for (const auto& k : inner.keys_) {
      Key key{k.doc, nullptr, nullptr, nullptr};
      key.hidden = true;
      if (k.required) key.required = [part, f = k.required](const S& s) { return f(s.*part); };
      if (k.applies) key.applies = [part, f = k.applies](const S& s) { return f(s.*part); };
      if (k.read) {
        key.read = [part, f = k.read](const ParamReader& p, const std::string& name, S& s,
                                      const ReadContext& c) { f(p, name, s.*part, c); };
      }
      keys_.push_back(std::move(key));
    }
    return *this;
  }

  // The last key must be given (where its condition holds).
  KeyTable& required() {
    keys_.back().doc.default_text = "required";
    keys_.back().required = [](const S&) { return true; };
    return *this;
  }
  // The last key must be given for the settings `needs` accepts (tested on the keys read before
  // it), `what` naming them; elsewhere it keeps its default.
  KeyTable& required_if(Condition needs, const char* what) {
    keys_.back().doc.default_text += std::string(" (required with ") + what + ")";
    keys_.back().required = std::move(needs);
    return *this;
  }
  // The last key's default depends on the scene: what the page says instead of the initializer.
  KeyTable& default_is(const char* text) {
    keys_.back().doc.default_text = text;
    return *this;
  }
  // The last key is only for the settings that `applies` accepts (tested on the keys read before
  // it); `what` names them ("model: giesekus"), and a key given outside them is an error.
  KeyTable& when(Condition applies, const char* what) {
    keys_.back().applies = std::move(applies);
    keys_.back().doc.condition = what;
    return *this;
  }

  // Reads the keys of p into s, in the order declared; a key absent keeps s's value. `extra`
  // keys are allowed and left to the caller (an effect's `type`).
  void read(const ParamReader& p, S& s, const ReadContext& context = {},
            std::vector<std::string> extra = {}) const {
    check_keys(p, std::move(extra));
    read_values(p, s, context);
  }
  // The two halves of read(): no key but the declared ones and `extra`; the values.
  void check_keys(const ParamReader& p, std::vector<std::string> extra = {}) const {
    for (const auto& k : keys_) {
      if (!k.row_only) extra.push_back(k.doc.name);
    }
    p.expect_keys(extra);
  }
  void read_values(const ParamReader& p, S& s, const ReadContext& context = {}) const {
    for (const auto& k : keys_) {
      if (k.row_only) continue;
      const std::string& key = k.doc.name;
      const bool applies = !k.applies || k.applies(s);
      if (!applies) {
        if (p.has(key)) p.fail(key, "is for " + k.doc.condition);
        continue;
      }
      if (!p.has(key)) {
        if (k.required && k.required(s)) p.fail(key, "missing required key");
        continue;
      }
      if (k.read) k.read(p, key, s, context);
    }
  }

  std::vector<KeyDoc> docs() const {
    std::vector<KeyDoc> out;
    for (const auto& k : keys_) {
      if (!k.hidden) out.push_back(k.doc);
    }
    return out;
  }
  void write_docs(std::ostream& out, const std::string& heading) const {
    write_key_docs(out, heading, help_, docs());
  }

 private:
  template <class>
  friend class KeyTable;
  struct Key {
    KeyDoc doc;
    Condition required;     // null: optional
    Condition applies;      // null: always
    Reader read;            // null: the caller reads it
    bool hidden = false;    // a nested table's key: documented in that table
    bool row_only = false;  // the row standing for a nested table (no key)
  };
  void add(const char* key, std::string type, std::string fallback, const char* unit,
           std::string range, const char* help, Reader read) {
    Key k;
    k.doc = KeyDoc{key, std::move(type), std::move(fallback), unit, std::move(range), help, ""};
    k.read = std::move(read);
    keys_.push_back(std::move(k));
  }
  [[noreturn]] static void fail_range(const ParamReader& p, const std::string& key,
                                      const Range& range) {
    const std::string got = "got " + p.node()[key].template as<std::string>();
    p.fail(key, "must be " + range.text() + " (" +
                    (range.note.empty() ? got : range.note + "; " + got) + ")");
  }
  static std::string format_vector(const Vec3& v) {
    return format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z());
  }

  std::string name_, help_;
  std::vector<Key> keys_;
};

}  // namespace mps
