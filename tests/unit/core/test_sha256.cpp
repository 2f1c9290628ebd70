#include <gtest/gtest.h>

#include <string>

#include "csg/sha256.hpp"
#include "csg_test.hpp"

using csg::Sha256;
using csg::sha256_hex;

// FIPS 180-4 / NIST CAVP example vectors.
TEST(Sha256, NistVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
      "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(
      sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrsm"
                 "nopqrstnopqrstu"),
      "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, IncrementalEqualsOneShot) {
  std::string msg;
  for (int i = 0; i < 1000; ++i) msg += static_cast<char>(i * 7 + 3);
  for (std::size_t chunk : {1u, 3u, 55u, 56u, 63u, 64u, 65u, 200u}) {
    Sha256 h;
    for (std::size_t at = 0; at < msg.size(); at += chunk) h.update(msg.data() + at, std::min(chunk, msg.size() - at));
    EXPECT_EQ(csg::to_hex(h.finish()), sha256_hex(msg)) << "chunk " << chunk;
  }
}

// Block-boundary lengths checked against coreutils' sha256sum, an independent implementation.
TEST(Sha256, MatchesSha256sumAtBlockBoundaries) {
  if (csg::test::run("command -v sha256sum").exit_code != 0) GTEST_SKIP() << "sha256sum not installed";
  csg::test::TempDir dir;
  for (std::size_t n : {55u, 56u, 63u, 64u, 65u, 119u, 120u, 127u, 128u, 1000u}) {
    std::string msg;
    for (std::size_t i = 0; i < n; ++i) msg.push_back(static_cast<char>('a' + (i * 7) % 26));
    const auto file = dir / ("m" + std::to_string(n));
    csg::test::write_text(file, msg);
    const auto r = csg::test::run("sha256sum " + csg::test::quote(file.string()));
    ASSERT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.out.substr(0, 64), sha256_hex(msg)) << "length " << n;
  }
}
