// The same pack with its BRCK section remade for another brick size (the maker the baker uses),
// every other section copied as stored: compares brick sizes on one pack in one bench run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "limner/result.h"

namespace limner::bench {

Result<std::vector<std::byte>> with_brick_size(std::span<const std::byte> pack_bytes, uint32_t brick);

}  // namespace limner::bench
