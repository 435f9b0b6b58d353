// Binary checkpoint files: a magic, a version, the payload and an FNV-1a 64 checksum over it,
// written atomically (write, then rename), so a killed run leaves the previous checkpoint intact.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace alight::learning {

class BinaryWriter {
 public:
  template <typename T>
  void Pod(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void Floats(const float* data, size_t n) {
    Pod(static_cast<std::uint64_t>(n));
    const auto* p = reinterpret_cast<const char*>(data);
    bytes_.insert(bytes_.end(), p, p + n * sizeof(float));
  }
  void String(const std::string& s) {
    Pod(static_cast<std::uint64_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  /// The archive interface of a Serialize(Archive*) field list (EpisodeRecord): a string as String,
  /// anything else as Pod; the name is not written.
  template <typename T>
  void Visit(const char* /*name*/, const T* v) {
    if constexpr (std::is_same_v<T, std::string>)
      String(*v);
    else
      Pod(*v);
  }
  /// Writes magic, version, payload size, payload and checksum to `path` atomically.
  void Commit(const std::string& path, std::uint32_t version) const;

 private:
  std::vector<char> bytes_;
};

class BinaryReader {
 public:
  /// Reads and verifies the file (magic, version, size, checksum); throws common::InputError naming
  /// the file, the byte offset and what is wrong.
  BinaryReader(const std::string& path, std::uint32_t version);
  template <typename T>
  T Pod() {
    T v;
    Take(&v, sizeof(T), "a value");
    return v;
  }
  /// Reads a float array that must have `n` elements.
  void Floats(float* data, size_t n, const char* what);
  std::string String();
  /// The archive interface of a Serialize(Archive*) field list: reads what BinaryWriter::Visit wrote.
  template <typename T>
  void Visit(const char* /*name*/, T* v) {
    if constexpr (std::is_same_v<T, std::string>)
      *v = String();
    else
      *v = Pod<T>();
  }
  bool AtEnd() const { return pos_ == bytes_.size(); }

 private:
  void Take(void* out, size_t n, const char* what);
  std::string path_;
  std::vector<char> bytes_;
  size_t pos_ = 0;
  size_t base_ = 0;  // offset of the payload in the file (for messages)
};

std::uint64_t Fnv1a64(const char* data, size_t n);

}  // namespace alight::learning
