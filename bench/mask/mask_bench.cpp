// mask_bench: time and size of the MASK section for a recipe's labels, in one run:
//  - baseline: the 1.0/1.1 form, one Int32Grid "labels" (encode_label_mask);
//  - the 1.2 form, one FloatGrid level set per object (encode_object_masks), and its decoder.
// Best of 3 runs each, on all cores (LIMNER_THREADS=n to limit). Checks the round trip.
//   mask_bench [RECIPE]   (default samples/brain/brain.json, run from the repository root)
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <thread>

#include "limner/pack.h"
#include "limner/pipeline.h"
#include "limner/recipe.h"
#include "pipeline/pipeline_internal.h"

namespace {

using Clock = std::chrono::steady_clock;

// Stored size of a MASK section holding `bytes` with `codec`, as a pack writer stores it.
uint64_t section_bytes(std::span<const std::byte> bytes, std::array<int64_t, 3> dims, limner::pack::Codec codec) {
  using namespace limner;
  PackWriter w;
  SectionShape s;
  s.element_type = pack::kElemBytes, s.rank = 3;
  for (size_t a = 0; a < 3; ++a) s.dims[a] = uint32_t(dims[a]), s.spacing[a] = 1;
  if (!w.add(pack::kKindMask, 0, s, bytes, codec).ok()) return 0;
  const std::vector<std::byte> file = w.finish_memory();
  auto r = PackReader::open_memory(file);
  return r.ok() ? r->find(pack::kKindMask)->stored_size : 0;
}

double best_of_3(const std::function<bool()>& f) {
  double best = 1e30;
  for (int i = 0; i < 3; ++i) {
    const auto t = Clock::now();
    if (!f()) return -1;
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace limner;
  const std::string path = argc > 1 ? argv[1] : "samples/brain/brain.json";
  const int threads = std::getenv("LIMNER_THREADS") ? std::atoi(std::getenv("LIMNER_THREADS"))
                                                    : int(std::thread::hardware_concurrency());
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(std::max(1, threads)));
  auto recipe = load_recipe(path);
  detail::Inputs in;
  if (!recipe.ok() || !detail::load_inputs(*recipe, in).ok() || in.object_of_voxel.empty()) {
    std::fprintf(stderr, "mask_bench: cannot load the labels of %s\n", path.c_str());
    return 1;
  }
  const auto dims = in.volume.grid.dims;
  const auto spacing = in.volume.grid.spacing;
  std::vector<MaskObject> objects;
  for (size_t i = 0; i < recipe->objects.size(); ++i) objects.push_back({recipe->objects[i].name, uint32_t(i + 1)});
  const std::vector<int32_t> labels(in.object_of_voxel.begin(), in.object_of_voxel.end());

  std::vector<std::byte> old_bytes, new_bytes;
  const double t_old = best_of_3([&] {
    auto r = encode_label_mask(dims, labels, spacing);
    return r.ok() && (old_bytes = std::move(*r), true);
  });
  const double t_new = best_of_3([&] {
    auto r = encode_object_masks(dims, in.object_of_voxel, objects, spacing);
    return r.ok() && (new_bytes = std::move(*r), true);
  });
  bool same = false;
  const double t_decode = best_of_3([&] {
    auto r = decode_object_masks(new_bytes, dims, objects);
    return r.ok() && (same = *r == in.object_of_voxel, true);
  });
  if (t_old < 0 || t_new < 0 || t_decode < 0 || !same) {
    std::fprintf(stderr, "mask_bench: an encoder or the round trip failed\n");
    return 1;
  }
  std::printf("mask_bench: %s, %lldx%lldx%lld voxels, %zu objects, %d threads\n", path.c_str(), (long long)dims[0],
              (long long)dims[1], (long long)dims[2], objects.size(), threads);
  std::printf("  1.1 Int32Grid \"labels\" (baseline)  encode %.3f s  %9zu bytes\n", t_old, old_bytes.size());
  std::printf("  1.2 level set per object           encode %.3f s  %9zu bytes  (%.2fx the time, %.2fx the bytes)\n",
              t_new, new_bytes.size(), t_new / t_old, double(new_bytes.size()) / double(old_bytes.size()));
  std::printf("  in a pack: 1.1 codec none %zu bytes; 1.2 codec none %llu, zstd %llu bytes\n", old_bytes.size(),
              (unsigned long long)section_bytes(new_bytes, dims, pack::kCodecNone),
              (unsigned long long)section_bytes(new_bytes, dims, pack::kCodecZstd));
  std::printf("  1.2 decode to labels               %.3f s, round trip exact\n", t_decode);
  return 0;
}
