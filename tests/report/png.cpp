// SPDX-License-Identifier: MIT
// PNG encoder: decoded back by an independent reader (bitwise CRC-32, plain Adler-32, a stored-
// block inflater; zlib's uncompress when available) and compared pixel by pixel.
#include <catch2/catch.hpp>

#include <burden/report/png.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "../io/io_test_util.hpp"

#ifdef BURDEN_WITH_ZLIB
#include <zlib.h>
#endif

using burden::io::Image;
using burden::io::Rgb;

namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

// Bit-at-a-time CRC-32: shares no code (or table) with the encoder.
std::uint32_t crc_bitwise(const std::uint8_t* d, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= d[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

std::uint32_t adler_plain(const std::vector<std::uint8_t>& d) {
  std::uint64_t a = 1, b = 0;
  for (std::uint8_t x : d) {
    a = (a + x) % 65521;
    b = (b + a) % 65521;
  }
  return static_cast<std::uint32_t>((b << 16) | a);
}

struct Decoded {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> idat;  // the zlib stream
  int chunks = 0;
};

// Parse the chunk structure; every CRC must match.
Decoded parse_png(const std::vector<std::uint8_t>& f) {
  const std::uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  REQUIRE(f.size() > 8);
  for (int i = 0; i < 8; ++i) REQUIRE(f[static_cast<std::size_t>(i)] == sig[i]);
  Decoded d;
  std::size_t p = 8;
  bool ended = false;
  while (p < f.size()) {
    REQUIRE(p + 12 <= f.size());
    const std::uint32_t len = be32(&f[p]);
    const std::string type(reinterpret_cast<const char*>(&f[p + 4]), 4);
    REQUIRE(p + 12 + len <= f.size());
    CHECK(crc_bitwise(&f[p + 4], len + 4) == be32(&f[p + 8 + len]));
    if (d.chunks == 0) REQUIRE(type == "IHDR");
    if (type == "IHDR") {
      REQUIRE(len == 13);
      d.width = be32(&f[p + 8]);
      d.height = be32(&f[p + 12]);
      CHECK(f[p + 16] == 8);  // bit depth
      CHECK(f[p + 17] == 2);  // RGB
      CHECK(f[p + 18] == 0);
      CHECK(f[p + 19] == 0);
      CHECK(f[p + 20] == 0);
    } else if (type == "IDAT") {
      d.idat.insert(d.idat.end(), f.begin() + static_cast<std::ptrdiff_t>(p + 8),
                    f.begin() + static_cast<std::ptrdiff_t>(p + 8 + len));
    } else if (type == "IEND") {
      CHECK(len == 0);
      ended = true;
    }
    ++d.chunks;
    p += 12 + len;
  }
  CHECK(ended);
  CHECK(p == f.size());
  return d;
}

// Inflate a zlib stream made only of stored blocks; checks header, LEN/NLEN and Adler-32.
std::vector<std::uint8_t> inflate_stored(const std::vector<std::uint8_t>& z, int* blocks = nullptr) {
  REQUIRE(z.size() >= 6);
  CHECK((z[0] & 0x0F) == 8);                 // deflate
  CHECK((z[0] * 256 + z[1]) % 31 == 0);      // header check bits
  CHECK((z[1] & 0x20) == 0);                 // no preset dictionary
  std::vector<std::uint8_t> out;
  std::size_t p = 2;
  bool final = false;
  int nb = 0;
  while (!final) {
    REQUIRE(p + 5 <= z.size());
    final = (z[p] & 1) != 0;
    REQUIRE(((z[p] >> 1) & 3) == 0);  // BTYPE stored
    const unsigned len = z[p + 1] | (z[p + 2] << 8);
    const unsigned nlen = z[p + 3] | (z[p + 4] << 8);
    REQUIRE((len ^ 0xFFFFu) == nlen);
    p += 5;
    REQUIRE(p + len <= z.size());
    out.insert(out.end(), z.begin() + static_cast<std::ptrdiff_t>(p),
               z.begin() + static_cast<std::ptrdiff_t>(p + len));
    p += len;
    ++nb;
  }
  REQUIRE(p + 4 == z.size());
  CHECK(be32(&z[p]) == adler_plain(out));
  if (blocks) *blocks = nb;
  return out;
}

Image test_pattern(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.set(x, y, {static_cast<std::uint8_t>(x * 7 + y), static_cast<std::uint8_t>(y * 3),
                     static_cast<std::uint8_t>(x ^ y)});
  return img;
}

void check_scanlines(const std::vector<std::uint8_t>& raw, const Image& img) {
  const auto w = static_cast<std::size_t>(img.width()), h = static_cast<std::size_t>(img.height());
  REQUIRE(raw.size() == h * (3 * w + 1));
  int bad = 0;
  for (std::size_t y = 0; y < h; ++y) {
    CHECK(raw[y * (3 * w + 1)] == 0);  // filter None
    for (std::size_t x = 0; x < w; ++x) {
      const Rgb c = img.at(static_cast<int>(x), static_cast<int>(y));
      const std::uint8_t* q = &raw[y * (3 * w + 1) + 1 + 3 * x];
      if (q[0] != c.r || q[1] != c.g || q[2] != c.b) ++bad;
    }
  }
  CHECK(bad == 0);
}

}  // namespace

TEST_CASE("png: CRC-32 and Adler-32 match their standard check values", "[io][png]") {
  const std::string s = "123456789";
  const auto* d = reinterpret_cast<const std::uint8_t*>(s.data());
  CHECK(burden::io::detail::crc32(d, s.size()) == 0xCBF43926u);
  const std::string w = "Wikipedia";
  CHECK(burden::io::detail::adler32(reinterpret_cast<const std::uint8_t*>(w.data()), w.size()) == 0x11E60398u);
  // Long input: the encoder's deferred modulo must agree with the per-byte one.
  std::vector<std::uint8_t> big(100000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint8_t>(255 - i % 7);
  CHECK(burden::io::detail::adler32(big.data(), big.size()) == adler_plain(big));
  CHECK(burden::io::detail::crc32(big.data(), big.size()) == crc_bitwise(big.data(), big.size()));
}

TEST_CASE("png: stored encoding decodes to the same pixels", "[io][png]") {
  const Image img = test_pattern(37, 11);
  const Decoded d = parse_png(burden::io::encode_png_stored(img));
  CHECK(d.width == 37);
  CHECK(d.height == 11);
  int blocks = 0;
  check_scanlines(inflate_stored(d.idat, &blocks), img);
  CHECK(blocks == 1);
}

TEST_CASE("png: images over 64 KiB of scanlines use several stored blocks", "[io][png]") {
  const Image img = test_pattern(200, 150);  // 150 * 601 = 90150 bytes
  const Decoded d = parse_png(burden::io::encode_png_stored(img));
  int blocks = 0;
  const std::vector<std::uint8_t> raw = inflate_stored(d.idat, &blocks);
  CHECK(blocks == 2);
  check_scanlines(raw, img);
#ifdef BURDEN_WITH_ZLIB
  // zlib itself accepts the stream (and so checks the Adler-32 independently).
  std::vector<std::uint8_t> back(raw.size() + 16);
  uLongf n = static_cast<uLongf>(back.size());
  REQUIRE(uncompress(back.data(), &n, d.idat.data(), static_cast<uLong>(d.idat.size())) == Z_OK);
  CHECK(n == raw.size());
#endif
}

#ifdef BURDEN_WITH_ZLIB
TEST_CASE("png: with BURDEN_WITH_ZLIB the file is compressed and decodes with zlib", "[io][png]") {
  Image img(300, 200, {250, 250, 250});
  for (int x = 0; x < 300; ++x) img.set(x, 100, {200, 10, 10});
  const std::vector<std::uint8_t> f = burden::io::encode_png(img);
  CHECK(f.size() < burden::io::encode_png_stored(img).size() / 10);
  const Decoded d = parse_png(f);
  std::vector<std::uint8_t> raw(200 * 901);
  uLongf n = static_cast<uLongf>(raw.size());
  REQUIRE(uncompress(raw.data(), &n, d.idat.data(), static_cast<uLong>(d.idat.size())) == Z_OK);
  CHECK(n == raw.size());
  check_scanlines(raw, img);
}
#endif

TEST_CASE("png: write_png writes the encoded bytes and names the path on failure", "[io][png]") {
  const auto dir = burden_test::scratch_dir("png");
  const Image img = test_pattern(5, 4);
  const auto path = (dir / "t.png").string();
  burden::io::write_png(path, img);
  const std::string s = burden_test::read_all(path);
  const std::vector<std::uint8_t> expect = burden::io::encode_png(img);
  CHECK(std::vector<std::uint8_t>(s.begin(), s.end()) == expect);

  const std::string bad = (dir / "no_such_dir" / "x.png").string();
  try {
    burden::io::write_png(bad, img);
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(bad) != std::string::npos);
  }
  CHECK_THROWS_AS(burden::io::encode_png(Image(0, 3)), std::invalid_argument);
}

TEST_CASE("png: Image clips writes and blends", "[io][png]") {
  Image img(4, 3, {0, 0, 0});
  img.set(-1, 0, {255, 255, 255});
  img.set(4, 0, {255, 255, 255});
  img.blend(0, 5, {255, 255, 255}, 1.0);
  for (const Rgb& p : img.pixels()) CHECK(p == Rgb{0, 0, 0});
  img.blend(1, 1, {200, 100, 50}, 0.5);
  CHECK(img.at(1, 1) == Rgb{100, 50, 25});
  img.blend(1, 1, {0, 0, 0}, 0.0);
  CHECK(img.at(1, 1) == Rgb{100, 50, 25});
  CHECK_THROWS_AS(img.at(4, 0), std::out_of_range);
  img.fill({9, 8, 7});
  CHECK(img.at(3, 2) == Rgb{9, 8, 7});
}

TEST_CASE("png: paste copies an image at an offset and clips at the edges", "[io][png]") {
  burden::io::Image dst(4, 3, {0, 0, 0});
  burden::io::Image src(2, 2, {9, 8, 7});
  src.set(1, 1, {1, 2, 3});
  dst.paste(src, 3, 2);  // only its top-left pixel lands
  CHECK(dst.at(3, 2) == burden::io::Rgb{9, 8, 7});
  CHECK(dst.at(2, 2) == burden::io::Rgb{0, 0, 0});
  dst.paste(src, 0, 0);
  CHECK(dst.at(1, 1) == burden::io::Rgb{1, 2, 3});
  CHECK(dst.at(0, 1) == burden::io::Rgb{9, 8, 7});
  CHECK(dst.at(2, 0) == burden::io::Rgb{0, 0, 0});
}
