#!/usr/bin/env bash
# Small bad inputs for the transfer CLI tests, written into $1.
set -euo pipefail
dir=$1
mkdir -p "$dir"
rm -f "$dir"/out_* "$dir"/liver.*
printf 'this is not a NIfTI file' > "$dir/junk.nii.gz"
printf 'this is not a PNG file' > "$dir/junk.png"
# 4x4 grey ramp, an all-black mask and a flat grey image (PGM: OpenImageIO reads PNM).
{ printf 'P5\n4 4\n255\n'; for i in $(seq 0 15); do printf "\\$(printf '%03o' $((i * 16)))"; done; } > "$dir/grey.pgm"
{ printf 'P5\n4 4\n255\n'; head -c 16 /dev/zero; } > "$dir/black.pgm"
{ printf 'P5\n4 4\n255\n'; for i in $(seq 0 15); do printf '\200'; done; } > "$dir/flat.pgm"
# 2x2x2 float32 little-endian volumes: voxel (1,0,0) NaN / +Inf; and non-integral "labels".
one='\000\000\200\077'
printf "${one}\000\000\300\177${one}${one}${one}${one}${one}${one}" > "$dir/nan.raw"
printf "${one}\000\000\200\177${one}${one}${one}${one}${one}${one}" > "$dir/inf.raw"
printf "${one}\000\000\300\077${one}${one}${one}${one}${one}${one}" > "$dir/float.raw"
for f in nan inf float; do
  printf '{"dims":[2,2,2],"type":"float32","byte_order":"little"}' > "$dir/$f.raw.json"
done
