// PX4 events: xz decompression (liblzma), a small JSON reader for libevents' definitions, libevents'
// message formatting, and the pyulog-style message listing.
#include "logs/ulog_events.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include <lzma.h>

#include "common/input_error.h"

namespace alight::logs {
namespace {

constexpr size_t kMaxJsonBytes = 64u << 20;  // decompressed definitions larger than this are refused
constexpr int kMaxJsonDepth = 64;

// libevents' base types, in this order (the index is what the definitions store).
constexpr const char* kBaseTypes[] = {"uint8_t", "int8_t",   "uint16_t", "int16_t", "uint32_t",
                                      "int32_t", "uint64_t", "int64_t",  "float"};
constexpr int kBaseSize[] = {1, 1, 2, 2, 4, 4, 8, 8, 4};
constexpr int kFloat = 8;

int BaseType(std::string_view name) {
  for (int i = 0; i < 9; ++i)
    if (name == kBaseTypes[i]) return i;
  return -1;
}

// ---- JSON -------------------------------------------------------------------------------------------

struct Json {
  enum Kind : std::uint8_t { kNull, kBool, kNumber, kString, kArray, kObject } kind = kNull;
  bool boolean = false;
  std::string text;         // a string's value, or a number's text
  std::vector<Json> items;  // array
  // An object's members in file order: keys[i] names values[i]. Two vectors, not one of pairs: a
  // std::pair of the still-incomplete Json is refused by libstdc++ under clang (std::vector<Json> is not).
  std::vector<std::string> keys;
  std::vector<Json> values;

  const Json* Get(std::string_view key) const {
    if (kind != kObject) return nullptr;
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == key) return &values[i];
    return nullptr;
  }
  std::string_view Str(std::string_view key) const {
    const Json* v = Get(key);
    return v && v->kind == kString ? std::string_view(v->text) : std::string_view();
  }
};

class JsonReader {
 public:
  JsonReader(std::string_view s, const std::string& source) : s_(s), source_(source) {}

  Json Document() {
    Json v = Value(0);
    Space();
    if (i_ != s_.size()) Fail("text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw common::InputError(source_ + ": events JSON: byte " + std::to_string(i_) + ": " + what);
  }
  void Space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  bool Eat(char c) {
    Space();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void Expect(char c) {
    if (!Eat(c)) Fail(std::string("expected '") + c + "'");
  }
  bool Word(std::string_view w) {
    if (s_.substr(i_, w.size()) != w) return false;
    i_ += w.size();
    return true;
  }

  Json Value(int depth) {
    if (depth > kMaxJsonDepth) Fail("nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    Space();
    if (i_ >= s_.size()) Fail("unexpected end");
    Json v;
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      v.kind = Json::kObject;
      if (Eat('}')) return v;
      do {
        Space();
        if (i_ >= s_.size() || s_[i_] != '"') Fail("expected a member name");
        std::string key = String();
        Expect(':');
        v.keys.push_back(std::move(key));
        v.values.push_back(Value(depth + 1));
      } while (Eat(','));
      Expect('}');
    } else if (c == '[') {
      ++i_;
      v.kind = Json::kArray;
      if (Eat(']')) return v;
      do v.items.push_back(Value(depth + 1));
      while (Eat(','));
      Expect(']');
    } else if (c == '"') {
      v.kind = Json::kString;
      v.text = String();
    } else if (Word("true")) {
      v.kind = Json::kBool;
      v.boolean = true;
    } else if (Word("false")) {
      v.kind = Json::kBool;
    } else if (Word("null")) {
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      const size_t start = i_++;
      while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || std::strchr(".eE+-", s_[i_]))) ++i_;
      v.kind = Json::kNumber;
      v.text.assign(s_.substr(start, i_ - start));
    } else {
      Fail("unexpected character");
    }
    return v;
  }

  unsigned Hex4() {
    if (i_ + 4 > s_.size()) Fail("short \\u escape");
    unsigned u = 0;
    for (int k = 0; k < 4; ++k) {
      const char h = s_[i_++];
      u <<= 4;
      if (h >= '0' && h <= '9')
        u |= h - '0';
      else if (h >= 'a' && h <= 'f')
        u |= h - 'a' + 10;
      else if (h >= 'A' && h <= 'F')
        u |= h - 'A' + 10;
      else
        Fail("bad \\u escape");
    }
    return u;
  }

  static void Utf8(unsigned cp, std::string* out) {
    if (cp < 0x80) {
      *out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      *out += static_cast<char>(0xc0 | (cp >> 6));
      *out += static_cast<char>(0x80 | (cp & 0x3f));
    } else if (cp < 0x10000) {
      *out += static_cast<char>(0xe0 | (cp >> 12));
      *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
      *out += static_cast<char>(0x80 | (cp & 0x3f));
    } else {
      *out += static_cast<char>(0xf0 | (cp >> 18));
      *out += static_cast<char>(0x80 | ((cp >> 12) & 0x3f));
      *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
      *out += static_cast<char>(0x80 | (cp & 0x3f));
    }
  }

  std::string String() {
    ++i_;  // the opening quote
    std::string out;
    while (true) {
      if (i_ >= s_.size()) Fail("unterminated string");
      const char c = s_[i_++];
      if (c == '"') return out;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) Fail("unterminated string");
      const char e = s_[i_++];
      switch (e) {
        case '"':
        case '\\':
        case '/': out += e; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = Hex4();
          if (cp >= 0xd800 && cp < 0xdc00 && s_.substr(i_, 2) == "\\u") {  // a surrogate pair
            const size_t save = i_;
            i_ += 2;
            const unsigned lo = Hex4();
            if (lo >= 0xdc00 && lo < 0xe000)
              cp = 0x10000 + ((cp - 0xd800) << 10) + (lo - 0xdc00);
            else
              i_ = save;
          }
          Utf8(cp, &out);
          break;
        }
        default: Fail(std::string("bad escape \\") + e);
      }
    }
  }

  std::string_view s_;
  const std::string& source_;
  size_t i_ = 0;
};

// Integer of a JSON number or numeric string ("12" keys of version 2); nullopt when it is neither.
std::optional<std::int64_t> JsonInt(std::string_view text) {
  if (text.empty()) return std::nullopt;
  std::int64_t v = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc() && p == text.data() + text.size()) return v;
  std::uint64_t u = 0;  // above INT64_MAX: kept as the same bits
  auto [q, ec2] = std::from_chars(text.data(), text.data() + text.size(), u);
  if (ec2 == std::errc() && q == text.data() + text.size()) return static_cast<std::int64_t>(u);
  return std::nullopt;
}

// A keyed collection: an object of KEY: item (version 2) or an array of items naming their key in
// `key_field` (version 1). Calls f(key, item) in order.
template <typename F>
void ForEachKeyed(const Json* c, const char* key_field, F f) {
  if (!c) return;
  if (c->kind == Json::kObject) {
    for (size_t i = 0; i < c->keys.size(); ++i) f(std::string_view(c->keys[i]), c->values[i]);
  } else if (c->kind == Json::kArray) {
    for (const Json& v : c->items) {
      const Json* k = v.Get(key_field);
      if (k) f(std::string_view(k->text), v);
    }
  }
}

// ---- formatting -------------------------------------------------------------------------------------

// Python's repr() of a float: the shortest digits that round-trip, scientific below 1e-4 and from 1e16.
std::string PyFloatRepr(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  if (v == 0) return std::signbit(v) ? "-0.0" : "0.0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  const std::string_view s(buf, r.ptr - buf);
  const size_t e = s.find('e');
  const bool neg = s[0] == '-';
  std::string digits;
  for (size_t k = neg ? 1 : 0; k < e; ++k)
    if (s[k] != '.') digits += s[k];
  const int exp = std::atoi(std::string(s.substr(e + 1)).c_str());
  std::string out = neg ? "-" : "";
  if (exp < -4 || exp >= 16) {
    out += digits[0];
    if (digits.size() > 1) out += "." + digits.substr(1);
    char eb[16];
    std::snprintf(eb, sizeof eb, "e%c%02d", exp < 0 ? '-' : '+', std::abs(exp));
    return out + eb;
  }
  if (exp < 0) return out + "0." + std::string(-exp - 1, '0') + digits;
  if (static_cast<int>(digits.size()) <= exp + 1)
    return out + digits + std::string(exp + 1 - digits.size(), '0') + ".0";
  return out + digits.substr(0, exp + 1) + "." + digits.substr(exp + 1);
}

std::string Fixed(double v, int decimals) {
  char buf[128];
  const int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  if (n >= 0 && n < static_cast<int>(sizeof buf)) return buf;
  std::string big(static_cast<size_t>(n) + 1, '\0');
  std::snprintf(big.data(), big.size(), "%.*f", decimals, v);
  big.resize(static_cast<size_t>(n));
  return big;
}

struct Number {
  bool is_float = false;
  bool is_signed = false;
  std::int64_t i = 0;  // the integer (unsigned ones as their bits)
  double f = 0;
};

Number LoadNumber(int type, const std::uint8_t* p) {
  Number n;
  switch (type) {
    case 0: n.i = p[0]; break;
    case 1:
      n.i = static_cast<std::int8_t>(p[0]);
      n.is_signed = true;
      break;
    case 2: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      n.i = v;
      break;
    }
    case 3: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      n.i = v;
      n.is_signed = true;
      break;
    }
    case 4: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      n.i = v;
      break;
    }
    case 5: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      n.i = v;
      n.is_signed = true;
      break;
    }
    case 6: {
      std::uint64_t v;
      std::memcpy(&v, p, 8);
      n.i = static_cast<std::int64_t>(v);
      break;
    }
    case 7: {
      std::memcpy(&n.i, p, 8);
      n.is_signed = true;
      break;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      n.f = v;
      n.is_float = true;
      break;
    }
  }
  return n;
}

std::string IntText(const Number& n) {
  return n.is_signed ? std::to_string(n.i) : std::to_string(static_cast<std::uint64_t>(n.i));
}

// Python's str.strip(): the ASCII whitespace and the separators \x1c..\x1f.
std::string Strip(const std::string& s) {
  const auto ws = [](unsigned char c) { return c == ' ' || (c >= '\t' && c <= '\r') || (c >= 0x1c && c <= 0x1f); };
  size_t a = 0, b = s.size();
  while (a < b && ws(s[a])) ++a;
  while (b > a && ws(s[b - 1])) --b;
  return s.substr(a, b - a);
}

bool Lower(char c) { return c >= 'a' && c <= 'z'; }

const char* LevelName(int level) {
  static const char* const kNames[] = {"EMERGENCY", "ALERT", "CRITICAL", "ERROR",    "WARNING",
                                       "NOTICE",    "INFO",  "DEBUG",    "PROTOCOL", "DISABLED"};
  return level >= 0 && level < 10 ? kNames[level] : "UNKNOWN";
}

}  // namespace

// ---- definitions --------------------------------------------------------------------------------------

UlogEventDefinitions UlogEventDefinitions::FromJson(std::string_view json, const std::string& source) {
  const Json doc = JsonReader(json, source).Document();
  const auto fail = [&](const std::string& what) -> void {
    throw common::InputError(source + ": events JSON: " + what);
  };
  if (doc.kind != Json::kObject) fail("the document must be an object");
  const Json* version = doc.Get("version");
  const std::optional<std::int64_t> v = version ? JsonInt(version->text) : std::nullopt;
  if (!v || *v < 1) fail("version (" + (version ? version->text : std::string("none")) + ") must be 1 or more");

  UlogEventDefinitions d;
  // Enums first (an argument names one as NAMESPACE::NAME or, within its component, NAME).
  std::vector<std::pair<std::string, int>> enum_index;
  const Json* components = doc.Get("components");
  ForEachKeyed(components, "component_id", [&](std::string_view, const Json& comp) {
    const std::string ns(comp.Str("namespace"));
    ForEachKeyed(comp.Get("enums"), "name", [&](std::string_view name, const Json& e) {
      Enum en;
      en.type = BaseType(e.Str("type"));
      if (en.type < 0) return;
      const Json* bf = e.Get("is_bitfield");
      en.is_bitfield = bf && bf->kind == Json::kBool && bf->boolean;
      ForEachKeyed(e.Get("entries"), "value", [&](std::string_view value, const Json& entry) {
        if (const auto iv = JsonInt(value))
          en.entries.emplace_back(static_cast<std::uint64_t>(*iv), std::string(entry.Str("description")));
      });
      enum_index.emplace_back(ns + "::" + std::string(name), static_cast<int>(d.enums_.size()));
      d.enums_.push_back(std::move(en));
    });
  });
  std::sort(enum_index.begin(), enum_index.end());
  const auto find_enum = [&](const std::string& name) {
    const auto it = std::lower_bound(enum_index.begin(), enum_index.end(), std::make_pair(name, -1));
    return it != enum_index.end() && it->first == name ? it->second : -1;
  };

  ForEachKeyed(components, "component_id", [&](std::string_view comp_key, const Json& comp) {
    const auto comp_id = JsonInt(comp_key);
    if (!comp_id) return;
    const std::string ns(comp.Str("namespace"));
    ForEachKeyed(comp.Get("event_groups"), "name", [&](std::string_view group, const Json& g) {
      ForEachKeyed(g.Get("events"), "sub_id", [&](std::string_view sub_key, const Json& e) {
        const auto sub_id = JsonInt(sub_key);
        if (!sub_id) return;
        Event ev;
        ev.id = static_cast<std::uint32_t>(((*comp_id & 0xff) << 24) | (*sub_id & 0xffffff));
        ev.group = group;
        ev.name = e.Str("name");
        ev.message = e.Str("message");
        if (const Json* args = e.Get("arguments"); args && args->kind == Json::kArray) {
          for (const Json& a : args->items) {
            const std::string type(a.Str("type"));
            Argument arg;
            arg.type = BaseType(type);
            if (arg.type < 0) {
              arg.enum_index = find_enum(type.find("::") != std::string::npos ? type : ns + "::" + type);
              if (arg.enum_index < 0)
                ev.valid = false;
              else
                arg.type = d.enums_[arg.enum_index].type;
            }
            ev.arguments.push_back(arg);
          }
        }
        d.events_.push_back(std::move(ev));
      });
    });
  });
  // The first definition of an id wins (components, groups and events in file order), as in libevents.
  std::stable_sort(d.events_.begin(), d.events_.end(), [](const Event& a, const Event& b) { return a.id < b.id; });
  return d;
}

UlogEventDefinitions UlogEventDefinitions::FromXz(std::string_view xz, const std::string& source) {
  lzma_stream s = LZMA_STREAM_INIT;
  if (lzma_stream_decoder(&s, 256u << 20, LZMA_CONCATENATED) != LZMA_OK)
    throw common::InputError(source + ": events definitions: cannot start the xz decoder");
  const std::unique_ptr<lzma_stream, void (*)(lzma_stream*)> guard(&s, lzma_end);
  s.next_in = reinterpret_cast<const std::uint8_t*>(xz.data());
  s.avail_in = xz.size();
  std::string out;
  lzma_ret r = LZMA_OK;
  while (r == LZMA_OK) {
    const size_t have = out.size();
    if (have >= kMaxJsonBytes)
      throw common::InputError(source + ": events definitions: decompressed size exceeds " +
                               std::to_string(kMaxJsonBytes >> 20) + " MiB");
    out.resize(have + std::max<size_t>(1 << 16, have));
    s.next_out = reinterpret_cast<std::uint8_t*>(out.data() + have);
    s.avail_out = out.size() - have;
    r = lzma_code(&s, LZMA_FINISH);
    out.resize(out.size() - s.avail_out);
  }
  if (r != LZMA_STREAM_END)
    throw common::InputError(source + ": events definitions: xz data (" + std::to_string(xz.size()) +
                             " bytes) do not decompress (liblzma error " + std::to_string(static_cast<int>(r)) + ")");
  return FromJson(out, source);
}

std::optional<UlogEventDefinitions> UlogEventDefinitions::FromLog(const Ulog& log) {
  const auto parts = log.info_multiple.find("metadata_events");
  const auto sha = log.info.find("metadata_events_sha256");
  if (parts == log.info_multiple.end() || parts->second.empty() || sha == log.info.end()) return std::nullopt;
  const std::string& hash = sha->second.bytes;
  if (hash.empty() || hash.size() > 64 ||
      !std::all_of(hash.begin(), hash.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)); }))
    return std::nullopt;
  std::string xz;
  for (const UlogValue& v : parts->second.front()) xz += v.bytes;
  return FromXz(xz, log.source);
}

std::string UlogEventDefinitions::DisplayValue(const Argument& a, const std::uint8_t* p, int decimals) const {
  const Number n = LoadNumber(a.type, p);
  if (a.enum_index < 0 || n.is_float) {
    const double v = n.is_float    ? n.f
                     : n.is_signed ? static_cast<double>(n.i)
                                   : static_cast<double>(static_cast<std::uint64_t>(n.i));
    if (decimals >= 0) return Fixed(v, decimals);
    return n.is_float ? PyFloatRepr(n.f) : IntText(n);
  }
  const Enum& e = enums_[a.enum_index];
  const auto bits = static_cast<std::uint64_t>(n.i);
  if (e.is_bitfield) {
    std::string out;
    for (int b = 0; b < kBaseSize[e.type] * 8; ++b) {
      const std::uint64_t bit = std::uint64_t{1} << b;
      if (!(bits & bit)) continue;
      if (!out.empty()) out += '|';
      const auto it = std::find_if(e.entries.begin(), e.entries.end(), [&](const auto& en) { return en.first == bit; });
      out += it != e.entries.end() ? it->second : "(unknown: " + IntText(n) + ")";
    }
    return out;
  }
  for (const auto& [value, description] : e.entries)
    if (value == bits) return description;
  return "(unknown: " + IntText(n) + ")";
}

std::optional<std::string> UlogEventDefinitions::Format(std::uint32_t id, const std::uint8_t* args, size_t args_size,
                                                        std::string* group) const {
  const auto it =
      std::lower_bound(events_.begin(), events_.end(), id, [](const Event& e, std::uint32_t v) { return e.id < v; });
  if (it == events_.end() || it->id != id || !it->valid) return std::nullopt;
  const Event& ev = *it;
  if (group) *group = ev.group;
  // Where each argument starts in the argument bytes.
  std::vector<size_t> at;
  size_t offset = 0;
  for (const Argument& a : ev.arguments) {
    at.push_back(offset);
    offset += kBaseSize[a.type];
  }
  if (offset > args_size) return std::nullopt;  // more arguments than the event carries

  std::string msg = ev.message;
  size_t i = 0;
  while (i < msg.size()) {
    const char c = msg[i];
    if (c == '\\') {  // an escaped character: drop the backslash, keep the next as it is
      msg.erase(i, 1);
      ++i;
      continue;
    }
    if (c == '<') {
      // <TAG[ ATTR="VALUE"]>CONTENT</TAG>, CONTENT at least one character.
      size_t k = i + 1;
      while (k < msg.size() && Lower(msg[k])) ++k;
      const std::string tag = msg.substr(i + 1, k - i - 1);
      std::optional<std::string> attr;
      if (!tag.empty() && k < msg.size() && msg[k] == ' ') {
        size_t a = k + 1;
        while (a < msg.size() && Lower(msg[a])) ++a;
        if (a > k + 1 && a + 1 < msg.size() && msg[a] == '=' && msg[a + 1] == '"') {
          const size_t close = msg.find('"', a + 2);
          if (close != std::string::npos) {
            attr = msg.substr(a + 2, close - a - 2);
            k = close + 1;
          }
        }
      }
      if (tag.empty() || k >= msg.size() || msg[k] != '>' || k + 1 >= msg.size()) {
        ++i;
        continue;
      }
      const size_t content_start = k + 1;
      const std::string end_tag = "</" + tag + ">";
      const size_t end = msg.find(end_tag, content_start);
      if (end == std::string::npos) {
        ++i;
        continue;
      }
      std::string content = msg.substr(content_start, end - content_start);
      size_t skip = 0;
      if (tag == "profile") {
        const std::string profile = attr.value_or("");
        const bool remove = !profile.empty() && profile[0] == '!' ? profile.substr(1) == "dev" : profile != "dev";
        if (remove) content.clear();
      } else if (tag == "a") {
        if (attr) content = *attr;  // the URL (the content itself when there is no href)
        skip = content.size();
      } else if (tag == "param") {
        skip = content.size();
      } else {
        content.clear();  // unknown tags are dropped with their content
      }
      msg.replace(i, end + end_tag.size() - i, content);
      i += skip;
      continue;
    }
    if (c == '{') {
      const size_t close = msg.find('}', i);
      if (close == std::string::npos) {
        ++i;
        continue;
      }
      // {INDEX[:[.DECIMALS]][UNIT]}, INDEX from 1.
      const std::string spec = msg.substr(i + 1, close - i - 1);
      size_t k = 0;
      while (k < spec.size() && std::isdigit(static_cast<unsigned char>(spec[k]))) ++k;
      const size_t digits_end = k;
      int decimals = -1;
      if (k < spec.size() && spec[k] == ':') {
        ++k;
        if (k + 1 < spec.size() && spec[k] == '.' && std::isdigit(static_cast<unsigned char>(spec[k + 1]))) {
          size_t d = k + 1;
          while (d < spec.size() && std::isdigit(static_cast<unsigned char>(spec[d]))) ++d;
          decimals = d - (k + 1) > 3 ? 999 : std::stoi(spec.substr(k + 1, d - k - 1));
          k = d;
        }
      }
      const std::string unit = spec.substr(k);
      const bool unit_ok =
          unit.empty() || unit == "m" || unit == "m_v" || unit == "m/s" || unit == "m^2" || unit == "C";
      const size_t index = digits_end == 0 || digits_end > 6 ? 0 : std::stoul(spec.substr(0, digits_end));
      if (!unit_ok || index < 1 || index > ev.arguments.size() || decimals > 200) {
        ++i;
        continue;
      }
      std::string value = DisplayValue(ev.arguments[index - 1], args + at[index - 1], decimals);
      if (!unit.empty()) value += " " + (unit == "m_v" ? std::string("m") : unit);
      msg.replace(i, close + 1 - i, value);
      i += value.size();
      continue;
    }
    ++i;
  }
  return Strip(msg);
}

// ---- the log's events and messages ----------------------------------------------------------------------

std::vector<UlogEvent> DecodeUlogEvents(const Ulog& log, const UlogEventDefinitions* defs) {
  std::vector<UlogEvent> out;
  const UlogTopic* t = log.Find("event");
  if (!t) return out;
  const UlogField* id = t->Find("id");
  const UlogField* levels = t->Find("log_levels");
  if (!id || !levels || t->timestamp_field < 0) return out;
  std::vector<const UlogField*> args;
  for (int k = 0;; ++k) {
    const UlogField* f = t->Find("arguments[" + std::to_string(k) + "]");
    if (!f) break;
    args.push_back(f);
  }
  const std::vector<std::uint64_t> ts = t->Timestamps();
  std::vector<std::uint8_t> bytes(args.size());
  out.reserve(t->size());
  for (size_t i = 0; i < t->size(); ++i) {
    UlogEvent e;
    e.timestamp = ts[i];
    e.id = static_cast<std::uint32_t>(t->Value(i, *id));
    e.log_level = (static_cast<int>(t->Value(i, *levels)) >> 4) & 0xf;
    for (size_t k = 0; k < args.size(); ++k) bytes[k] = t->Sample(i)[args[k]->offset];
    std::optional<std::string> m = defs ? defs->Format(e.id, bytes.data(), bytes.size(), &e.group) : std::nullopt;
    e.message = m ? std::move(*m) : "[Unknown event with ID " + std::to_string(e.id) + "]";
    if (!m) e.group.clear();
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<UlogMessage> UlogMessages(const Ulog& log, const UlogEventDefinitions* fallback) {
  std::vector<UlogMessage> out;
  const bool px4 = log.InfoString("sys_name") == "PX4";
  if (px4) {
    const UlogTopic* t = log.Find("event");
    if (t && t->size() > 0) {
      const std::optional<UlogEventDefinitions> own = UlogEventDefinitions::FromLog(log);
      for (UlogEvent& e : DecodeUlogEvents(log, own ? &*own : fallback)) {
        if (e.log_level >= 8) continue;
        const bool known = !e.group.empty();
        if (known && e.group != "default") continue;  // only the default group is listed
        out.push_back({e.timestamp, LevelName(e.log_level), std::move(e.message), true});
      }
    }
  }
  for (const UlogLogged& m : log.logged) {
    if (m.tag) continue;
    if (px4 && !m.message.empty() && m.message.back() == '\t') continue;
    out.push_back(
        {m.timestamp, m.level >= '0' && m.level <= '7' ? LevelName(m.level - '0') : "UNKNOWN", m.message, false});
  }
  if (px4)
    std::stable_sort(out.begin(), out.end(),
                     [](const UlogMessage& a, const UlogMessage& b) { return a.timestamp < b.timestamp; });
  return out;
}

}  // namespace alight::logs
