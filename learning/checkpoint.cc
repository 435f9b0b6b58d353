// BinaryWriter / BinaryReader.
#include "learning/checkpoint.h"

#include <fstream>
#include <iterator>

#include "common/atomic_file.h"
#include "common/input_error.h"

namespace alight::learning {
namespace {
constexpr char kMagic[8] = {'A', 'L', 'I', 'G', 'H', 'T', 'C', 'K'};
constexpr size_t kHeader = 8 + 4 + 8;  // magic, version, payload size
}  // namespace

std::uint64_t Fnv1a64(const char* data, size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

void BinaryWriter::Commit(const std::string& path, std::uint32_t version) const {
  common::AtomicFile f(path);
  std::ostream& o = f.stream();
  const std::uint64_t size = bytes_.size(), sum = Fnv1a64(bytes_.data(), bytes_.size());
  o.write(kMagic, sizeof(kMagic));
  o.write(reinterpret_cast<const char*>(&version), sizeof(version));
  o.write(reinterpret_cast<const char*>(&size), sizeof(size));
  o.write(bytes_.data(), static_cast<std::streamsize>(bytes_.size()));
  o.write(reinterpret_cast<const char*>(&sum), sizeof(sum));
  f.Commit();
}

BinaryReader::BinaryReader(const std::string& path, std::uint32_t version) : path_(path), base_(kHeader) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw common::InputError(path + ": cannot read the checkpoint");
  std::vector<char> all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (all.size() < kHeader + 8 || std::memcmp(all.data(), kMagic, 8) != 0)
    throw common::InputError(path + ": byte 0: not an alight checkpoint (magic ALIGHTCK)");
  std::uint32_t v;
  std::uint64_t size, sum;
  std::memcpy(&v, all.data() + 8, 4);
  std::memcpy(&size, all.data() + 12, 8);
  if (v != version)
    throw common::InputError(path + ": byte 8: checkpoint version (" + std::to_string(v) + ") must be " +
                             std::to_string(version));
  if (size != all.size() - kHeader - 8)
    throw common::InputError(path + ": byte 12: payload size (" + std::to_string(size) + ") must be the file's " +
                             std::to_string(all.size() - kHeader - 8) + " (truncated?)");
  std::memcpy(&sum, all.data() + kHeader + size, 8);
  if (sum != Fnv1a64(all.data() + kHeader, size))
    throw common::InputError(path + ": byte " + std::to_string(kHeader + size) + ": checksum mismatch (corrupt)");
  bytes_.assign(all.begin() + kHeader, all.begin() + static_cast<std::ptrdiff_t>(kHeader + size));
}

void BinaryReader::Take(void* out, size_t n, const char* what) {
  if (pos_ + n > bytes_.size())
    throw common::InputError(path_ + ": byte " + std::to_string(base_ + pos_) + ": " + what + " runs past the end");
  std::memcpy(out, bytes_.data() + pos_, n);
  pos_ += n;
}

void BinaryReader::Floats(float* data, size_t n, const char* what) {
  const auto count = Pod<std::uint64_t>();
  if (count != n)
    throw common::InputError(path_ + ": byte " + std::to_string(base_ + pos_ - 8) + ": " + what + " has " +
                             std::to_string(count) + " values, expected " + std::to_string(n));
  Take(data, n * sizeof(float), what);
}

std::string BinaryReader::String() {
  const auto n = Pod<std::uint64_t>();
  if (n > bytes_.size())
    throw common::InputError(path_ + ": byte " + std::to_string(base_ + pos_) + ": string too long");
  std::string s(n, '\0');
  Take(s.data(), n, "a string");
  return s;
}

}  // namespace alight::learning
