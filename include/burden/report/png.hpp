// SPDX-License-Identifier: MIT
// In the burden::report component (link burden::report): reporting, not the simulator.
// burden::io: an RGB8 image and a self-contained PNG encoder (pixels; no physical units here).
// The encoder writes deflate *stored* blocks, so it needs nothing but the standard library; define
// BURDEN_WITH_ZLIB (and link zlib) to have zlib's compress2 make the files several times smaller.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef BURDEN_WITH_ZLIB
#include <zlib.h>
#endif

namespace burden::io {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend constexpr bool operator==(const Rgb&, const Rgb&) = default;
};

/// Mix a into b: t = 0 gives a, t = 1 gives b (rounded, per channel).
constexpr Rgb mix(Rgb a, Rgb b, double t) noexcept {
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  auto ch = [t](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(x + (static_cast<double>(y) - x) * t + 0.5);
  };
  return {ch(a.r, b.r), ch(a.g, b.g), ch(a.b, b.b)};
}

/// Row-major RGB8 raster, row 0 at the top. Out-of-range writes are ignored (drawing code clips
/// for free), out-of-range reads throw.
class Image {
 public:
  Image() = default;
  Image(int width, int height, Rgb background = {255, 255, 255}) : w_(width), h_(height) {
    if (width < 0 || height < 0) throw std::invalid_argument("burden::io::Image: negative size");
    px_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), background);
  }

  int width() const noexcept { return w_; }
  int height() const noexcept { return h_; }
  bool contains(int x, int y) const noexcept { return x >= 0 && y >= 0 && x < w_ && y < h_; }

  void fill(Rgb c) { std::fill(px_.begin(), px_.end(), c); }
  void set(int x, int y, Rgb c) noexcept {
    if (contains(x, y)) px_[index(x, y)] = c;
  }
  /// Alpha-blend c over the pixel: alpha = 1 replaces it, 0 leaves it (anti-aliased edges).
  void blend(int x, int y, Rgb c, double alpha) noexcept {
    if (!contains(x, y) || !(alpha > 0)) return;
    Rgb& p = px_[index(x, y)];
    p = alpha >= 1 ? c : mix(p, c, alpha);
  }
  /// Copies `src` with its top-left corner at (x, y); what falls outside is dropped.
  void paste(const Image& src, int x, int y) noexcept {
    for (int j = 0; j < src.h_; ++j)
      for (int i = 0; i < src.w_; ++i) set(x + i, y + j, src.px_[src.index(i, j)]);
  }
  Rgb at(int x, int y) const {
    if (!contains(x, y)) throw std::out_of_range("burden::io::Image::at: pixel outside the image");
    return px_[index(x, y)];
  }
  const std::vector<Rgb>& pixels() const noexcept { return px_; }

 private:
  std::size_t index(int x, int y) const noexcept {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(x);
  }
  int w_ = 0, h_ = 0;
  std::vector<Rgb> px_;
};

namespace detail {

/// CRC-32 (ISO 3309 / PNG), reflected polynomial 0xEDB88320, table built once.
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc = 0) noexcept {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

/// Adler-32 of the uncompressed zlib payload (RFC 1950).
inline std::uint32_t adler32(const std::uint8_t* data, std::size_t n) noexcept {
  std::uint32_t a = 1, b = 0;
  while (n > 0) {
    // 5552 is the largest block for which b cannot overflow 32 bits before the modulo.
    const std::size_t k = std::min<std::size_t>(n, 5552);
    for (std::size_t i = 0; i < k; ++i) {
      a += data[i];
      b += a;
    }
    a %= 65521u;
    b %= 65521u;
    data += k;
    n -= k;
  }
  return (b << 16) | a;
}

inline void put_u32be(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

/// A zlib stream (RFC 1950) of deflate stored blocks (RFC 1951, BTYPE = 00), at most 65535 bytes
/// each: valid for any reader, no compression.
inline std::vector<std::uint8_t> zlib_stored(const std::vector<std::uint8_t>& raw) {
  std::vector<std::uint8_t> z;
  z.reserve(raw.size() + raw.size() / 65535 * 5 + 16);
  z.push_back(0x78);  // CMF: deflate, 32 KiB window
  z.push_back(0x01);  // FLG: fastest level; (0x78 * 256 + 0x01) % 31 == 0
  std::size_t pos = 0;
  do {
    const std::size_t len = std::min<std::size_t>(raw.size() - pos, 65535);
    const bool last = pos + len == raw.size();
    z.push_back(last ? 1 : 0);  // BFINAL, BTYPE = 00; the rest of the byte is padding
    const auto l = static_cast<std::uint16_t>(len);
    const auto nl = static_cast<std::uint16_t>(~l);
    z.push_back(static_cast<std::uint8_t>(l & 0xFF));
    z.push_back(static_cast<std::uint8_t>(l >> 8));
    z.push_back(static_cast<std::uint8_t>(nl & 0xFF));
    z.push_back(static_cast<std::uint8_t>(nl >> 8));
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos),
             raw.begin() + static_cast<std::ptrdiff_t>(pos + len));
    pos += len;
  } while (pos < raw.size());
  put_u32be(z, adler32(raw.data(), raw.size()));
  return z;
}

inline void put_chunk(std::vector<std::uint8_t>& out, const char type[4],
                      const std::vector<std::uint8_t>& data) {
  put_u32be(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  // The CRC covers the chunk type and data, not the length.
  put_u32be(out, crc32(out.data() + start, out.size() - start));
}

/// Build the PNG (8-bit truecolour, no interlace, filter 0 on every row) with `deflate` turning
/// the raw scanlines into a zlib stream.
template <class Deflate>
std::vector<std::uint8_t> encode_png_with(const Image& img, Deflate&& deflate) {
  if (img.width() <= 0 || img.height() <= 0)
    throw std::invalid_argument("burden::io::encode_png: PNG needs a non-empty image");
  const auto w = static_cast<std::size_t>(img.width());
  const auto h = static_cast<std::size_t>(img.height());
  std::vector<std::uint8_t> raw;
  raw.reserve(h * (3 * w + 1));
  for (std::size_t y = 0; y < h; ++y) {
    raw.push_back(0);  // filter type None
    for (std::size_t x = 0; x < w; ++x) {
      const Rgb& p = img.pixels()[y * w + x];
      raw.push_back(p.r);
      raw.push_back(p.g);
      raw.push_back(p.b);
    }
  }
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  put_u32be(ihdr, static_cast<std::uint32_t>(w));
  put_u32be(ihdr, static_cast<std::uint32_t>(h));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // bit depth 8, colour type RGB, deflate, filter, no interlace
  put_chunk(out, "IHDR", ihdr);
  put_chunk(out, "IDAT", deflate(raw));
  put_chunk(out, "IEND", {});
  return out;
}

}  // namespace detail

/// The PNG file as bytes, uncompressed (deflate stored blocks); always available.
inline std::vector<std::uint8_t> encode_png_stored(const Image& img) {
  return detail::encode_png_with(img, detail::zlib_stored);
}

#ifdef BURDEN_WITH_ZLIB
/// The PNG file as bytes, compressed by zlib at `level` (0..9).
inline std::vector<std::uint8_t> encode_png_zlib(const Image& img, int level = 6) {
  return detail::encode_png_with(img, [level](const std::vector<std::uint8_t>& raw) {
    uLongf n = compressBound(static_cast<uLong>(raw.size()));
    std::vector<std::uint8_t> z(n);
    if (compress2(z.data(), &n, raw.data(), static_cast<uLong>(raw.size()), level) != Z_OK)
      throw std::runtime_error("burden::io::encode_png_zlib: zlib compress2 failed");
    z.resize(n);
    return z;
  });
}
#endif

/// The PNG file as bytes: zlib-compressed when BURDEN_WITH_ZLIB is defined, else stored. (Define
/// it the same way in every translation unit of a program.)
inline std::vector<std::uint8_t> encode_png(const Image& img) {
#ifdef BURDEN_WITH_ZLIB
  return encode_png_zlib(img);
#else
  return encode_png_stored(img);
#endif
}

/// Write img as a PNG file; throws std::runtime_error naming the path when it cannot be written.
inline void write_png(const std::string& path, const Image& img) {
  const std::vector<std::uint8_t> bytes = encode_png(img);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("burden::io::write_png: cannot open '" + path + "' for writing");
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) throw std::runtime_error("burden::io::write_png: failed writing '" + path + "'");
}

}  // namespace burden::io
