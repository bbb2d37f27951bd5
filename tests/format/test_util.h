// Helpers for the pack format tests: small packs, patching header/table fields and resealing.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "limner/pack.h"
#include "reseal.h"

namespace limner::test {

template <class T>
std::span<const std::byte> bytes_of(const std::vector<T>& v) {
  return std::as_bytes(std::span(v));
}

inline SectionShape shape3(uint8_t type, uint32_t x, uint32_t y, uint32_t z, uint8_t channels = 1) {
  SectionShape s;
  s.element_type = type;
  s.channels = channels;
  s.rank = 3;
  s.dims[0] = x, s.dims[1] = y, s.dims[2] = z;
  return s;
}

inline pack::FileHeader header_of(const std::vector<std::byte>& b) {
  pack::FileHeader h;
  std::memcpy(&h, b.data(), sizeof(h));
  return h;
}
inline void set_header(std::vector<std::byte>& b, const pack::FileHeader& h) { std::memcpy(b.data(), &h, sizeof(h)); }

inline pack::SectionEntry entry_of(const std::vector<std::byte>& b, size_t i) {
  const pack::FileHeader h = header_of(b);
  pack::SectionEntry e;
  std::memcpy(&e, b.data() + h.table_offset + i * h.entry_size, sizeof(e));
  return e;
}
inline void set_entry(std::vector<std::byte>& b, size_t i, const pack::SectionEntry& e) {
  const pack::FileHeader h = header_of(b);
  std::memcpy(b.data() + h.table_offset + i * h.entry_size, &e, sizeof(e));
}

// A small pack: META (zstd), SVOL u8 (raw), TILE (raw), OBJS (raw).
inline std::vector<std::byte> small_pack() {
  PackWriter w;
  EXPECT_TRUE(w.add_json(pack::kKindMeta, 0, R"({"tool":"test"})").ok());
  std::vector<uint8_t> vol(4 * 3 * 2);
  for (size_t i = 0; i < vol.size(); ++i) vol[i] = uint8_t(i * 3);
  SectionShape vs = shape3(pack::kElemU8, 4, 3, 2);
  vs.value_range[1] = 69;
  EXPECT_TRUE(w.add(pack::kKindVolume, 0, vs, bytes_of(vol)).ok());
  std::vector<uint8_t> tile = {0, 1, 2, 4};  // a valid tiling: neighbouring faces match
  SectionShape ts = shape3(pack::kElemU8, 2, 2, 1);
  ts.params[pack::kTilingColours] = 2;
  EXPECT_TRUE(w.add(pack::kKindTiling, 0, ts, bytes_of(tile)).ok());
  std::vector<pack::ObjectParams> objs(1);
  std::memset(objs.data(), 0, sizeof(objs[0]));
  objs[0].label = 1;
  std::strcpy(objs[0].name, "bone");
  SectionShape os;
  os.element_type = pack::kElemStruct;
  os.dims[0] = 1;
  EXPECT_TRUE(w.add(pack::kKindObjects, 0, os, bytes_of(objs)).ok());
  return w.finish_memory();
}

inline std::vector<std::byte> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::vector<char> c((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<std::byte> b(c.size());
  if (!c.empty()) std::memcpy(b.data(), c.data(), c.size());
  return b;
}

}  // namespace limner::test
