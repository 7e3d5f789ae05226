// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The EXT_bspline_mesh_compression streams of a GLB, for the tests and the
// benchmark: [{bytes (a view into the file), fileOffset, layers, attributes
// (the extension's semantic -> id)}], in mesh and primitive order.
'use strict';

function compressedStreams(glb) {
  const dv = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  const jsonLength = dv.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLength)));
  const binOffset = 20 + jsonLength + 8;
  const bin = glb.subarray(binOffset);
  const list = [];
  for (const mesh of json.meshes || []) {
    for (const p of mesh.primitives) {
      const ext = p.extensions && p.extensions.EXT_bspline_mesh_compression;
      if (!ext) continue;
      const view = json.bufferViews[ext.bufferView];
      const start = view.byteOffset || 0;
      list.push({bytes: bin.subarray(start, start + view.byteLength), fileOffset: binOffset + start,
                 layers: ext.layers || [], attributes: ext.attributes || {}});
    }
  }
  return list;
}

module.exports = {compressedStreams};
