# The WebAssembly decoder (configured by web/build-wasm.sh with emcmake and
# SPLINEMESH_DECODER_ONLY): the decoder-only library, OpenJPEG built for
# WebAssembly and the C interface in src/splinemesh_wasm.cc, linked into one
# file (the .wasm embedded) that runs in browsers, workers and Node.
add_executable(splinemesh_wasm src/splinemesh_wasm.cc)
target_link_libraries(splinemesh_wasm PRIVATE splinemesh_decoder)
set_target_properties(splinemesh_wasm PROPERTIES OUTPUT_NAME splinemesh_decoder SUFFIX ".js")
target_link_options(splinemesh_wasm PRIVATE
  -sMODULARIZE=1
  -sEXPORT_NAME=SplinemeshDecoderModule
  -sSINGLE_FILE=1
  -sENVIRONMENT=web,worker,node
  -sALLOW_MEMORY_GROWTH=1
  -sMAXIMUM_MEMORY=2147483648
  -sFILESYSTEM=0
  -sEXPORTED_FUNCTIONS=_malloc,_free
  -sEXPORTED_RUNTIME_METHODS=UTF8ToString
  --no-entry)
