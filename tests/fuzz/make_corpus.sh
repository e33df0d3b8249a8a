#!/usr/bin/env bash
# Seeds the npy fuzz corpus: a few small real comma2k19 .npy files plus hand-made variants
# (big endian, Fortran order, format 2.0/3.0, bool, bytes). Usage: make_corpus.sh CORPUS_DIR [DATA_DIR]
# CORPUS_DIR must lie outside the repository or in a git-ignored folder (a build directory).
set -euo pipefail

script_dir=$(cd "$(dirname "$0")" && pwd)
repo_dir=$(cd "$script_dir/../.." && pwd)
corpus_dir=${1:?usage: make_corpus.sh CORPUS_DIR [DATA_DIR]}
data_dir=${2:-$repo_dir/data/comma2k19-example}

mkdir -p "$corpus_dir"
corpus_dir=$(cd "$corpus_dir" && pwd)
case "$corpus_dir/" in
  "$repo_dir"/*)
    if ! git -C "$repo_dir" check-ignore -q "$corpus_dir"; then
      echo "make_corpus.sh: $corpus_dir is inside the repository and not git-ignored; use a build directory" >&2
      exit 1
    fi
    ;;
esac

segment=$(find "$data_dir" -type d -path '*processed_log' -print -quit)
if [[ -z "$segment" ]]; then
  echo "make_corpus.sh: no comma2k19 segment under $data_dir" >&2
  exit 1
fi
# Small real streams: 1-D t, 2-D C-order value, 2-D Fortran-order value, (N,1) value.
install -m 0644 "$segment/GNSS/live_gnss_qcom/t" "$corpus_dir/real_qcom_t"
install -m 0644 "$segment/GNSS/live_gnss_qcom/value" "$corpus_dir/real_qcom_value"
install -m 0644 "$segment/IMU/magnetometer/value" "$corpus_dir/real_magnetometer_fortran"
install -m 0644 "$segment/GNSS/live_gnss_ublox/value" "$corpus_dir/real_ublox_value"

# write_npy NAME MAJOR HEADER DATA_PRINTF: magic, version, little-endian header length, header, data.
write_npy() {
  local name=$1 major=$2 header=$3 data=$4
  local length=${#header}
  {
    printf '\x93NUMPY'
    printf "\\x$(printf %02x "$major")\\x00"
    printf "\\x$(printf %02x $((length & 255)))\\x$(printf %02x $((length >> 8)))"
    if [[ $major -ne 1 ]]; then printf '\x00\x00'; fi
    printf '%s' "$header"
    printf "$data"
  } > "$corpus_dir/$name"
}
one_be='\x3f\xf0\x00\x00\x00\x00\x00\x00'
write_npy be_f8 1 "{'descr': '>f8', 'fortran_order': False, 'shape': (2,), }" "$one_be$one_be"
write_npy fortran_i4 1 "{'descr': '<i4', 'fortran_order': True, 'shape': (2, 2), }" \
  '\x01\x00\x00\x00\x02\x00\x00\x00\x03\x00\x00\x00\x04\x00\x00\x00'
write_npy v2_f4 2 "{'shape': (1,), 'descr': '<f4', 'fortran_order': False}" '\x00\x00\xc0\x3f'
write_npy v3_i8 3 "{\"descr\": \">i8\", \"fortran_order\": False, \"shape\": (1, 1)}" '\x00\x00\x00\x00\x00\x00\x00\x07'
write_npy bool_b1 1 "{'descr': '|b1', 'fortran_order': False, 'shape': (3,), }" '\x00\x01\x01'
write_npy bytes_s3 1 "{'descr': '|S3', 'fortran_order': False, 'shape': (2,), }" 'ab\x00xyz'
write_npy empty_u1 1 "{'descr': '|u1', 'fortran_order': False, 'shape': (0, 5), }" ''
echo "make_corpus.sh: $(ls "$corpus_dir" | wc -l) seeds in $corpus_dir"
