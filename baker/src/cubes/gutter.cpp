// Where a tiling shows the texels around a cube: the atlas keeps them as a 1-texel gutter, so
// trilinear filtering across a cube face, edge or corner reads what the neighbour holds there
// and the GPU sees one continuous texture (format/SPEC.md, ATLS gutter).
#include "limner/cubes.h"

namespace limner {

TexelSource gutter_source(int cube, std::array<int, 3> t, int C, int colours) {
  const pack::CubeFaces mine = pack::cube_faces(uint32_t(cube), uint32_t(colours));
  const int neg[3] = {mine.neg_x, mine.neg_y, mine.neg_z}, pos[3] = {mine.pos_x, mine.pos_y, mine.pos_z};
  TexelSource src{cube, t};
  bool outside = false;
  for (int a = 0; a < 3; ++a) {
    if (t[size_t(a)] < 0) src.texel[size_t(a)] = C - 1, outside = true;
    if (t[size_t(a)] >= C) src.texel[size_t(a)] = 0, outside = true;
  }
  if (!outside) return src;
  // The neighbour across each face that t leaves by: its face of the opposite side has this
  // cube's colour. Across an edge or a corner no single cube need match every face, but those
  // texels are the edge and corner voxels that every cube of a set shares; the cube matching
  // the most faces (the first face first) is taken.
  int best = -1, best_score = -1;
  const int count = int(pack::cube_count(uint32_t(colours)));
  for (int j = 0; j < count; ++j) {
    const pack::CubeFaces f = pack::cube_faces(uint32_t(j), uint32_t(colours));
    const int fneg[3] = {f.neg_x, f.neg_y, f.neg_z}, fpos[3] = {f.pos_x, f.pos_y, f.pos_z};
    int score = 0;
    for (int a = 0; a < 3; ++a) {
      const int weight = 1 << (2 - a);
      if (t[size_t(a)] < 0 && fpos[a] == neg[a]) score += weight;
      if (t[size_t(a)] >= C && fneg[a] == pos[a]) score += weight;
    }
    if (score > best_score) best_score = score, best = j;
  }
  src.cube = best;
  return src;
}

GutterTable::GutterTable(int C, int colours) : C_(C) {
  const int count = int(pack::cube_count(uint32_t(colours)));
  beyond_.resize(size_t(count) * 27);
  const int probe[3] = {-1, 0, C};
  for (int i = 0; i < count; ++i)
    for (int d = 0; d < 27; ++d)
      beyond_[size_t(i) * 27 + size_t(d)] =
          gutter_source(i, {probe[d % 3], probe[d / 3 % 3], probe[d / 9]}, C, colours).cube;
}

TexelSource GutterTable::operator()(int cube, std::array<int, 3> t) const {
  int d = 0, scale = 1;
  for (int& c : t) {
    const int side = c < 0 ? 0 : c >= C_ ? 2 : 1;
    if (side == 0) c = C_ - 1;
    if (side == 2) c = 0;
    d += side * scale;
    scale *= 3;
  }
  return {beyond_[size_t(cube) * 27 + size_t(d)], t};
}

}  // namespace limner
