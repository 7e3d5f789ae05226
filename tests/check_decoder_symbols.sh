#!/bin/sh
# The decoder-only library holds no encoder stage, and a program linked
# against it alone holds no encoder at all (ctest DecoderOnly.NoEncoderSymbols).
#   check_decoder_symbols.sh LIBSPLINEMESH_DECODER.a DECODER_ONLY_PROGRAM
# 1. The library: nothing of segmentation (METIS), fitting, or the JPEG 2000
#    encoder, defined or referenced.
# 2. The program (linked with --gc-sections): no Encode* function, no range
#    encoder, no OpenJPEG compressor. The range-coded sections whose encoder
#    and decoder share their models (`Io<kEncode>` templates) keep both halves
#    in one file; the linker drops the encoder halves no decoder calls.
set -eu
lib=$1
bin=$2
status=0
found=$(nm -C "$lib" | grep -E 'METIS_|splinemesh::Segment|splinemesh::Fit|EncodeJ2k|opj_(create_compress|setup_encoder|start_compress|encode)' || true)
if [ -n "$found" ]; then
  echo "$lib holds encoder stages:"
  echo "$found" | head -20
  status=1
fi
found=$(nm -C "$bin" | grep -E 'splinemesh::(Encode[A-Za-z]*\(|RangeEncoder|[A-Za-z]*::Encode\(|Fit|Segment)|METIS_|opj_(create_compress|setup_encoder|start_compress|encode)' || true)
if [ -n "$found" ]; then
  echo "$bin links encoder code:"
  echo "$found" | head -20
  status=1
fi
[ $status -eq 0 ] && echo "no encoder in $lib or $bin"
exit $status
