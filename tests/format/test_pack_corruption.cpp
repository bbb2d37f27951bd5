// Damaged packs: every single-byte change of the header and table, every truncation, payload damage.
// Each must give an error value (or, after resealing, a pack that still validates) and never crash;
// the sanitizer build runs these too.
#include "test_util.h"

namespace limner {
namespace {

bool is_format_error(Errc e) {
  return e == Errc::not_a_pack || e == Errc::truncated || e == Errc::corrupt || e == Errc::checksum_mismatch ||
         e == Errc::unsupported_version || e == Errc::unsupported_feature;
}

// Opens, and if that works validates and reads every section. Returns the first error or ok.
Errc exercise(const std::vector<std::byte>& b) {
  auto r = PackReader::open_memory(b);
  if (!r) {
    EXPECT_FALSE(r.error().message.empty());
    return r.error().code;
  }
  for (const auto& e : r->sections()) {
    auto d = r->read(e);
    if (d) {
      EXPECT_EQ(d->size(), e.raw_size);
    }
    (void)r->verify(e);
  }
  Status s = r->validate();
  return s ? Errc::ok : s.error().code;
}

TEST(Corruption, EverySingleByteChangeOfHeaderAndTableIsCaught) {
  const auto good = test::small_pack();
  const pack::FileHeader h = test::header_of(good);
  std::vector<uint64_t> positions;
  for (uint64_t i = 0; i < sizeof(pack::FileHeader); ++i) positions.push_back(i);
  const uint64_t table_end = h.table_offset + uint64_t(h.section_count) * h.entry_size;
  for (uint64_t i = h.table_offset; i < table_end; ++i) positions.push_back(i);
  size_t tried = 0;
  for (uint64_t pos : positions) {
    for (int v = 0; v < 256; ++v) {
      if (std::byte(v) == good[pos]) continue;
      auto b = good;
      b[pos] = std::byte(v);
      auto r = PackReader::open_memory(b);
      // The header and the table are checksummed: any change there must be refused at open.
      ASSERT_FALSE(r.ok()) << "byte " << pos << " = " << v;
      ASSERT_TRUE(is_format_error(r.error().code)) << errc_name(r.error().code);
      ++tried;
    }
  }
  EXPECT_EQ(tried, positions.size() * 255);
}

TEST(Corruption, ResealedChangesAreStructurallyCheckedNeverCrash) {
  // With the checksums recomputed, the structural checks are what stands between the byte and a crash.
  const auto good = test::small_pack();
  const pack::FileHeader h = test::header_of(good);
  size_t refused = 0, accepted = 0;
  const int values[] = {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x20, 0x40, 0x7F, 0x80, 0xC0, 0xFE, 0xFF};
  for (uint64_t pos = 0; pos < good.size(); ++pos) {
    const bool in_header = pos < 120,
               in_table = pos >= h.table_offset && pos < h.table_offset + uint64_t(h.section_count) * h.entry_size;
    if (!in_header && !in_table) continue;
    for (int v : values) {
      if (std::byte(v) == good[pos]) continue;
      auto b = good;
      b[pos] = std::byte(v);
      test::reseal(b);
      const Errc e = exercise(b);
      ASSERT_TRUE(e == Errc::ok || is_format_error(e)) << "byte " << pos << ": " << errc_name(e);
      (e == Errc::ok ? accepted : refused)++;
    }
  }
  EXPECT_GT(refused, 1000u);
  EXPECT_GT(accepted, 0u) << "some bytes (reserved fields, spacing) do not matter";
}

TEST(Corruption, TruncationAtEveryLength) {
  const auto good = test::small_pack();
  for (size_t n = 0; n < good.size(); ++n) {
    std::vector<std::byte> b(good.begin(), good.begin() + n);
    auto r = PackReader::open_memory(b);
    ASSERT_FALSE(r.ok()) << n;
    EXPECT_EQ(r.error().code, Errc::truncated) << n << ": " << r.error().message;
  }
  auto longer = good;
  longer.push_back(std::byte{0});
  EXPECT_EQ(PackReader::open_memory(longer).error().code, Errc::corrupt);
}

TEST(Corruption, PayloadDamageIsFoundByValidate) {
  const auto good = test::small_pack();
  auto r0 = PackReader::open_memory(good);
  ASSERT_TRUE(r0.ok());
  for (size_t s = 0; s < r0->sections().size(); ++s) {
    const pack::SectionEntry e = r0->sections()[s];
    for (uint64_t off = e.offset; off < e.offset + e.stored_size; ++off) {
      auto b = good;
      b[off] ^= std::byte{0x10};
      auto r = PackReader::open_memory(b);
      ASSERT_TRUE(r.ok()) << "opening never reads payloads";
      Status v = r->validate();
      ASSERT_FALSE(v.ok());
      EXPECT_EQ(v.error().code, Errc::checksum_mismatch);
      EXPECT_NE(v.error().message.find(fourcc_string(e.kind)), std::string::npos) << v.error().message;
      EXPECT_NE(v.error().message.find("byte " + std::to_string(e.offset)), std::string::npos) << v.error().message;
      (void)r->read(e);  // decoding damaged bytes without the checksum must not crash either
      auto checked = r->read(e, true);
      EXPECT_EQ(checked.error().code, Errc::checksum_mismatch);
    }
  }
}

TEST(Corruption, RandomGarbageAndHugeFieldsNeverCrash) {
  auto good = test::small_pack();
  uint32_t s = 12345;
  for (int round = 0; round < 3000; ++round) {
    auto b = good;
    for (int k = 0; k < 1 + round % 6; ++k) {
      s = s * 1664525u + 1013904223u;
      const size_t pos = s % b.size();
      s = s * 1664525u + 1013904223u;
      b[pos] = std::byte(s >> 24);
    }
    if (round % 2) test::reseal(b);
    const Errc e = exercise(b);
    ASSERT_TRUE(e == Errc::ok || is_format_error(e) || e == Errc::out_of_memory) << errc_name(e);
  }
}

}  // namespace
}  // namespace limner
