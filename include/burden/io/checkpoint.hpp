// SPDX-License-Identifier: MIT
// burden::io: checkpoints, a versioned binary file of a run's whole state, from which a restarted
// run continues bit for bit as if it had never stopped. SI units inside, as everywhere (m, s, kg,
// K); the file stores the doubles as they are in memory.
//
// What is in one: every particle array of the model (core and policy fields: temperature, heat
// flows, held fluid forces), the neighbour lists with their contact history and the positions of
// the last build, the gas fields and the coupling's held state and counters, the thermal engine's
// contact ages and booked heat, time and step; a scene (scenes::SlotStudy) adds its discharge and
// charging counters and random states; a program may add its own sections. What is not: the scene's
// configuration (materials, walls, settings, the mesh). A restart builds the same scene in code and
// loads the state into it; the file records the scene's shape (box, dt, counts, mesh) and refuses
// a scene that does not match.
//
// Format (all integers little-endian, as the doubles are; a big-endian reader refuses the file):
//   bytes 0-7   magic "BURDENCK"
//         8-11  format version (u32): checkpoint_format_version when this build writes it
//         12-15 byte-order mark 0x01020304
//         16-23 header size H (u64)
//         24..  header: the model's composition (string), from version 2 the build that wrote the
//               file (string, checkpoint_writer()), the section count (u32), and per section its
//               name (string), offset into the payload (u64), size (u64) and CRC-32 (u32)
//         then  the header's CRC-32 (u32), then the payload: the sections, back to back.
// A string is its length (u64) and bytes; a vector its element count (u64) and elements.
// Only the sections a model has are written: a DEM-only model has no "gas", "coupling" or "heat".
//
// Versions. The rule: the format version goes up by one whenever what a file holds changes in a
// way the previous build's reader would misread or refuse: the fixed part, the header, a
// section's layout (a field added, removed, reordered or retyped), a section renamed, split or
// added, the composition string; for burden's own sections (library and example drivers alike).
// Each bump keeps the reader of the old version: a migration (a missing field gets its documented
// default, a layout that grew gets zero or derived values and says so), or, where none is
// possible, a refusal that names the version that wrote the file and the version that reads it
// and what to do; and tests/io/checkpoints/ gets a file written by the last build of the old
// version, which the tests load (tests/io/test_checkpoint_versions.cpp, and for the example slot
// drivers examples/test_slot_checkpoints.cpp and the CTests "example: rs_slot restarts the
// checkpoint of <build>"). A program's own "app:" sections outside burden are its own to version
// (read version() and writer() here, or put a version in the section).
//   1  builds 8427580 to ff1962c (December 2026): no record of the build. The library's sections
//      kept one layout through all of them; the example slot drivers' sections changed under it
//      (rs_slot five times, rs_slot_ranks twice, the heat studies once), told apart by the
//      sections they have and migrated where they are read (examples/rs_slot_setup.hpp, SlotRun;
//      checkpoint_options.hpp for "app:options"); so are two defaults that changed what a file
//      holds (the --snapshot-times kept past the discharge, the heat studies' room: SlotRun,
//      heat_study.hpp's keep_checkpoint_headroom).
//   2  the header names the build that wrote the file; the slot drivers' optional
//      "app:slot_run:sampling" (a migrated run's sampling origin). Every other byte is as in
//      version 1: a version-1 file of the last layout reads as version 2 without a build.
// From version 2 on every version begins as version 2 does (bytes 0-23, the header's CRC-32 after
// the header, the header's composition and writer strings first), so that a reader can name the
// build of a later file it cannot read.
//
// Composition: the string (contact law, history size, particle fields, drag law, porosity map,
// mesh dimension, heat mechanisms) must match exactly: a checkpoint is refused by a model of
// another composition, whatever its name.
//
// Writes are atomic: the file goes to <path>.tmp, is flushed and fsync()ed, then rename()d over
// <path> (and the folder fsync()ed); a crash during a write leaves the previous checkpoint intact.
#pragma once
#include <array>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <concepts>
#include <csignal>
#include <iterator>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../core/error.hpp"
#include "../version.hpp"

namespace burden::io {

/// The version this build writes (see "Versions" above), and the oldest it reads.
inline constexpr std::uint32_t checkpoint_format_version = 2;
inline constexpr std::uint32_t checkpoint_oldest_version = 1;
inline constexpr char checkpoint_magic[8] = {'B', 'U', 'R', 'D', 'E', 'N', 'C', 'K'};

namespace detail {
inline std::string& build_id_storage() {
  static std::string id;
  return id;
}
}  // namespace detail

/// A program names its build (the examples: "git <describe>", set by a source their CMake
/// generates); it goes into every checkpoint's writer string. Empty by default.
inline void set_build_id(std::string id) { detail::build_id_storage() = std::move(id); }
inline const std::string& build_id() { return detail::build_id_storage(); }

/// The build a checkpoint written now names as its writer: "burden 0.1.0" and, where the program
/// named it, the build ("burden 0.1.0, git ff1962c-dirty").
inline std::string checkpoint_writer() {
  std::string s = std::string("burden ") + BURDEN_VERSION_STRING;
  if (!build_id().empty()) s += ", " + build_id();
  return s;
}
/// This build as messages name it: "format version 2 by burden 0.1.0, git ff1962c".
inline std::string checkpoint_reader_build() {
  return "format version " + std::to_string(checkpoint_format_version) + " by " + checkpoint_writer();
}

/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), as zlib's crc32(): crc32("123456789")
/// is 0xCBF43926. Chain calls by passing the last result.
inline std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0) noexcept {
  // slicing by 8 (eight tables, eight bytes a step): a checkpoint of 10 MB is checked in ~10 ms
  static const std::array<std::array<std::uint32_t, 256>, 8> t = [] {
    std::array<std::array<std::uint32_t, 256>, 8> tab{};
    for (std::uint32_t k = 0; k < 256; ++k) {
      std::uint32_t c = k;
      for (int b = 0; b < 8; ++b) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      tab[0][k] = c;
    }
    for (std::uint32_t k = 0; k < 256; ++k)
      for (int s = 1; s < 8; ++s) tab[s][k] = (tab[s - 1][k] >> 8) ^ tab[0][tab[s - 1][k] & 0xFFu];
    return tab;
  }();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (; n >= 8; n -= 8, p += 8) {  // little-endian words (the format is little-endian only)
    std::uint32_t lo, hi;
    std::memcpy(&lo, p, 4);
    std::memcpy(&hi, p + 4, 4);
    lo ^= crc;
    crc = t[7][lo & 0xFFu] ^ t[6][(lo >> 8) & 0xFFu] ^ t[5][(lo >> 16) & 0xFFu] ^ t[4][lo >> 24] ^
          t[3][hi & 0xFFu] ^ t[2][(hi >> 8) & 0xFFu] ^ t[1][(hi >> 16) & 0xFFu] ^ t[0][hi >> 24];
  }
  for (; n > 0; --n) crc = t[0][(crc ^ *p++) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

namespace detail {
template <class T> struct is_vector : std::false_type {};
template <class T, class A> struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T> struct is_pair : std::false_type {};
template <class A, class B> struct is_pair<std::pair<A, B>> : std::true_type {};
template <class T> struct is_array : std::false_type {};
template <class T, std::size_t N> struct is_array<std::array<T, N>> : std::true_type {};

inline bool little_endian() noexcept {
  const std::uint32_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}
}  // namespace detail

/// The bytes of one section being written: put() appends values, vectors (count, then elements),
/// strings, pairs and std::arrays of them. Only trivially copyable values go in as bytes.
class SectionOut {
 public:
  template <class... T>
  SectionOut& put(const T&... v) {
    (put_one(v), ...);
    return *this;
  }
  const std::string& bytes() const noexcept { return buf_; }
  /// Room for n bytes (a section that knows its size grows without copies).
  SectionOut& reserve(std::size_t n) {
    buf_.reserve(n);
    return *this;
  }

 private:
  template <class T>
  void put_one(const T& v) {
    if constexpr (std::is_same_v<T, std::string>) {
      put_one(static_cast<std::uint64_t>(v.size()));
      buf_.append(v);
    } else if constexpr (detail::is_vector<T>::value) {
      using E = typename T::value_type;
      static_assert(!std::is_same_v<E, bool>, "checkpoint: std::vector<bool> has no bytes to write");
      put_one(static_cast<std::uint64_t>(v.size()));
      if constexpr (std::is_trivially_copyable_v<E>) {
        if (!v.empty()) buf_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(E));
      } else {
        for (const E& e : v) put_one(e);
      }
    } else if constexpr (detail::is_array<T>::value && !std::is_trivially_copyable_v<T>) {
      for (const auto& e : v) put_one(e);
    } else if constexpr (detail::is_pair<T>::value) {
      put_one(v.first);
      put_one(v.second);
    } else {
      static_assert(std::is_trivially_copyable_v<T>, "checkpoint: only trivially copyable values are written as bytes");
      buf_.append(reinterpret_cast<const char*>(&v), sizeof(T));
    }
  }
  std::string buf_;
};

/// The bytes of one section being read, in the order they were put; every read is bounds
/// checked and a short section throws CheckpointError naming it.
class SectionIn {
 public:
  /// `origin`: who wrote the file, for the messages of a layout that does not read
  /// (CheckpointReader::written_by()); empty: not said.
  SectionIn(std::string path, std::string name, const char* data, std::size_t size, std::string origin = {})
      : path_(std::move(path)), name_(std::move(name)), origin_(std::move(origin)), p_(data), end_(data + size) {}

  template <class... T>
  SectionIn& get(T&... v) {
    (get_one(v), ...);
    return *this;
  }
  template <class T>
  T read() {
    T v{};
    get_one(v);
    return v;
  }
  /// Read a value and refuse the checkpoint unless it equals `mine` (this solver's).
  template <class T>
  void expect(std::string_view what, const T& mine) {
    const T found = read<T>();
    if (!(found == mine))
      fail(std::string(what) + ": this solver has " + text(mine) + ", the checkpoint " + text(found) + versions());
  }
  std::size_t left() const noexcept { return static_cast<std::size_t>(end_ - p_); }
  /// Every byte must have been read: a section longer than its reader expects is another layout.
  void finish() const {
    if (left() != 0)
      fail(std::to_string(left()) + " bytes left unread: the section's layout differs from this build's" + versions());
  }
  [[noreturn]] void fail(const std::string& message) const { throw CheckpointError(path_, name_, message); }
  const std::string& name() const noexcept { return name_; }

 private:
  /// The shortest text that reads back as the same value (two doubles that differ never print alike).
  template <class T>
  static std::string text(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      return v ? "true" : "false";
    } else {
      char b[64];
      const auto r = std::to_chars(b, b + sizeof b, v);
      return std::string(b, r.ptr);
    }
  }
  void need(std::size_t n, const char* what) const {
    if (n > left())
      fail(std::string("truncated: ") + what + " needs " + std::to_string(n) + " bytes, " + std::to_string(left()) +
           " left in the section" + versions());
  }
  /// " (the file: format version 1 by ...; this build: format version 2 by burden 0.1.0)", where known.
  std::string versions() const {
    return origin_.empty() ? std::string() : " (the file: " + origin_ + "; this build: " + checkpoint_reader_build() + ")";
  }
  template <class T>
  void get_one(T& v) {
    if constexpr (std::is_same_v<T, std::string>) {
      const auto n = read<std::uint64_t>();
      need(n, "a string");
      v.assign(p_, p_ + n);
      p_ += n;
    } else if constexpr (detail::is_vector<T>::value) {
      using E = typename T::value_type;
      const auto n = read<std::uint64_t>();
      if constexpr (std::is_trivially_copyable_v<E>) {
        if (n > left() / sizeof(E)) need(std::size_t(-1), "a vector");  // n * sizeof(E) would overflow or run over
        v.resize(n);
        if (n) std::memcpy(static_cast<void*>(v.data()), p_, n * sizeof(E));
        p_ += n * sizeof(E);
      } else {
        if (n > left()) need(std::size_t(-1), "a vector");  // each element takes at least a byte
        v.resize(n);
        for (E& e : v) get_one(e);
      }
    } else if constexpr (detail::is_array<T>::value && !std::is_trivially_copyable_v<T>) {
      for (auto& e : v) get_one(e);
    } else if constexpr (detail::is_pair<T>::value) {
      get_one(v.first);
      get_one(v.second);
    } else {
      static_assert(std::is_trivially_copyable_v<T>, "checkpoint: only trivially copyable values are read as bytes");
      need(sizeof(T), "a value");
      std::memcpy(static_cast<void*>(&v), p_, sizeof(T));
      p_ += sizeof(T);
    }
  }
  std::string path_, name_, origin_;
  const char* p_;
  const char* end_;
};

/// Called while a checkpoint is written with (bytes written so far, total bytes): before each
/// chunk and once more, with written == total, before the file is synced and renamed. A hook
/// that throws aborts the write there (the .tmp is removed, the previous checkpoint stays): the
/// tests' failure point, or a progress report.
using WriteHook = std::function<void(std::size_t written, std::size_t total)>;

/// Write the `pieces`, one after the other, to `path` atomically: to <path>.tmp, fsync, rename
/// over <path>, fsync the folder. Throws CheckpointError (section "file") on any failure; the old
/// <path> stays.
inline void write_file_atomic(const std::string& path, const std::vector<std::string_view>& pieces,
                              const WriteHook& hook = {}) {
  const std::string tmp = path + ".tmp";
  auto sys_fail = [&](const std::string& what) {
    throw CheckpointError(path, "file", what + " '" + tmp + "': " + std::strerror(errno));
  };
  std::size_t total = 0;
  for (const auto& p : pieces) total += p.size();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) sys_fail("cannot create");
  try {
    constexpr std::size_t chunk = 1 << 16;
    std::size_t done = 0;
    for (const auto& p : pieces)
      for (std::size_t at = 0; at < p.size();) {
        if (hook) hook(done, total);
        const ssize_t w = ::write(fd, p.data() + at, std::min(chunk, p.size() - at));
        if (w < 0) {
          if (errno == EINTR) continue;
          sys_fail("cannot write");
        }
        at += static_cast<std::size_t>(w);
        done += static_cast<std::size_t>(w);
      }
    if (hook) hook(done, total);
    if (::fsync(fd) != 0) sys_fail("cannot sync");
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    sys_fail("cannot close");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    errno = e;
    sys_fail("cannot rename over '" + path + "' the file");
  }
  // the rename itself must reach the disk: sync the folder (best effort; some file systems refuse)
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}
inline void write_file_atomic(const std::string& path, std::string_view bytes, const WriteHook& hook = {}) {
  write_file_atomic(path, std::vector<std::string_view>{bytes}, hook);
}

/// A checkpoint being assembled: named sections, then write() or bytes().
class CheckpointWriter {
 public:
  explicit CheckpointWriter(std::string composition) : composition_(std::move(composition)) {}

  /// A new section; names are unique ("particles", "gas", "app:rs_slot", ...).
  SectionOut& section(const std::string& name) {
    for (const auto& s : sections_)
      if (s.first == name) throw CheckpointError("", name, "written twice");
    sections_.emplace_back(name, SectionOut{});
    return sections_.back().second;
  }
  const std::string& composition() const noexcept { return composition_; }

  /// The whole file.
  std::string bytes() const {
    std::string out = head();
    for (const auto& s : sections_) out += s.second.bytes();
    return out;
  }
  /// Write atomically to `path` (write_file_atomic: the sections straight from their buffers).
  /// Returns the file's size in bytes.
  std::size_t write(const std::string& path, const WriteHook& hook = {}) const {
    const std::string h = head();
    std::vector<std::string_view> pieces{h};
    std::size_t total = h.size();
    for (const auto& s : sections_) {
      pieces.emplace_back(s.second.bytes());
      total += s.second.bytes().size();
    }
    write_file_atomic(path, pieces, hook);
    return total;
  }

 private:
  /// Everything before the payload: the fixed part, the header and its CRC.
  std::string head() const {
    SectionOut header;
    header.put(composition_, checkpoint_writer(), static_cast<std::uint32_t>(sections_.size()));
    std::uint64_t offset = 0;
    for (const auto& [name, s] : sections_) {
      const std::string& b = s.bytes();
      header.put(name, offset, static_cast<std::uint64_t>(b.size()), crc32(b.data(), b.size()));
      offset += b.size();
    }
    SectionOut head;
    for (char c : checkpoint_magic) head.put(c);
    head.put(checkpoint_format_version, std::uint32_t{0x01020304}, static_cast<std::uint64_t>(header.bytes().size()));
    SectionOut crc;
    crc.put(crc32(header.bytes().data(), header.bytes().size()));
    return head.bytes() + header.bytes() + crc.bytes();
  }
  std::string composition_;
  std::deque<std::pair<std::string, SectionOut>> sections_;  // a deque: section() references stay valid
};

/// A checkpoint read and verified: the whole file is read, the magic bytes, version, byte order,
/// header CRC, section bounds and every section's CRC checked before any section is handed out.
class CheckpointReader {
 public:
  struct Entry {
    std::string name;
    std::uint64_t offset, size;
    std::uint32_t crc;
  };

  explicit CheckpointReader(std::string path) : CheckpointReader(path, read_bytes(path)) {}
  /// The file's bytes read elsewhere (parallel/: rank 0 reads, every rank verifies its copy);
  /// `path` names them in messages.
  CheckpointReader(std::string path, std::string bytes) : path_(std::move(path)), data_(std::move(bytes)) {
    constexpr std::size_t fixed = 24;
    if (data_.size() < fixed)
      fail("file", "truncated: " + std::to_string(data_.size()) + " bytes, the fixed header alone needs " +
                       std::to_string(fixed));
    if (std::memcmp(data_.data(), checkpoint_magic, 8) != 0)
      fail("file", "not a burden checkpoint: its first 8 bytes are not the magic \"BURDENCK\"");
    SectionIn head(path_, "file", data_.data() + 8, fixed - 8);
    version_ = head.read<std::uint32_t>();
    const auto bom = head.read<std::uint32_t>();
    const auto hsize = head.read<std::uint64_t>();
    if (bom != 0x01020304u)
      fail("file", "written on a machine of the other byte order (mark 0x" + hex(bom) + ", expected 0x01020304)");
    const bool header_fits = hsize <= data_.size() - fixed && data_.size() - fixed - hsize >= 4;
    if (version_ > checkpoint_format_version)  // a later build's: name it where its header says
      fail("file", "written in format version " + std::to_string(version_) + later_writer(hsize, header_fits) +
                       "; this build (" + checkpoint_writer() + ") reads format versions " +
                       std::to_string(checkpoint_oldest_version) + " to " + std::to_string(checkpoint_format_version) +
                       ": go on with a build that reads version " + std::to_string(version_) +
                       " (the one that wrote it, or a later one)");
    if (version_ < checkpoint_oldest_version)
      fail("file", "format version " + std::to_string(version_) + " was never written by burden; this build (" +
                       checkpoint_writer() + ") reads format versions " + std::to_string(checkpoint_oldest_version) +
                       " to " + std::to_string(checkpoint_format_version));
    if (!header_fits)
      fail("header", "truncated: the header needs " + std::to_string(hsize + 4) + " bytes after the first " +
                         std::to_string(fixed) + ", the file has " + std::to_string(data_.size() - fixed));
    const char* h = data_.data() + fixed;
    std::uint32_t stored;
    std::memcpy(&stored, h + hsize, 4);
    if (crc32(h, hsize) != stored)
      fail("header", "corrupted: its CRC-32 is 0x" + hex(crc32(h, hsize)) + ", the file says 0x" + hex(stored));
    SectionIn header(path_, "header", h, hsize);
    header.get(composition_);
    if (version_ >= 2) header.get(writer_);  // version 1 recorded no build
    const auto count = header.read<std::uint32_t>();
    for (std::uint32_t k = 0; k < count; ++k) {
      Entry e;
      header.get(e.name, e.offset, e.size, e.crc);
      entries_.push_back(std::move(e));
    }
    header.finish();
    payload_ = fixed + hsize + 4;
    const std::uint64_t have = data_.size() - payload_;
    for (const Entry& e : entries_) {
      if (e.offset > have || e.size > have - e.offset)
        fail(e.name, "truncated: the section needs bytes " + std::to_string(e.offset) + " to " +
                         std::to_string(e.offset + e.size) + " of the payload, the file holds " + std::to_string(have));
      const std::uint32_t c = crc32(data_.data() + payload_ + e.offset, e.size);
      if (c != e.crc) fail(e.name, "corrupted: its CRC-32 is 0x" + hex(c) + ", the header says 0x" + hex(e.crc));
    }
  }

  /// Every byte of the file at `path`; throws CheckpointError (section "file") if it cannot be read.
  static std::string read_bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f) throw CheckpointError(path, "file", std::string("cannot open: ") + std::strerror(errno));
    const auto size = static_cast<std::size_t>(f.tellg());
    f.seekg(0);
    std::string data(size, '\0');
    if (!f.read(data.data(), static_cast<std::streamsize>(size)))
      throw CheckpointError(path, "file", "cannot read its " + std::to_string(size) + " bytes");
    return data;
  }

  const std::string& path() const noexcept { return path_; }
  /// The format version the file was written in (checkpoint_oldest_version to
  /// checkpoint_format_version), and the build that wrote it (checkpoint_writer() of that build;
  /// empty for version 1, which recorded none).
  std::uint32_t version() const noexcept { return version_; }
  const std::string& writer() const noexcept { return writer_; }
  /// For messages: "format version 2 by burden 0.1.0, git ff1962c", or for version 1 "format
  /// version 1 by a build of December 2026 (it recorded none)".
  std::string written_by() const {
    return "format version " + std::to_string(version_) + " by " +
           (writer_.empty() ? std::string("a build of December 2026 (it recorded none)") : writer_);
  }
  const std::string& composition() const noexcept { return composition_; }
  const std::vector<Entry>& sections() const noexcept { return entries_; }
  std::size_t file_size() const noexcept { return data_.size(); }
  bool has(std::string_view name) const {
    for (const Entry& e : entries_)
      if (e.name == name) return true;
    return false;
  }
  /// Section `name`; throws CheckpointError if the file has none.
  SectionIn section(std::string_view name) const {
    for (const Entry& e : entries_)
      if (e.name == name) return SectionIn(path_, e.name, data_.data() + payload_ + e.offset, e.size, written_by());
    std::string list;
    for (const Entry& e : entries_) list += (list.empty() ? "" : ", ") + e.name;
    fail(std::string(name), "missing: the checkpoint has the sections " + list + " (" + written_by() + ")");
  }
  /// Refuse a checkpoint of another model composition.
  void require_composition(const std::string& mine) const {
    if (composition_ != mine)
      fail("header", "written by a model of another composition; this model is\n  " + mine +
                         "\nthe checkpoint's (" + written_by() + ")\n  " + composition_);
  }

 private:
  [[noreturn]] void fail(const std::string& section, const std::string& message) const {
    throw CheckpointError(path_, section, message);
  }
  /// ", by <writer>" of a later version's file, read as version 2 lays it out (the part every
  /// later version keeps), or "" where that part does not parse.
  std::string later_writer(std::uint64_t hsize, bool fits) const {
    if (!fits) return "";
    const char* h = data_.data() + 24;
    std::uint32_t stored;
    std::memcpy(&stored, h + hsize, 4);
    if (crc32(h, hsize) != stored) return "";
    try {
      SectionIn header(path_, "header", h, hsize);
      std::string composition, writer;
      header.get(composition, writer);
      return writer.empty() ? "" : " by " + writer;
    } catch (const CheckpointError&) {
      return "";
    }
  }
  static std::string hex(std::uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "%08X", v);
    return b;
  }
  std::string path_, data_, composition_, writer_;
  std::uint32_t version_ = 0;
  std::uint64_t payload_ = 0;
  std::vector<Entry> entries_;
};

/// Sections under a name prefix: several states of one type in one file (a study's settled bed,
/// "bed.", and the case running from a copy of it, "case."). Pass these where a state's save()
/// and load() take the writer and the reader.
class PrefixedWriter {
 public:
  PrefixedWriter(CheckpointWriter& w, std::string prefix) : w_(w), prefix_(std::move(prefix)) {}
  SectionOut& section(const std::string& name) { return w_.section(prefix_ + name); }

 private:
  CheckpointWriter& w_;
  std::string prefix_;
};
class PrefixedReader {
 public:
  PrefixedReader(const CheckpointReader& r, std::string prefix) : r_(r), prefix_(std::move(prefix)) {}
  SectionIn section(std::string_view name) const { return r_.section(prefix_ + std::string(name)); }
  bool has(std::string_view name) const { return r_.has(prefix_ + std::string(name)); }

 private:
  const CheckpointReader& r_;
  std::string prefix_;
};

/// What save_checkpoint and load_checkpoint work with: a state that names its composition and
/// writes and reads its own sections (Solver<Model>, scenes::SlotStudy).
template <class T>
concept Checkpointable = requires(const T& c, T& m, CheckpointWriter& w, const CheckpointReader& r) {
  { c.checkpoint_composition() } -> std::convertible_to<std::string>;
  c.save(w);
  m.load(r);
};

/// Write `state` (and whatever `extra` adds: a program's own sections, "app:..." by convention)
/// to `path`, atomically. Returns the file's size in bytes.
template <Checkpointable T>
std::size_t save_checkpoint(const std::string& path, const T& state,
                            const std::function<void(CheckpointWriter&)>& extra = {}, const WriteHook& hook = {}) {
  if (!detail::little_endian()) throw CheckpointError(path, "file", "burden writes checkpoints on little-endian machines only");
  CheckpointWriter w(state.checkpoint_composition());
  state.save(w);
  if (extra) extra(w);
  return w.write(path, hook);
}

/// Read `path` into `state` (built as the checkpointed scene was: same materials, walls,
/// settings, mesh); `extra` reads the program's own sections. Throws CheckpointError on a file
/// of another version or model, a truncated or corrupted one, or a scene that does not match;
/// the checks come before `state` changes.
template <Checkpointable T>
void load_checkpoint(const std::string& path, T& state, const std::function<void(const CheckpointReader&)>& extra = {}) {
  const CheckpointReader r(path);
  r.require_composition(state.checkpoint_composition());
  state.load(r);
  if (extra) extra(r);
}

// ---------------------------------------------------------------- when to write them

namespace detail {
inline volatile std::sig_atomic_t stop_signal = 0;
extern "C" inline void on_stop_signal(int s) { stop_signal = s; }
}  // namespace detail

/// A clean stop on SIGINT, SIGTERM or SIGUSR1: while one of these is alive, the first such signal
/// only sets a flag (a volatile std::sig_atomic_t) that the run loop checks between steps, to
/// write a final checkpoint and return; a second signal has its default effect (stops at once).
/// SIGUSR1 is for MPI runs: Open MPI's mpirun passes it on to every rank as it is, where a
/// SIGTERM to mpirun is followed by a SIGKILL to the ranks a few seconds later, perhaps before a
/// large checkpoint is written. The destructor puts the previous handlers back.
class StopSignal {
 public:
  StopSignal() {
    detail::stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = detail::on_stop_signal;
    sigemptyset(&sa.sa_mask);
    // the second Ctrl-C is not caught; interrupted system calls (a write to a pipe) resume
    sa.sa_flags = SA_RESETHAND | SA_RESTART;
    for (std::size_t k = 0; k < std::size(signals); ++k) ::sigaction(signals[k], &sa, &old_[k]);
  }
  ~StopSignal() {
    for (std::size_t k = 0; k < std::size(signals); ++k) ::sigaction(signals[k], &old_[k], nullptr);
  }
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  bool requested() const noexcept { return detail::stop_signal != 0; }
  /// The signal that asked for the stop (SIGINT, SIGTERM, SIGUSR1), or 0.
  int signal() const noexcept { return detail::stop_signal; }
  const char* name() const noexcept {
    switch (detail::stop_signal) {
      case SIGINT: return "SIGINT";
      case SIGTERM: return "SIGTERM";
      case SIGUSR1: return "SIGUSR1";
      default: return "none";
    }
  }

 private:
  static constexpr int signals[] = {SIGINT, SIGTERM, SIGUSR1};
  struct sigaction old_[std::size(signals)] {};
};

/// When a run writes its checkpoints: every so much simulated time or so many steps, and/or every
/// so many wall-clock seconds (each 0: off). due() is asked between steps.
class CheckpointPolicy {
 public:
  double every_time = 0;            ///< s of simulated time
  std::uint64_t every_steps = 0;    ///< steps
  double every_wall = 0;            ///< s of wall-clock time

  /// "--checkpoint-every": "0.5" or "0.5s" (simulated seconds), "2000steps" (steps). Throws
  /// ParameterError otherwise.
  void set_every(const std::string& text) {
    std::string t;
    for (char c : text)
      if (c != ' ') t += c;
    auto bad = [&] {
      throw ParameterError("checkpoint-every", "parameter 'checkpoint-every' = '" + text +
                                                   "' is not understood; allowed: simulated seconds (0.5, 0.5s) or "
                                                   "steps (2000steps)");
    };
    bool steps = t.size() > 5 && t.substr(t.size() - 5) == "steps";
    std::string num = steps ? t.substr(0, t.size() - 5) : (!t.empty() && t.back() == 's' ? t.substr(0, t.size() - 1) : t);
    std::size_t used = 0;
    double v = -1;
    try {
      v = std::stod(num, &used);
    } catch (const std::exception&) {  // stod: not a number, or out of range
      bad();
    }
    if (used != num.size() || !(v >= 0) || !std::isfinite(v) || (steps && v != std::floor(v))) bad();
    every_steps = steps ? static_cast<std::uint64_t>(v) : 0;
    every_time = steps ? 0.0 : v;
  }
  bool enabled() const noexcept { return every_time > 0 || every_steps > 0 || every_wall > 0; }

  /// Start counting from (time, step), now on the wall clock.
  void start(double time, std::uint64_t step) {
    mark_ = slot(time);
    step_ = step;
    wall_ = std::chrono::steady_clock::now();
  }
  /// A checkpoint is due at (time, step): a multiple of every_time or every_steps was passed
  /// since the last one, or every_wall seconds went by.
  bool due(double time, std::uint64_t step) const { return due_by_run(time, step) || due_by_wall(); }
  /// The simulated-time and step criteria alone: the same answer in every process of a run
  /// (MPI ranks need no message to agree on it).
  bool due_by_run(double time, std::uint64_t step) const {
    return (every_steps > 0 && step / every_steps != step_ / every_steps) || (every_time > 0 && slot(time) != mark_);
  }
  /// The wall-clock criterion alone: each process's own clock.
  bool due_by_wall() const {
    return every_wall > 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_).count() >= every_wall;
  }
  /// A checkpoint was written at (time, step).
  void written(double time, std::uint64_t step) { start(time, step); }

 private:
  long long slot(double time) const { return every_time > 0 ? std::llround(std::floor(time / every_time + 1e-9)) : 0; }
  long long mark_ = 0;
  std::uint64_t step_ = 0;
  std::chrono::steady_clock::time_point wall_ = std::chrono::steady_clock::now();
};

}  // namespace burden::io
