#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <system_error>

namespace mps2d {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'M', 'P', 'S', '2', 'D', 'C', 'K', 'P'};
constexpr std::uint32_t kByteOrderMark = 0x01020304u;
constexpr std::size_t kHeaderBytes = 24;

std::uint64_t fnv1a(const unsigned char* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

template <class T>
void append(std::vector<unsigned char>& out, T v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

std::string errnoText() { return std::generic_category().message(errno); }

}  // namespace

void Checkpoint::fail(const std::string& what) const {
  throw CheckpointError("checkpoint" + (source_.empty() ? std::string() : " '" + source_.string() + "'") + ": " +
                        what);
}

std::size_t Checkpoint::elementSize(Tag t) {
  switch (t) {
    case Tag::F64: case Tag::I64: case Tag::U64: return 8;
    case Tag::I32: case Tag::U32: return 4;
    case Tag::I8: case Tag::U8: case Tag::Str: return 1;
  }
  return 0;
}

void Checkpoint::putRaw(const std::string& key, Tag tag, std::uint64_t count, const void* data, std::size_t bytes) {
  if (key.empty()) throw std::logic_error("Checkpoint: empty key");
  Record r{tag, count, {}};
  r.bytes.resize(bytes);
  if (bytes) std::memcpy(r.bytes.data(), data, bytes);
  records_[key] = std::move(r);
}

void Checkpoint::putVec2(const std::string& key, const std::vector<Vec2>& v) {
  static_assert(sizeof(Vec2) == 2 * sizeof(double), "Vec2 must be two packed doubles");
  putRaw(key, Tag::F64, 2 * v.size(), v.empty() ? nullptr : v.data()->data(), v.size() * sizeof(Vec2));
}

const Checkpoint::Record& Checkpoint::find(const std::string& key, Tag tag) const {
  const auto it = records_.find(key);
  if (it == records_.end()) fail("record '" + key + "' is missing");
  if (it->second.tag != tag)
    fail("record '" + key + "' has type " + std::to_string(int(it->second.tag)) + ", expected " +
         std::to_string(int(tag)));
  return it->second;
}

std::string Checkpoint::getString(const std::string& key) const {
  const Record& r = find(key, Tag::Str);
  return std::string(r.bytes.begin(), r.bytes.end());
}

std::vector<Vec2> Checkpoint::getVec2(const std::string& key) const {
  const Record& r = find(key, Tag::F64);
  if (r.count % 2) fail("record '" + key + "' holds an odd number of doubles for 2-vectors");
  std::vector<Vec2> v(r.count / 2);
  if (!r.bytes.empty()) std::memcpy(v.data()->data(), r.bytes.data(), r.bytes.size());
  return v;
}

void Checkpoint::write(const fs::path& path) const {
  std::vector<unsigned char> payload;
  for (const auto& [key, r] : records_) {
    append<std::uint32_t>(payload, static_cast<std::uint32_t>(key.size()));
    payload.insert(payload.end(), key.begin(), key.end());
    append<std::uint8_t>(payload, static_cast<std::uint8_t>(r.tag));
    append<std::uint64_t>(payload, r.count);
    payload.insert(payload.end(), r.bytes.begin(), r.bytes.end());
  }
  std::vector<unsigned char> file(kMagic, kMagic + sizeof kMagic);
  append<std::uint32_t>(file, kFormatVersion);
  append<std::uint32_t>(file, kByteOrderMark);
  append<std::uint64_t>(file, payload.size());
  file.insert(file.end(), payload.begin(), payload.end());
  append<std::uint64_t>(file, fnv1a(payload.data(), payload.size()));

  fs::path tmp = path;
  tmp += ".tmp";
  // A failed write (a full disk) leaves no temporary file behind: the
  // previous checkpoint, if any, stays the one to resume from.
  auto bad = [&](const std::string& what) {
    const std::string why = errnoText();
    ::unlink(tmp.c_str());
    throw CheckpointError("checkpoint '" + path.string() + "': cannot " + what + ": " + why);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) bad("create '" + tmp.string() + "'");
  std::size_t done = 0;
  while (done < file.size()) {
    const ssize_t w = ::write(fd, file.data() + done, file.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;  // a SIGINT during the write must not lose the checkpoint
      ::close(fd);
      bad("write '" + tmp.string() + "'");
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    bad("sync '" + tmp.string() + "'");
  }
  if (::close(fd) != 0) bad("close '" + tmp.string() + "'");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) bad("rename '" + tmp.string() + "'");
  // Make the rename itself durable.
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

Checkpoint Checkpoint::read(const fs::path& path) {
  Checkpoint c;
  c.source_ = path;
  std::error_code ec;
  if (!fs::exists(path, ec)) c.fail("no such file");
  if (fs::is_directory(path, ec)) c.fail("is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) c.fail("cannot open: " + errnoText());
  const std::vector<unsigned char> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) c.fail("cannot read: " + errnoText());
  if (file.size() < kHeaderBytes + 8 || std::memcmp(file.data(), kMagic, sizeof kMagic) != 0)
    c.fail("not an mps2d checkpoint (no MPS2DCKP header)");
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, file.data() + at, 4);
    return v;
  };
  auto u64 = [&](std::size_t at) {
    std::uint64_t v;
    std::memcpy(&v, file.data() + at, 8);
    return v;
  };
  if (u32(12) != kByteOrderMark) c.fail("written on a machine of another byte order");
  if (u32(8) != kFormatVersion)
    c.fail("format version " + std::to_string(u32(8)) + ", this program reads version " +
           std::to_string(kFormatVersion) +
           " only (resume with the build that wrote it, or start the run again; docs/running.md)");
  const std::uint64_t P = u64(16);
  if (P != file.size() - kHeaderBytes - 8)
    c.fail("truncated or padded: header says " + std::to_string(P) + " payload bytes, the file has " +
           std::to_string(file.size() - kHeaderBytes - 8));
  const unsigned char* p = file.data() + kHeaderBytes;
  if (fnv1a(p, P) != u64(kHeaderBytes + P)) c.fail("corrupted (checksum mismatch)");

  std::size_t at = 0;
  auto need = [&](std::size_t n) {
    if (P - at < n) c.fail("corrupted (a record runs past the end)");
  };
  while (at < P) {
    need(4);
    std::uint32_t klen;
    std::memcpy(&klen, p + at, 4);
    at += 4;
    need(klen);
    std::string key(reinterpret_cast<const char*>(p + at), klen);
    at += klen;
    need(9);
    const auto tag = static_cast<Tag>(p[at]);
    std::uint64_t count;
    std::memcpy(&count, p + at + 1, 8);
    at += 9;
    const std::size_t es = elementSize(tag);
    if (es == 0) c.fail("corrupted (record '" + key + "' has an unknown type)");
    if (count > (P - at) / es) c.fail("corrupted (record '" + key + "' runs past the end)");
    Record r{tag, count, std::vector<unsigned char>(p + at, p + at + count * es)};
    at += count * es;
    if (!c.records_.emplace(std::move(key), std::move(r)).second) c.fail("corrupted (a key appears twice)");
  }
  return c;
}

}  // namespace mps2d
