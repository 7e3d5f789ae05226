// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The JavaScript API of the WebAssembly decoder. Works in browsers (load
// splinemesh_decoder.js first, or pass its factory), in workers
// (importScripts) and in Node (require).
//
//   const decoder = await SplinemeshDecoder.createDecoder({warmUp: true});
//   const mesh = decoder.decode(bytes, {layers: 0, prefixBytes: 0, cache: false});
//   // cache: true keeps what a bspline stream's layers share (connectivity,
//   // patches, parameterization) for the next decode of a prefix of it
//   // mesh.positions (Float32Array, xyz), mesh.indices (Uint32Array),
//   // mesh.attributes [{kind, kindName, componentType, components,
//   //                   normalized, bits, array}], mesh.mode, mesh.layers,
//   // mesh.timings {sections, connectivity, ..., total} (ms per stage)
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
      this.detail = message;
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

  // warm-up streams: begin (written by web/make-warmup-streams.js)
  const WARM_UP_STREAMS = [
    'U1BMTQEBAQcBgAmAEoAJAhmACQCAEgHNXTCJzz683yTmMC5ozgQEaeejAwgAAAD/M0eBgAVSAwIQAgAAryiZQkyupNmM9JgpntRY' +
      'uN3Ti+ZqvNlzMv/fJJFonWQM1SCkOK+snFQZ0+DOWY7YSe5ISuS8sRr+QuG04dbrr5VYlyOZX9uz7jtAAAaTBQACRWqwv3e+sb/z' +
      'rsK+deovQPuQV0AILP99f4D/D+oAkQ6W/sC9qSt9HDro1KG/hjKkOBglV2iHuM/136J6Mrs2A2yAAqwCygT/T/9RAC8AAAAAACgA' +
      'AAAoAAAAAAAAAAAAAAAoAAAAKAAAAAAAAAAAAAMPAQEPAQEPAQH/UgAMAAAAAgAEBAQAAP9cAB1CryCvAK8AruCnUKdQp2iQBZAF' +
      'kEeX05fTl2L/ZAAlAAFDcmVhdGVkIGJ5IE9wZW5KUEVHIHZlcnNpb24gMi41LjD/kAAKAAAAAAAAAAH/k8PjEA5NsLOxvmPJw+IM' +
      'D2l8+5XgwfCKFnGRaOvB8AsGJB8YQAHlUF7ODA3qzgwoH/TD5QsPiCwcGAPf47IWEd9yDUoDb/rAigdDABB4ElonwdHh8BQhvEFw' +
      '6hjHJUUVNao1SWPMn8PEwdGAFq4XxtWSdjAfMdCtTvMWgKIwUIFZz4BgKBdn6kAUgKGImOhRXcJAQ6qMSID8AQCwyfxhAKKw5GD4' +
      'IIli/AF8gMBwxQ1prvwBfCF8YEDdK8uNdPwhfCFAfEEAx/ckKQ4Ye6v8JPwDwPhIU96basVQXqzyqGXkGE+hIiYK4C3lytGo/GJ+' +
      'EmA6QGvXyjU+opuZOoNNKghKAPKhkh00QH3rqSMvwPDwHEAlvsUoj7ZlEtCTYZu8uvbD4jPxDgBclDxQ4Cf2YQl++6Q2fN6b+CDV' +
      'zdAMOM0flAvIdb3QjF0Pbc7/Pjv8RKHwoMmjya0lsCc+MFrMQ8tz4rqjf0/I3y4/+US6DIIlL+C1z6rB5AAogL5QwasZX9OuDzSx' +
      'gompwdN6KLRLJFQO0cHyg0DkViunumrRW/wEQdJAlbY7HeFEP4KWnE4NCwVfd3mA',
    'U1BMTQEAAQcAgAmAEoAJAhmACQCAEgHNXTCJzz683yTmMC5ozgQEaeejAwgAAAD/M0eBgATLDQzNzKy/zcysvzMzs77NzCxAClvs' +
      'yC13tIpouA3QPo5TWJqtfd1jslS/99TFejpGXaCX8L+t4m2lwk4+9K2Ot5FstJ5A0yu492wlEwq3oHk/ujvHLol2oZ4kQt3+I65P' +
      'eNIKyDqqBk2r2qAmC6s36S+q5nBlkUOYJBYCVCmPzrDjp9pF1BKHpTnjOTPlERkaQZOFXVYZOB/3yxr8qlqaQ2Vc1OgnCSnhJ9/E' +
      'n5YSj6IL20Qz3/y3NUIO1XsSH4o+jfWys3FwTNZisCZ0EEU4u/3KG7uGGq7frpBgf2m5P2T7QV3WMndPV7db4X8XqQoShl8WFsVi' +
      'SmauxU57GUwVSMcz54EpsBL0wd2CQQ8WQ+rzYcARDyXPgeQ4M2KkIJTWp/6NUqhmgSIaQYmGGW9qxiisd9oD8N1Gkn9hiyym3MU+' +
      'W5FhdF+453pFFbsvVYrAH/dU2YvbcDGbjL41QHyma10olz/22DJEFcR4P9m7EcxoCPaCC0Z9gskrdV7ub7cBvhiI7tNBP25hJLB2' +
      '+vZIqQDRV9Kuow9MZYi5NBAGt8P8SzqJT4PqVeqFLERXzs8ciUACzk6Q1Z9QYJLSOWtwtVnVInI8/ybhF/sOAU1oJUey0UvA4UT9' +
      'iip2WxwsEN8+HwUiJr10cvkknJ+PPHx061ossI3BGNToCHZJsDmH/4GV6YLGZsCIQV0MEdjW6JFdEfpz+q0M/q+EN5XReOqSVJQK' +
      'sbq9BJ49UYMdKSfe8uOmQsQbT//hB/yGX6vi3Pl/iejh4ETHSDa5uL7Q4R2q9ZHl1MTj0Vtz6VDO5OPtSom/cXd2YQx2Hw24zrIZ' +
      'x+8S9wD3l0zs4wkY5yieoFKhACciNANAnRIIzVhmdie0aM+8j5UT4zrn2DgaW01yaZpHeEsFe3ofxY3RVyzSi4Qk/Jc3PL567L2X' +
      '1rpIoxx/GLKrYTQL+FbFv5Zk9z6OvwXfva5XuRHkIhe+GG/1ba3/KECD0A1kOB5bs6Q5yonZArQlcmtkJrxm66VmQ1pg84mQLWsm' +
      'jorG7/EAvqgQkPSBjKFJ50HvHLKE7AgPzyJpTMr4ByEnQ664bViV7VQu3Xk8iRMyeNf2GJD2P/Q6AJh9DJIr1I5i9Yvs+BVriM+g' +
      'QbzXHuXwSoavPVoktmAnka0k0GHnmHC5vC3D8vKBW7P6SIFd5/pMfO7IBIbP4h2BkMnYrM6qiPXm3I2W/GWnppW7FjlhqQLryY6D' +
      'BemFJkInnjeTuYrWTbOYtttxd5Q2pHXcZ14Y4Q/yyC03fCOzRVoaY1a/4f7V0x+3dKSmnJKvMKiJ4b41siLS7hojqY7c0Kxow4hv' +
      '38iS2w6imNR+YT5CbUa0yrAQUSo/eJwQaMcm4FmVFeLF98RRIvCijgXf5S751KSvfo9pc5v6szmSAkaIbKmUETmI9OSjVRE/4BFG' +
      'FjfplU8lL1HM1TE1VdIF4Yq3D8k3c/HFpElwvztL6dXJwK9isJfrVehQBdKbOe2eA+om/DbuO751iDnuTogzH1sl9EUs7aHsJsiX' +
      'F+kJXOnVRUgmby4DHuXqyHe4AklV7z6dD3iWHprywwPJAzvZ0lt5vv9dStrGSbtH7VgdXKQq4rMZKkjJhWI+TTecxo9e2aVzoZIR' +
      'i8xZTHYKOEbV4zAqULiklTG6tSam737Ah/+bzBwE+R3eOnYZ2CgeErg8mQtKObxeMYYAleAaC7R/4YcFV9l33lhsp5z2EJr0YUKJ' +
      'Imi1PBdF/LmhgAcK3PfxYZfY8CRdGC5mDG29gbR9PC9s6//m/eR0aeKKVgv4v+6mUW3bz1gHy4oibuL07K/G9Lsf31c5GfzbXgB6' +
      'RkQ2mSYnDFHB5jaGktly7VmcTnm0UW1ot3pnh1TpI90rxf6tJVJS3ehSTdqZqU7HRAq1i0vic+qAcTAcNubPjYKnTApSz5Mn9qs0' +
      'WzJgCAGSxOpI+Z3KQrus/6UCzBjHp2Svbjl+NRH1aSQPpB/l4ECh/C+FVw7PIOJ/hbho3vgbQ5jRIL4OEuPa7Km7fywYWs8ynJTD' +
      '+AenJE1FOYWRWYvYpScFs/yg2yAMpyGzqFudc7W2Ou3toVoVAytGG7sb07QfLA8tIIq35rUoD0nAdu93+yBOIW6geWxAAInXkcgX' +
      'oYJZo7/+7rPZZ59KMGfzenIIZWbuQF2Q5ZbQQv7yUUkEVX1Do+7nqWWE4M4SolOGgNqSpp3nhR1texSz4cQlKVXhAUIluLhWzWOw' +
      'gui2tTLvN1w/1c9JDWzxhBCdme+oVde2lr1Jx+xLxzo5GM1LVs14I+Fbn8DygKmyY38r1jxGwD3k1YN/CK7Z/KUpnUTw',
  ];
  // warm-up streams: end

  function fromBase64(text) {
    if (typeof atob === 'function') return Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
    return new Uint8Array(Buffer.from(text, 'base64'));
  }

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
        result = M._sm_decode(input, size, layers, prefix ? 1 : 0, opts.cache ? 1 : 0);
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
        // Milliseconds per stage of the decode (DecodeTimings in splinemesh.h).
        out.timings = {};
        for (let i = 0; i < M._sm_num_stages(); ++i) out.timings[M.UTF8ToString(M._sm_stage_name(i))] = M._sm_timing(result, i);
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

    const decoder = {decode, module: M, warmUpMs: 0};
    // options.warmUp: decode the built-in streams this many times (true: 3),
    // so that the first real stream runs optimized code (about 6x faster
    // than a cold module's first decode; see make-warmup-streams.js).
    const rounds = options && options.warmUp ? (options.warmUp === true ? 3 : options.warmUp | 0) : 0;
    if (rounds > 0) {
      const t0 = Date.now();
      const streams = WARM_UP_STREAMS.map(fromBase64);
      try {
        for (let i = 0; i < rounds; ++i) for (const s of streams) decode(s);
      } catch (e) {
        // Best effort: streams of an older bitstream still warm what they reach.
        decoder.warmUpError = e;
      }
      decoder.warmUpMs = Date.now() - t0;
    }
    return decoder;
  }

  return {createDecoder, SplinemeshError};
});
