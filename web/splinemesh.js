// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The JavaScript API of the WebAssembly decoder. Works in browsers (load
// splinemesh_decoder.js first, or pass its factory), in workers
// (importScripts) and in Node (require).
//
//   const decoder = await SplinemeshDecoder.createDecoder();
//   const mesh = decoder.decode(bytes, {layers: 0, prefixBytes: 0});
//   // mesh.positions (Float32Array, xyz), mesh.indices (Uint32Array),
//   // mesh.attributes [{kind, kindName, componentType, components,
//   //                   normalized, bits, array}], mesh.mode, mesh.layers
//
// decode() copies everything out of the module's memory and frees its own
// allocations before it returns, so nothing needs releasing; a stream it
// cannot decode throws a SplinemeshError whose `code` is the library's status
// name (CORRUPT, TRUNCATED, LIMIT_EXCEEDED, UNSUPPORTED_VERSION, ...).
(function (root, factory) {
  if (typeof module === 'object' && module.exports) {
    module.exports = factory();
  } else {
    root.SplinemeshDecoder = factory();
  }
})(typeof self !== 'undefined' ? self : this, function () {
  'use strict';

  class SplinemeshError extends Error {
    constructor(code, message) {
      super(code + ': ' + message);
      this.name = 'SplinemeshError';
      this.code = code;
    }
  }

  const MODES = ['tg', 'bspline'];
  // The library's ComponentType (0..5) as glTF componentType and typed array.
  const COMPONENT_TYPES = [
    [5126, Float32Array],
    [5120, Int8Array],
    [5121, Uint8Array],
    [5122, Int16Array],
    [5123, Uint16Array],
    [5125, Uint32Array],
  ];

  function loadFactory(options) {
    if (options && options.factory) return options.factory;
    if (typeof SplinemeshDecoderModule !== 'undefined') return SplinemeshDecoderModule;  // eslint-disable-line no-undef
    if (typeof require === 'function') return require('./splinemesh_decoder.js');
    throw new Error('splinemesh: load splinemesh_decoder.js first, or pass {factory}');
  }

  async function createDecoder(options) {
    const M = await loadFactory(options)();
    const copy = (Type, ptr, count) => {
      if (count === 0) return new Type(0);
      return new Type(M.HEAPU8.buffer.slice(ptr, ptr + count * Type.BYTES_PER_ELEMENT));
    };

    function decode(bytes, opts) {
      opts = opts || {};
      if (!(bytes instanceof Uint8Array)) bytes = new Uint8Array(bytes);
      const layers = opts.layers | 0;
      let size = bytes.length;
      const prefix = opts.prefixBytes > 0;
      if (prefix) size = Math.min(size, opts.prefixBytes);
      if (layers < 0) throw new SplinemeshError('INVALID_ARGUMENT', 'layers must be 0 or more');
      const input = M._malloc(Math.max(1, size));
      if (input === 0) throw new SplinemeshError('LIMIT_EXCEEDED', 'out of memory for the input');
      let result = 0;
      try {
        M.HEAPU8.set(bytes.subarray(0, size), input);
        result = M._sm_decode(input, size, layers, prefix ? 1 : 0);
        if (result === 0) throw new SplinemeshError('LIMIT_EXCEEDED', 'out of memory');
        const status = M._sm_status(result);
        if (status !== 0) {
          throw new SplinemeshError(M.UTF8ToString(M._sm_status_name(status)), M.UTF8ToString(M._sm_message(result)));
        }
        const mode = M._sm_mode(result);
        const out = {
          mode: mode >= 0 && mode < MODES.length ? MODES[mode] : 'unknown',
          positions: copy(Float32Array, M._sm_positions(result), M._sm_num_positions(result)),
          indices: copy(Uint32Array, M._sm_indices(result), M._sm_num_indices(result)),
          attributes: [],
          layers: [],
          refineLayers: M._sm_refine_layers(result),
        };
        out.vertexCount = out.positions.length / 3;
        out.faceCount = out.indices.length / 3;
        for (let i = 0; i < M._sm_num_attributes(result); ++i) {
          const [componentType, Type] = COMPONENT_TYPES[M._sm_attribute_type(result, i)];
          const kind = M._sm_attribute_kind(result, i);
          out.attributes.push({
            kind,
            kindName: M.UTF8ToString(M._sm_attribute_kind_name(kind)),
            componentType,
            components: M._sm_attribute_components(result, i),
            normalized: M._sm_attribute_normalized(result, i) !== 0,
            bits: M._sm_attribute_bits(result, i),
            array: copy(Type, M._sm_attribute_data(result, i), M._sm_attribute_bytes(result, i) / Type.BYTES_PER_ELEMENT),
          });
        }
        for (let i = 0; i < M._sm_num_layers(result); ++i) out.layers.push(M._sm_layer_end(result, i));
        return out;
      } catch (e) {
        if (e instanceof SplinemeshError) throw e;
        // A trap inside the module (a bug): reported, never a dead page.
        throw new SplinemeshError('INTERNAL', String((e && e.message) || e));
      } finally {
        if (result !== 0) M._sm_free(result);
        M._free(input);
      }
    }

    return {decode, module: M};
  }

  return {createDecoder, SplinemeshError};
});
