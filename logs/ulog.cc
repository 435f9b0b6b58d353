// The ULog parser: one pass over the bytes in memory; data samples stay in the file's bytes (a topic
// keeps their offsets), and definitions are read as views into those bytes, so parsing costs little
// more than reading the file.
#include "logs/ulog.h"

#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "common/input_error.h"

namespace alight::logs {
namespace {

static_assert(std::endian::native == std::endian::little, "the ULog reader assumes a little-endian host");

constexpr std::uint8_t kMagic[7] = {0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35};
constexpr std::uint8_t kSync[8] = {0x2f, 0x73, 0x13, 0x20, 0x25, 0x0c, 0xbb, 0x12};
constexpr std::uint32_t kMaxSampleSize = 65535;  // a data message cannot carry more
constexpr int kMaxNesting = 16;                  // nested type depth
constexpr int kMaxFlattenSteps = 2000000;        // fields visited flattening all subscriptions of a file
constexpr size_t kMaxWarnings = 50;              // further warnings are counted, not kept

template <typename T>
T Load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

std::optional<UlogType> BasicType(std::string_view name) {
  static const std::pair<const char*, UlogType> kTypes[] = {
      {"int8_t", UlogType::kInt8},     {"uint8_t", UlogType::kUint8},   {"int16_t", UlogType::kInt16},
      {"uint16_t", UlogType::kUint16}, {"int32_t", UlogType::kInt32},   {"uint32_t", UlogType::kUint32},
      {"int64_t", UlogType::kInt64},   {"uint64_t", UlogType::kUint64}, {"float", UlogType::kFloat},
      {"double", UlogType::kDouble},   {"bool", UlogType::kBool},       {"char", UlogType::kChar}};
  for (const auto& [n, t] : kTypes)
    if (name == n) return t;
  return std::nullopt;
}

double LoadAsDouble(const std::uint8_t* p, UlogType type) {
  switch (type) {
    case UlogType::kInt8: return Load<std::int8_t>(p);
    case UlogType::kUint8: return Load<std::uint8_t>(p);
    case UlogType::kInt16: return Load<std::int16_t>(p);
    case UlogType::kUint16: return Load<std::uint16_t>(p);
    case UlogType::kInt32: return Load<std::int32_t>(p);
    case UlogType::kUint32: return Load<std::uint32_t>(p);
    case UlogType::kInt64: return static_cast<double>(Load<std::int64_t>(p));
    case UlogType::kUint64: return static_cast<double>(Load<std::uint64_t>(p));
    case UlogType::kFloat: return Load<float>(p);
    case UlogType::kDouble: return Load<double>(p);
    case UlogType::kBool: return *p ? 1.0 : 0.0;
    case UlogType::kChar: return static_cast<std::int8_t>(*p);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::uint64_t LoadAsU64(const std::uint8_t* p, UlogType type) {
  switch (type) {
    case UlogType::kUint64:
    case UlogType::kInt64: return Load<std::uint64_t>(p);
    case UlogType::kUint32:
    case UlogType::kInt32: return Load<std::uint32_t>(p);
    case UlogType::kUint16:
    case UlogType::kInt16: return Load<std::uint16_t>(p);
    case UlogType::kUint8:
    case UlogType::kInt8:
    case UlogType::kBool:
    case UlogType::kChar: return *p;
    case UlogType::kFloat: {
      const double v = Load<float>(p);
      return v > 0 && v < 1.8e19 ? static_cast<std::uint64_t>(v) : 0;
    }
    case UlogType::kDouble: {
      const double v = Load<double>(p);
      return v > 0 && v < 1.8e19 ? static_cast<std::uint64_t>(v) : 0;
    }
  }
  return 0;
}

std::string Hex(const std::uint8_t* p, size_t n) {
  std::string s;
  char b[4];
  for (size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, i ? " %02x" : "%02x", p[i]);
    s += b;
  }
  return s;
}

std::string TypeChar(std::uint8_t t) {
  if (t >= 0x20 && t < 0x7f) return std::string("'") + static_cast<char>(t) + "'";
  char b[8];
  std::snprintf(b, sizeof b, "0x%02x", t);
  return b;
}

// One field of a format message: "type[array] name" (views into the file's bytes).
struct FormatField {
  std::string_view type;  // without the array suffix
  std::string_view name;
  int array = 1;  // 1 also for a plain field (and, as pyulog reads it, for "[0]")
  bool is_array = false;
  std::optional<UlogType> basic;  // the scalar type, or none for a nested type
};

// What a data message for one message id needs (kept apart from UlogTopic so the hot path stays small).
struct IdSlot {
  int topic = -1;                            // index in Ulog::topics, -1: no subscription
  std::uint32_t min_size = 0, max_size = 0;  // [bytes] sample_size, padded_size
  std::int32_t ts_offset = -1;               // [bytes] of the timestamp field, -1: none
  UlogType ts_type = UlogType::kUint64;
};

class Parser {
 public:
  Parser(std::shared_ptr<const std::vector<std::uint8_t>> bytes, Ulog* out)
      : bytes_(std::move(bytes)), d_(bytes_->data()), size_(bytes_->size()), u_(*out) {}

  void Run() {
    ReadHeader();
    formats_.reserve(512);
    format_fields_.reserve(4096);
    size_t pos = 16;
    size_t seg_end = size_;
    size_t next_offset = 0;  // index into u_.appended_offsets of the next segment
    bool first = true;
    while (true) {
      if (pos + 3 > seg_end || pos + 3 + Load<std::uint16_t>(d_ + pos) > seg_end) {
        if (seg_end < size_) {  // the data before an appended offset ends here: go on at the offset
          pos = seg_end;
          ++next_offset;
          seg_end = next_offset < u_.appended_offsets.size() ? u_.appended_offsets[next_offset] : size_;
          continue;
        }
        if (pos < size_) {
          u_.truncated = true;
          Warn(pos, pos + 3 > size_ ? "file ends inside a message header (" + std::to_string(size_ - pos) +
                                          " bytes left): truncated, read up to here"
                                    : "message " + TypeChar(d_[pos + 2]) + " of " +
                                          std::to_string(Load<std::uint16_t>(d_ + pos)) + " bytes runs past the end (" +
                                          std::to_string(size_) + " bytes): truncated, read up to here");
        }
        break;
      }
      const std::uint16_t msg_size = Load<std::uint16_t>(d_ + pos);
      const std::uint8_t type = d_[pos + 2];
      const std::uint8_t* p = d_ + pos + 3;
      if (type == 'B') {
        FlagBits(p, msg_size, pos, first);
        if ((u_.incompat_flags[0] & 1) && !u_.appended_offsets.empty()) seg_end = u_.appended_offsets[0];
      } else if (type == 'D') {
        Data(p, msg_size, pos);
      } else if (!Other(type, p, msg_size, pos)) {
        // A damaged header: resynchronise on the next sync message, as PX4's tools do.
        const size_t found = FindSync(pos + 1);
        if (found == 0) {
          Warn(pos, "damaged message header (type " + TypeChar(type) + ", size " + std::to_string(msg_size) +
                        ") and no sync message after it: stopped reading here");
          break;
        }
        Warn(pos, "damaged message header (type " + TypeChar(type) + ", size " + std::to_string(msg_size) +
                      "): skipped " + std::to_string(found - pos) + " bytes to the next sync message");
        u_.corrupt = true;
        pos = found;
        first = false;
        continue;
      }
      first = false;
      pos += 3 + msg_size;
    }
    if (dropped_warnings_)
      u_.warnings.push_back(u_.source + ": " + std::to_string(dropped_warnings_) + " more warnings not listed");
  }

 private:
  [[noreturn]] void Fail(size_t offset, const std::string& what) {
    throw common::InputError(u_.source + ": byte " + std::to_string(offset) + ": " + what);
  }
  // Warnings quote the file's bytes too: escaped like common::InputError's messages, so each stays one line.
  void Warn(size_t offset, const std::string& what) {
    if (u_.warnings.size() < kMaxWarnings)
      u_.warnings.push_back(common::InputError(u_.source + ": byte " + std::to_string(offset) + ": " + what).what());
    else
      ++dropped_warnings_;
  }
  void Corrupt(size_t offset, const std::string& what) {
    u_.corrupt = true;
    Warn(offset, what + ": message skipped");
  }

  void ReadHeader() {
    const size_t n = size_ < 7 ? size_ : 7;
    if (n < 7 || std::memcmp(d_, kMagic, 7) != 0)
      Fail(0, "magic (" + (n ? Hex(d_, n) : std::string("empty file")) +
                  ") must be 55 4c 6f 67 01 12 35: not a ULog file (it starts with 'ULog' 01 12 35)");
    if (size_ < 16) Fail(0, "header (" + std::to_string(size_) + " bytes) must be 16 bytes: file too short");
    u_.version = d_[7];
    u_.start_timestamp = Load<std::uint64_t>(d_ + 8);
    u_.last_timestamp = u_.start_timestamp;
    if (u_.version > 1) Warn(7, "version (" + std::to_string(u_.version) + ") is newer than 1: read as version 1");
  }

  void FlagBits(const std::uint8_t* p, size_t n, size_t pos, bool first) {
    if (!first) Warn(pos, "flag bits message is not the first message: applied anyway");
    if (n < 40) Fail(pos, "flag bits message size (" + std::to_string(n) + ") must be at least 40 bytes");
    std::memcpy(u_.compat_flags, p, 8);
    std::memcpy(u_.incompat_flags, p + 8, 8);
    for (int i = 0; i < 8; ++i) {
      const std::uint8_t unknown = i == 0 ? u_.incompat_flags[0] & ~1u : u_.incompat_flags[i];
      if (unknown) {
        char b[8];
        std::snprintf(b, sizeof b, "0x%02x", u_.incompat_flags[i]);
        Fail(pos + 3 + 8 + i, "incompat_flags[" + std::to_string(i) + "] (" + b +
                                  ") sets unknown incompatible bits: this reader knows only DATA_APPENDED "
                                  "(incompat_flags[0] bit 0) and cannot parse the log");
      }
    }
    u_.appended_offsets.clear();
    std::uint64_t last = pos + 3 + n;
    for (int i = 0; i < 3; ++i) {
      const std::uint64_t off = Load<std::uint64_t>(p + 16 + 8 * i);
      if (off == 0) continue;
      if (!(u_.incompat_flags[0] & 1)) continue;
      if (off < last || off > size_) {
        Warn(pos + 3 + 16 + 8 * i, "appended offset " + std::to_string(off) + " is outside (" + std::to_string(last) +
                                       ", " + std::to_string(size_) + "]: ignored");
        continue;
      }
      u_.appended_offsets.push_back(off);
      last = off;
    }
  }

  // The hot path: one data sample.
  void Data(const std::uint8_t* p, size_t n, size_t pos) {
    if (n < 2) return Corrupt(pos, "data message of " + std::to_string(n) + " bytes has no message id");
    const std::uint16_t id = Load<std::uint16_t>(p);
    const IdSlot* s = id < slots_.size() ? &slots_[id] : nullptr;
    const int ti = s ? s->topic : -1;
    if (ti < 0) {
      u_.corrupt = true;
      if (unknown_ids_.insert(id).second)
        Warn(pos,
             "data for message id " + std::to_string(id) + " with no subscription: skipped (file most likely damaged)");
      return;
    }
    const size_t len = n - 2;
    if (len < s->min_size || len > s->max_size) {
      const UlogTopic& t = u_.topics[ti];
      u_.corrupt = true;
      if (bad_size_topics_.insert(ti).second)
        Warn(pos, "data for '" + t.name + "' of " + std::to_string(len) + " bytes, expected " +
                      std::to_string(t.sample_size) + ": skipped");
      return;
    }
    u_.topics[ti].offsets.push_back(static_cast<size_t>(p + 2 - d_));
    if (s->ts_offset >= 0) {
      const std::uint8_t* q = p + 2 + s->ts_offset;
      const std::uint64_t ts = s->ts_type == UlogType::kUint64 ? Load<std::uint64_t>(q) : LoadAsU64(q, s->ts_type);
      if (ts > u_.last_timestamp) u_.last_timestamp = ts;
    }
  }

  // Every other message type. False for a damaged header (unknown type with an implausible size).
  bool Other(std::uint8_t type, const std::uint8_t* p, size_t n, size_t pos) {
    switch (type) {
      case 'F': Format(p, n, pos); return true;
      case 'I':
      case 'M':
      case 'P':
      case 'Q': Info(type, p, n, pos); return true;
      case 'A':
        definitions_ = false;
        Subscribe(p, n, pos);
        return true;
      case 'R':
        if (n < 2)
          Corrupt(pos, "remove-subscription message of " + std::to_string(n) + " bytes");
        else if (Load<std::uint16_t>(p) < slots_.size())
          slots_[Load<std::uint16_t>(p)].topic = -1;
        return true;
      case 'L':
      case 'C': {
        definitions_ = false;
        const size_t head = type == 'L' ? 9 : 11;
        if (n < head) {
          Corrupt(pos, "logged string of " + std::to_string(n) + " bytes");
          return true;
        }
        UlogLogged m;
        m.level = p[0];
        if (type == 'C') m.tag = Load<std::uint16_t>(p + 1);
        m.timestamp = Load<std::uint64_t>(p + head - 8);
        m.message.assign(reinterpret_cast<const char*>(p + head), n - head);
        u_.logged.push_back(std::move(m));
        return true;
      }
      case 'O':
        if (n < 2)
          Corrupt(pos, "dropout message of " + std::to_string(n) + " bytes");
        else
          u_.dropouts.push_back({u_.last_timestamp, Load<std::uint16_t>(p)});
        return true;
      case 'S': ++u_.sync_count; return true;
      default:
        if (type == 0 || n == 0 || n > 10000) return false;
        if (unknown_types_.insert(type).second)
          Warn(pos, "unknown message type " + TypeChar(type) + " (" + std::to_string(n) + " bytes): skipped");
        return true;
    }
  }

  size_t FindSync(size_t from) const {
    for (size_t i = from; i + 8 <= size_; ++i) {
      const void* hit = std::memchr(d_ + i, kSync[0], size_ - i);
      if (!hit) return 0;
      i = static_cast<const std::uint8_t*>(hit) - d_;
      if (i + 8 <= size_ && std::memcmp(d_ + i, kSync, 8) == 0) return i + 8;
    }
    return 0;
  }

  void Format(const std::uint8_t* p, size_t n, size_t pos) {
    const std::string_view s(reinterpret_cast<const char*>(p), n);
    const size_t colon = s.find(':');
    if (colon == std::string_view::npos || colon == 0)
      Fail(pos, "format (" + std::string(s.substr(0, 60)) + ") must read NAME:TYPE FIELD;...");
    const std::string_view name = s.substr(0, colon);
    const size_t stop = s.find(':', colon + 1);
    const std::string_view body =
        s.substr(colon + 1, stop == std::string_view::npos ? std::string_view::npos : stop - colon - 1);
    const auto begin = static_cast<std::uint32_t>(format_fields_.size());
    size_t start = 0;
    while (start < body.size()) {
      size_t semi = body.find(';', start);
      if (semi == std::string_view::npos) semi = body.size();
      const std::string_view item = body.substr(start, semi - start);
      start = semi + 1;
      if (item.empty()) continue;
      const size_t space = item.find(' ');
      if (space == std::string_view::npos || space == 0 || space + 1 >= item.size())
        Fail(pos, "format '" + std::string(name) + "' field (" + std::string(item) + ") must read TYPE NAME");
      FormatField f;
      std::string_view type = item.substr(0, space);
      const size_t end_name = item.find(' ', space + 1);
      f.name =
          item.substr(space + 1, end_name == std::string_view::npos ? std::string_view::npos : end_name - space - 1);
      const size_t bracket = type.find('[');
      if (bracket != std::string_view::npos) {
        const size_t close = type.find(']', bracket);
        const std::string_view digits =
            close == std::string_view::npos ? std::string_view() : type.substr(bracket + 1, close - bracket - 1);
        int count = 0;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), count);
        if (digits.empty() || digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string_view::npos ||
            ec != std::errc() || end != digits.data() + digits.size() || count > 65535)
          Fail(pos, "format '" + std::string(name) + "' field type (" + std::string(type) +
                        ") must be TYPE or TYPE[N] with N <= 65535");
        f.array = std::max(1, count);
        f.is_array = count > 1;
        type = type.substr(0, bracket);
      }
      if (type.empty()) Fail(pos, "format '" + std::string(name) + "' field (" + std::string(item) + ") has no type");
      f.type = type;
      f.basic = BasicType(type);
      format_fields_.push_back(f);
    }
    formats_[name] = {begin, static_cast<std::uint32_t>(format_fields_.size()) - begin};
  }

  // Info, multi-info, parameter and default parameter: [is_continued | default_types] key_len "type key" value.
  void Info(std::uint8_t type, const std::uint8_t* p, size_t n, size_t pos) {
    size_t i = 0;
    int extra = 0;
    if (type == 'M' || type == 'Q') {
      if (n < 1) return Corrupt(pos, std::string("message ") + TypeChar(type) + " is empty");
      extra = p[0];
      i = 1;
    }
    if (i + 1 > n) return Corrupt(pos, "message " + TypeChar(type) + " has no key length");
    const size_t key_len = p[i++];
    if (i + key_len > n)
      return Corrupt(pos, "message " + TypeChar(type) + " key length (" + std::to_string(key_len) + ") exceeds its " +
                              std::to_string(n) + " bytes");
    const std::string_view key(reinterpret_cast<const char*>(p + i), key_len);
    i += key_len;
    const size_t space = key.find(' ');
    if (space == std::string_view::npos || space == 0)
      return Corrupt(pos, "message " + TypeChar(type) + " key (" + std::string(key) + ") must read TYPE NAME");
    const size_t end_name = key.find(' ', space + 1);
    const std::string_view name =
        key.substr(space + 1, end_name == std::string_view::npos ? std::string_view::npos : end_name - space - 1);
    UlogValue v{std::string(key.substr(0, space)), std::string(reinterpret_cast<const char*>(p + i), n - i)};
    if (type == 'I') {
      Put(&u_.info, name, std::move(v));
    } else if (type == 'M') {
      auto it = u_.info_multiple.find(name);
      if (it == u_.info_multiple.end())
        it = u_.info_multiple.emplace(std::string(name), std::vector<std::vector<UlogValue>>()).first;
      auto& lists = it->second;
      if (extra && !lists.empty())
        lists.back().push_back(std::move(v));
      else
        lists.push_back({std::move(v)});
    } else if (type == 'P') {
      if (definitions_)
        Put(&u_.parameters, name, std::move(v));
      else
        u_.parameter_changes.push_back({u_.last_timestamp, std::string(name), std::move(v)});
    } else {
      u_.default_parameters.push_back({std::string(name), extra, std::move(v)});
    }
  }

  // Sets map[name]: PX4 writes parameters in name order, so most go at the end without a search.
  static void Put(std::map<std::string, UlogValue, std::less<>>* m, std::string_view name, UlogValue v) {
    if (m->empty() || m->rbegin()->first < name) {
      m->emplace_hint(m->end(), std::string(name), std::move(v));
      return;
    }
    const auto it = m->find(name);
    if (it != m->end())
      it->second = std::move(v);
    else
      m->emplace(std::string(name), std::move(v));
  }

  void Subscribe(const std::uint8_t* p, size_t n, size_t pos) {
    if (n < 3) Fail(pos, "subscription message size (" + std::to_string(n) + ") must be at least 3 bytes");
    UlogTopic t;
    t.multi_id = p[0];
    t.msg_id = Load<std::uint16_t>(p + 1);
    t.name.assign(reinterpret_cast<const char*>(p + 3), n - 3);
    if (static_cast<size_t>(t.msg_id) >= slots_.size()) slots_.resize(t.msg_id + 1);
    std::uint32_t offset = 0;
    name_buffer_.clear();
    Flatten(t.name, 0, pos, &t.fields, &offset);
    t.padded_size = offset;
    while (!t.fields.empty() && t.fields.back().name.rfind("_padding", 0) == 0) t.fields.pop_back();
    t.sample_size = t.fields.empty() ? 0 : t.fields.back().offset + UlogTypeSize(t.fields.back().type);
    for (size_t k = 0; k < t.fields.size(); ++k)
      if (t.fields[k].name == "timestamp") t.timestamp_field = static_cast<int>(k);
    // A topic subscribed again (after a removal, or in appended data) keeps its samples.
    const auto [it, added] = topic_of_name_.try_emplace({t.name, t.multi_id}, static_cast<int>(u_.topics.size()));
    int index = static_cast<int>(u_.topics.size());
    if (!added) {
      UlogTopic& o = u_.topics[it->second];
      if (o.sample_size == t.sample_size && o.fields.size() == t.fields.size()) {
        o.msg_id = t.msg_id;
        index = it->second;
      } else {
        it->second = index;  // a new layout: a new topic of that name
      }
    }
    const UlogTopic& kept = index < static_cast<int>(u_.topics.size()) ? u_.topics[index] : t;
    IdSlot& slot = slots_[t.msg_id];
    slot.topic = index;
    slot.min_size = kept.sample_size;
    slot.max_size = kept.padded_size;
    slot.ts_offset =
        kept.timestamp_field >= 0 ? static_cast<std::int32_t>(kept.fields[kept.timestamp_field].offset) : -1;
    slot.ts_type = kept.timestamp_field >= 0 ? kept.fields[kept.timestamp_field].type : UlogType::kUint64;
    if (index < static_cast<int>(u_.topics.size())) return;
    t.bytes = bytes_;
    t.offsets.reserve(256);
    u_.topics.push_back(std::move(t));
  }

  // Appends the scalar fields of `type` to `out`, named name_buffer_ + field name (the buffer is
  // restored on return, so names are built without temporaries).
  void Flatten(std::string_view type, int depth, size_t pos, std::vector<UlogField>* out, std::uint32_t* offset) {
    const auto it = formats_.find(type);
    if (it == formats_.end()) Fail(pos, "type '" + std::string(type) + "' (in subscription) has no format message");
    if (depth > kMaxNesting)
      Fail(pos, "type '" + std::string(type) + "' nests deeper than " + std::to_string(kMaxNesting) + " levels");
    const size_t base = name_buffer_.size();
    for (std::uint32_t j = it->second.begin; j < it->second.begin + it->second.count; ++j) {
      const FormatField& f = format_fields_[j];  // (Flatten adds no formats: the reference stays valid)
      for (int k = 0; k < f.array; ++k) {
        if (++flatten_steps_ > kMaxFlattenSteps)
          Fail(pos, "subscriptions expand to more than " + std::to_string(kMaxFlattenSteps) +
                        " fields in all (at type '" + std::string(type) + "')");
        name_buffer_.resize(base);
        name_buffer_ += f.name;
        if (f.is_array) {
          char b[16];
          const auto r = std::to_chars(b, b + sizeof b, k);
          name_buffer_ += '[';
          name_buffer_.append(b, r.ptr);
          name_buffer_ += ']';
        }
        if (f.basic) {
          out->push_back({name_buffer_, *f.basic, *offset});
          *offset += UlogTypeSize(*f.basic);
          if (*offset > kMaxSampleSize)
            Fail(pos, "subscription to '" + std::string(type) + "' has samples larger (" + std::to_string(*offset) +
                          " bytes) than a message can carry (65535)");
        } else {
          name_buffer_ += '.';
          Flatten(f.type, depth + 1, pos, out, offset);
        }
      }
    }
    name_buffer_.resize(base);
  }

  std::shared_ptr<const std::vector<std::uint8_t>> bytes_;
  const std::uint8_t* d_;
  size_t size_;
  Ulog& u_;
  bool definitions_ = true;
  struct FormatRange {
    std::uint32_t begin = 0, count = 0;
  };                                                           // into format_fields_
  std::vector<FormatField> format_fields_;                     // the fields of every format, one after another
  std::unordered_map<std::string_view, FormatRange> formats_;  // name (a view into the file's bytes) -> its fields
  std::vector<IdSlot> slots_;                                  // by message id
  std::map<std::pair<std::string, int>, int> topic_of_name_;   // (name, multi id) -> latest index in u_.topics
  std::string name_buffer_;                                    // the field name being built by Flatten
  int flatten_steps_ = 0;
  std::set<int> unknown_ids_, bad_size_topics_, unknown_types_;
  size_t dropped_warnings_ = 0;
};

}  // namespace

int UlogTypeSize(UlogType type) {
  switch (type) {
    case UlogType::kInt8:
    case UlogType::kUint8:
    case UlogType::kBool:
    case UlogType::kChar: return 1;
    case UlogType::kInt16:
    case UlogType::kUint16: return 2;
    case UlogType::kInt32:
    case UlogType::kUint32:
    case UlogType::kFloat: return 4;
    case UlogType::kInt64:
    case UlogType::kUint64:
    case UlogType::kDouble: return 8;
  }
  return 1;
}

const char* UlogTypeName(UlogType type) {
  switch (type) {
    case UlogType::kInt8: return "int8_t";
    case UlogType::kUint8: return "uint8_t";
    case UlogType::kInt16: return "int16_t";
    case UlogType::kUint16: return "uint16_t";
    case UlogType::kInt32: return "int32_t";
    case UlogType::kUint32: return "uint32_t";
    case UlogType::kInt64: return "int64_t";
    case UlogType::kUint64: return "uint64_t";
    case UlogType::kFloat: return "float";
    case UlogType::kDouble: return "double";
    case UlogType::kBool: return "bool";
    case UlogType::kChar: return "char";
  }
  return "?";
}

const UlogField* UlogTopic::Find(std::string_view field) const {
  for (const UlogField& f : fields)
    if (f.name == field) return &f;
  return nullptr;
}

double UlogTopic::Value(size_t i, const UlogField& field) const {
  return LoadAsDouble(Sample(i) + field.offset, field.type);
}

std::vector<double> UlogTopic::Values(std::string_view field) const {
  const UlogField* f = Find(field);
  if (!f) throw std::out_of_range("topic '" + name + "' has no field '" + std::string(field) + "'");
  std::vector<double> out(size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = Value(i, *f);
  return out;
}

std::vector<std::uint64_t> UlogTopic::Timestamps() const {
  if (timestamp_field < 0) return {};
  const UlogField& f = fields[timestamp_field];
  std::vector<std::uint64_t> out(size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = LoadAsU64(Sample(i) + f.offset, f.type);
  return out;
}

bool UlogValue::IsString() const { return type.rfind("char[", 0) == 0; }
bool UlogValue::IsNumber() const { return BasicType(type).has_value(); }

double UlogValue::AsDouble() const {
  const auto t = BasicType(type);
  if (!t || bytes.size() != static_cast<size_t>(UlogTypeSize(*t))) return std::numeric_limits<double>::quiet_NaN();
  return LoadAsDouble(reinterpret_cast<const std::uint8_t*>(bytes.data()), *t);
}

std::int64_t UlogValue::AsInt() const {
  const auto t = BasicType(type);
  if (!t || *t == UlogType::kFloat || *t == UlogType::kDouble || bytes.size() != static_cast<size_t>(UlogTypeSize(*t)))
    return 0;
  const auto* p = reinterpret_cast<const std::uint8_t*>(bytes.data());
  switch (*t) {
    case UlogType::kInt8: return Load<std::int8_t>(p);
    case UlogType::kInt16: return Load<std::int16_t>(p);
    case UlogType::kInt32: return Load<std::int32_t>(p);
    case UlogType::kInt64: return Load<std::int64_t>(p);
    case UlogType::kChar: return static_cast<std::int8_t>(*p);
    default: return static_cast<std::int64_t>(LoadAsU64(p, *t));
  }
}

const UlogTopic* Ulog::Find(std::string_view name, int multi_id) const {
  for (const UlogTopic& t : topics)
    if (t.name == name && t.multi_id == multi_id) return &t;
  return nullptr;
}

std::optional<double> Ulog::Parameter(std::string_view name) const {
  const auto it = parameters.find(name);
  if (it == parameters.end() || !it->second.IsNumber()) return std::nullopt;
  const double v = it->second.AsDouble();
  if (std::isnan(v)) return std::nullopt;
  return v;
}

std::string Ulog::InfoString(std::string_view key) const {
  const auto it = info.find(key);
  if (it == info.end()) return "";
  const UlogValue& v = it->second;
  if (v.IsString()) return v.bytes;
  if (v.type == "float" || v.type == "double") {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v.AsDouble());
    return b;
  }
  if (v.IsNumber()) return std::to_string(v.AsInt());
  return Hex(reinterpret_cast<const std::uint8_t*>(v.bytes.data()), v.bytes.size());
}

Ulog ParseUlog(std::vector<std::uint8_t> bytes, const std::string& source) {
  Ulog u;
  u.source = source;
  Parser(std::make_shared<const std::vector<std::uint8_t>>(std::move(bytes)), &u).Run();
  return u;
}

Ulog ParseUlog(const std::uint8_t* data, size_t size, const std::string& source) {
  return ParseUlog(std::vector<std::uint8_t>(data, data + size), source);
}

std::vector<std::uint8_t> ReadFileBytes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw common::InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  std::vector<std::uint8_t> bytes;
  size_t have = 0;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long n = std::ftell(f);
    if (n > 0) bytes.resize(static_cast<size_t>(n));
    std::fseek(f, 0, SEEK_SET);
  }
  // Straight into the buffer; whatever follows (a file that grew, a pipe) reads on in chunks.
  if (!bytes.empty()) have = std::fread(bytes.data(), 1, bytes.size(), f);
  bytes.resize(have);
  std::uint8_t chunk[1 << 14];
  for (size_t got; (got = std::fread(chunk, 1, sizeof chunk, f)) > 0;) bytes.insert(bytes.end(), chunk, chunk + got);
  const bool failed = std::ferror(f);
  std::fclose(f);
  if (failed) throw common::InputError(path + ": read failed");
  return bytes;
}

Ulog ReadUlogFile(const std::string& path) { return ParseUlog(ReadFileBytes(path), path); }

}  // namespace alight::logs
