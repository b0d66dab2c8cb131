#pragma once
// A checkpoint: the complete state of a run as named, typed, exact binary
// records, so a resumed run continues with the very bits an uninterrupted
// run would have had (doubles are stored as their 8 bytes, never as text).
//
// File format (little-endian hosts only; the byte-order mark refuses others):
//
//   offset  size  field
//   0       8     magic "MPS2DCKP"
//   8       4     format version (kFormatVersion), uint32
//   12      4     byte-order mark 0x01020304, uint32
//   16      8     payload size P in bytes, uint64
//   24      P     payload: records, each
//                   uint32 key length K, K bytes key,
//                   uint8 type tag (see Tag), uint64 element count n,
//                   n * sizeof(element) bytes
//   24 + P  8     FNV-1a 64 of the payload, uint64
//
// Keys are unique; their meaning belongs to whoever writes them
// (Simulation::saveState, the run loop; a body's fields, core/named_state.hpp). A missing, truncated or corrupted
// file, a wrong magic, format version or checksum, a missing key or a record
// of the wrong type or size throws CheckpointError naming the file and what
// is wrong.
//
// write() is atomic: the data go to PATH.tmp, are fsync'ed, and PATH.tmp is
// renamed over PATH, so PATH is always either the previous checkpoint or the
// new one, never half of one.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "particles.hpp"

namespace mps2d {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Checkpoint {
 public:
  /// 2: bodies' states as named fields (body.NAME.fields, body.NAME.state.FIELD);
  /// version 1 stored each as one unlabelled vector and is refused.
  static constexpr std::uint32_t kFormatVersion = 2;

  enum class Tag : std::uint8_t { F64 = 1, I64 = 2, I32 = 3, U32 = 4, I8 = 5, U8 = 6, U64 = 7, Str = 8 };

  template <class T>
  void put(const std::string& key, const std::vector<T>& v) {
    putRaw(key, tagOf<T>(), v.size(), v.data(), v.size() * sizeof(T));
  }
  template <class T>
  void putScalar(const std::string& key, T v) {
    putRaw(key, tagOf<T>(), 1, &v, sizeof(T));
  }
  void putString(const std::string& key, const std::string& s) {
    putRaw(key, Tag::Str, s.size(), s.data(), s.size());
  }
  /// Vec2 arrays as 2n doubles (x0 y0 x1 y1 ...).
  void putVec2(const std::string& key, const std::vector<Vec2>& v);

  bool has(const std::string& key) const { return records_.count(key) > 0; }

  template <class T>
  std::vector<T> get(const std::string& key) const {
    const Record& r = find(key, tagOf<T>());
    std::vector<T> v(r.count);
    if (!r.bytes.empty()) std::memcpy(v.data(), r.bytes.data(), r.bytes.size());
    return v;
  }
  /// A record that must hold exactly one element.
  template <class T>
  T getScalar(const std::string& key) const {
    const Record& r = find(key, tagOf<T>());
    if (r.count != 1) fail("record '" + key + "' holds " + std::to_string(r.count) + " values, expected 1");
    T v;
    std::memcpy(&v, r.bytes.data(), sizeof(T));
    return v;
  }
  std::string getString(const std::string& key) const;
  std::vector<Vec2> getVec2(const std::string& key) const;
  /// get<T> that also checks the element count.
  template <class T>
  std::vector<T> get(const std::string& key, std::size_t expected) const {
    auto v = get<T>(key);
    if (v.size() != expected)
      fail("record '" + key + "' holds " + std::to_string(v.size()) + " values, expected " +
           std::to_string(expected));
    return v;
  }

  /// Writes the file atomically (see above). Throws CheckpointError.
  void write(const std::filesystem::path& path) const;
  /// Reads and verifies a file. Throws CheckpointError.
  static Checkpoint read(const std::filesystem::path& path);

  /// The file this checkpoint was read from (empty if built in memory); it
  /// names the file in error messages.
  const std::filesystem::path& source() const { return source_; }

  /// Throws CheckpointError "checkpoint 'FILE': what".
  [[noreturn]] void fail(const std::string& what) const;

 private:
  struct Record {
    Tag tag;
    std::uint64_t count;
    std::vector<unsigned char> bytes;
  };

  template <class T>
  static constexpr Tag tagOf() {
    static_assert(std::is_trivially_copyable_v<T>);
    if constexpr (std::is_same_v<T, double>) return Tag::F64;
    else if constexpr (std::is_same_v<T, std::int64_t>) return Tag::I64;
    else if constexpr (std::is_same_v<T, std::int32_t>) return Tag::I32;
    else if constexpr (std::is_same_v<T, std::uint32_t>) return Tag::U32;
    else if constexpr (std::is_same_v<T, std::int8_t>) return Tag::I8;
    else if constexpr (std::is_same_v<T, std::uint8_t>) return Tag::U8;
    else if constexpr (std::is_same_v<T, std::uint64_t>) return Tag::U64;
    else static_assert(sizeof(T) == 0, "unsupported checkpoint element type");
  }
  static std::size_t elementSize(Tag t);

  void putRaw(const std::string& key, Tag tag, std::uint64_t count, const void* data, std::size_t bytes);
  const Record& find(const std::string& key, Tag tag) const;

  std::map<std::string, Record> records_;
  std::filesystem::path source_;
};

}  // namespace mps2d
