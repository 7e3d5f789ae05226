// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The issue catalog. Generic entries keep the Khronos glTF-Validator's codes
// and wording (lib/src/errors.dart); EXT_BSPLINE_ entries are this extension's
// rules, in the order of the spec's "JSON validity" list.
#include "issues.h"

#include <cassert>
#include <cstring>

namespace splinemesh::validator {

namespace {

constexpr Severity E = Severity::kError;
constexpr Severity W = Severity::kWarning;
constexpr Severity I = Severity::kInformation;
constexpr LocationKind P = LocationKind::kPointer;
constexpr LocationKind O = LocationKind::kOffset;

std::vector<IssueType> BuildCatalog() {
  using C = IssueCode;
  std::vector<IssueType> c = {
      // GLB container.
      {C::kGlbUnexpectedEndOfHeader, "GLB_UNEXPECTED_END_OF_HEADER", E, O,
       "Unexpected end of header.", "A GLB file starts with a 12-byte header."},
      {C::kGlbInvalidMagic, "GLB_INVALID_MAGIC", E, O, "Invalid GLB magic value ({magic}).",
       "A GLB file starts with the magic 'glTF'."},
      {C::kGlbInvalidVersion, "GLB_INVALID_VERSION", E, O, "Invalid GLB version value {version}.",
       "The GLB container version is 2."},
      {C::kGlbLengthTooSmall, "GLB_LENGTH_TOO_SMALL", E, O, "Declared GLB length ({length}) is too small.",
       "The declared length covers more than the header."},
      {C::kGlbLengthMismatch, "GLB_LENGTH_MISMATCH", E, O,
       "Declared length ({declared}) does not match GLB length ({actual}).",
       "The declared length is the file size."},
      {C::kGlbUnexpectedEndOfChunkHeader, "GLB_UNEXPECTED_END_OF_CHUNK_HEADER", E, O,
       "Unexpected end of chunk header.", "Every chunk has a complete 8-byte header; the JSON chunk is present."},
      {C::kGlbUnexpectedEndOfChunkData, "GLB_UNEXPECTED_END_OF_CHUNK_DATA", E, O,
       "Unexpected end of chunk data.", "Every chunk's data is complete."},
      {C::kGlbChunkLengthUnaligned, "GLB_CHUNK_LENGTH_UNALIGNED", E, O,
       "Length of {chunk} chunk is not aligned to 4-byte boundaries.", "Chunk lengths are multiples of 4."},
      {C::kGlbChunkTooBig, "GLB_CHUNK_TOO_BIG", E, O,
       "Chunk ({chunk}) length ({length}) does not fit total GLB length.",
       "Chunks end within the declared GLB length."},
      {C::kGlbUnexpectedFirstChunk, "GLB_UNEXPECTED_FIRST_CHUNK", E, O,
       "First chunk must be of JSON type. Found {chunk} instead.", "The first chunk is the JSON chunk."},
      {C::kGlbEmptyChunk, "GLB_EMPTY_CHUNK", E, O, "Chunk ({chunk}) cannot have zero length.",
       "The JSON chunk is not empty."},
      {C::kGlbDuplicateChunk, "GLB_DUPLICATE_CHUNK", E, O, "Chunk of type {chunk} has already been used.",
       "There is at most one JSON and one BIN chunk."},
      {C::kGlbUnexpectedBinChunk, "GLB_UNEXPECTED_BIN_CHUNK", E, O, "BIN chunk must be the second chunk.",
       "The BIN chunk, if any, follows the JSON chunk."},
      {C::kGlbUnknownChunkType, "GLB_UNKNOWN_CHUNK_TYPE", W, O, "Unknown GLB chunk type: {chunk}.",
       "Chunks of unknown type are skipped."},
      {C::kGlbEmptyBinChunk, "GLB_EMPTY_BIN_CHUNK", I, O, "Empty BIN chunk should be omitted.",
       "An empty BIN chunk is better left out."},
      // JSON.
      {C::kInvalidJson, "INVALID_JSON", E, O, "Invalid JSON data. Parser output: {error}",
       "The JSON is well-formed UTF-8 JSON."},
      {C::kTypeMismatch, "TYPE_MISMATCH", E, P, "Type mismatch. Property value {value} is not a '{type}'.",
       "Properties the extension rules read have their schema type."},
      {C::kUndefinedProperty, "UNDEFINED_PROPERTY", E, P, "Property '{property}' must be defined.",
       "Required properties of the objects the extension rules read are present."},
      {C::kInvalidIndex, "INVALID_INDEX", E, P, "Index must be a non-negative integer.",
       "References to other objects are glTF ids."},
      {C::kUnresolvedReference, "UNRESOLVED_REFERENCE", E, P, "Unresolved reference: {index}.",
       "References point to existing objects."},
      // Buffers.
      {C::kInvalidUri, "INVALID_URI", E, P, "Invalid URI '{uri}'. Parser output: {error}",
       "A data URI holds valid base64 data."},
      {C::kIoError, "IO_ERROR", E, P, "{error}",
       "The external files of the buffers the extension needs can be read."},
      {C::kBufferMissingGlbData, "BUFFER_MISSING_GLB_DATA", E, P,
       "Buffer refers to an unresolved GLB binary chunk.",
       "A buffer without uri is the first buffer of a GLB file with a BIN chunk."},
      {C::kBufferByteLengthMismatch, "BUFFER_BYTE_LENGTH_MISMATCH", E, P,
       "Actual data byte length ({actual}) is less than the declared buffer byte length ({declared}).",
       "A buffer's data is at least byteLength bytes."},
      {C::kBufferGlbChunkTooBig, "BUFFER_GLB_CHUNK_TOO_BIG", W, P,
       "GLB-stored BIN chunk contains {extra} extra padding byte(s).",
       "The BIN chunk is the buffer plus at most 3 padding bytes."},
      {C::kBufferViewTooLong, "BUFFER_VIEW_TOO_LONG", E, P,
       "BufferView does not fit buffer ({buffer}) byteLength ({length}).",
       "A buffer view lies within its buffer."},
      {C::kAccessorTooLong, "ACCESSOR_TOO_LONG", E, P,
       "Accessor (offset: {offset}, length: {length}) does not fit referenced bufferView [{bufferView}] length "
       "{view_length}.",
       "An uncompressed fallback accessor lies within its buffer view."},
      {C::kInternalError, "INTERNAL_ERROR", E, P, "Validation stopped early: {error}",
       "The validator itself failed (out of memory, or a bug); the report is incomplete."},
      {C::kCoreRulesNotChecked, "CORE_RULES_NOT_CHECKED", W, P,
       "The core glTF 2.0 rules were not checked, only the extension's: {reason}.",
       "`splinemesh validate` runs the Khronos glTF-Validator for the core rules; it could not (node or npm "
       "gltf-validator missing), so the report covers the extension's rules only."},
      // Declarations.
      {C::kExtUndeclaredExtension, "EXT_BSPLINE_UNDECLARED_EXTENSION", E, P,
       "Extension 'EXT_bspline_mesh_compression' is used but not declared in extensionsUsed.",
       "A file whose primitives use the extension lists it in extensionsUsed."},
      {C::kExtNotRequired, "EXT_BSPLINE_NOT_REQUIRED", E, P,
       "Accessor {accessor} of a compressed primitive has no bufferView (no uncompressed fallback), so "
       "'EXT_bspline_mesh_compression' must be in extensionsRequired.",
       "If an accessor of a compressed primitive has no bufferView, the extension is in extensionsRequired."},
      {C::kExtUnusedExtension, "EXT_BSPLINE_UNUSED_EXTENSION", I, P,
       "Extension 'EXT_bspline_mesh_compression' is declared but no primitive uses it.",
       "A declared extension is used by some primitive."},
      // The extension object.
      {C::kExtInvalidExtensionObject, "EXT_BSPLINE_INVALID_EXTENSION_OBJECT", E, P,
       "The extension must be a JSON object; found {value}.", "The extension is a JSON object."},
      {C::kExtMissingBufferView, "EXT_BSPLINE_MISSING_BUFFER_VIEW", E, P, "Property 'bufferView' must be defined.",
       "The extension has a bufferView."},
      {C::kExtInvalidBufferView, "EXT_BSPLINE_INVALID_BUFFER_VIEW", E, P,
       "bufferView {value} is not the index of one of the {count} buffer views.",
       "The extension's bufferView is the index of an existing buffer view."},
      {C::kExtBufferViewByteStride, "EXT_BSPLINE_BUFFER_VIEW_BYTE_STRIDE", E, P,
       "Buffer view {bufferView} holds a splinemesh stream and must not define byteStride.",
       "The buffer view of the stream has no byteStride."},
      {C::kExtBufferViewTarget, "EXT_BSPLINE_BUFFER_VIEW_TARGET", W, P,
       "Buffer view {bufferView} holds a splinemesh stream and should not define target.",
       "The buffer view of the stream has no target: it is not vertex or index data."},
      {C::kExtMissingAttributes, "EXT_BSPLINE_MISSING_ATTRIBUTES", E, P, "Property 'attributes' must be defined.",
       "The extension has attributes."},
      {C::kExtInvalidAttributes, "EXT_BSPLINE_INVALID_ATTRIBUTES", E, P,
       "attributes must be an object from attribute semantics to stream attribute ids; found {value}.",
       "The extension's attributes is a JSON object."},
      {C::kExtMissingPosition, "EXT_BSPLINE_MISSING_POSITION", E, P,
       "attributes must contain POSITION (stream attribute id 0).", "The extension's attributes contain POSITION."},
      {C::kExtInvalidAttributeId, "EXT_BSPLINE_INVALID_ATTRIBUTE_ID", E, P,
       "Attribute '{semantic}' has stream attribute id {value}; expected {expected}.",
       "POSITION has stream attribute id 0; ids are non-negative integers."},
      {C::kExtAttributeNotInStream, "EXT_BSPLINE_ATTRIBUTE_NOT_IN_STREAM", E, P,
       "Attribute '{semantic}' has stream attribute id {value}, but the stream carries {count} attributes besides "
       "POSITION.",
       "The extension's attributes name only attributes the stream carries: ids 1 to the number of entries of its "
       "attributes section (none before version 1.3)."},
      {C::kExtDuplicateAttributeId, "EXT_BSPLINE_DUPLICATE_ATTRIBUTE_ID", E, P,
       "Attribute '{semantic}' has stream attribute id {value}, which '{other}' has already.",
       "No two semantics name the same stream attribute."},
      {C::kExtInvalidTargets, "EXT_BSPLINE_INVALID_TARGETS", E, P,
       "targets must be an array of {count} objects (one per morph target of the primitive) from semantics to "
       "stream attribute ids; found {value}.",
       "The extension's targets, if present, has one object per morph target, naming only semantics the target "
       "has."},
      {C::kExtAttributeUnreferenced, "EXT_BSPLINE_ATTRIBUTE_UNREFERENCED", W, P,
       "Stream attribute {value} ({kind}) is not named by the extension's attributes; loaders ignore it.",
       "Every attribute the stream carries is named by a semantic."},
      {C::kExtInvalidMode, "EXT_BSPLINE_INVALID_MODE", E, P, "mode must be a string; found {value}.",
       "The extension's mode, if present, is a string."},
      {C::kExtUnknownMode, "EXT_BSPLINE_UNKNOWN_MODE", I, P,
       "Geometry mode '{mode}' is unknown to this validator; the stream header (mode '{stream_mode}') is "
       "authoritative.",
       "The extension's mode is informative; modes other than 'tg' and 'bspline' may come with later versions."},
      {C::kExtModeMismatch, "EXT_BSPLINE_MODE_MISMATCH", W, P,
       "mode '{mode}' differs from the stream's geometry mode '{stream_mode}'; the stream is authoritative.",
       "The extension's mode, if present, names the stream's geometry mode."},
      {C::kExtInvalidLayers, "EXT_BSPLINE_INVALID_LAYERS", E, P,
       "layers must be increasing byte counts ending at the bufferView's byteLength ({length}); found {value}.",
       "layers lists, for each quality layer, where it ends in the bufferView."},
      {C::kExtLayersMissing, "EXT_BSPLINE_LAYERS_MISSING", W, P,
       "The stream has {count} quality layers but the extension does not list their byte ranges.",
       "A bspline stream should list its layers so that loaders can fetch a prefix."},
      {C::kExtLayerPrefixInvalid, "EXT_BSPLINE_LAYER_PREFIX_INVALID", E, P,
       "The first {bytes} bytes (layer {layer}) do not decode as {layer} layers: {detail}.",
       "Every prefix the layers list names decodes with that many quality layers."},
      // The primitive.
      {C::kExtPrimitiveNotTriangles, "EXT_BSPLINE_PRIMITIVE_NOT_TRIANGLES", E, P,
       "A compressed primitive must have mode 4 (TRIANGLES) or 0 (POINTS); found {value}.",
       "A compressed primitive's mode is TRIANGLES (4, the default) or POINTS (0)."},
      {C::kExtMissingIndices, "EXT_BSPLINE_MISSING_INDICES", E, P,
       "A compressed primitive must define indices.", "A compressed triangle primitive has indices."},
      {C::kExtPointsWithIndices, "EXT_BSPLINE_POINTS_WITH_INDICES", E, P,
       "A compressed points primitive must not define indices.",
       "A compressed points primitive (mode 0) has no indices: its points are the stream's vertices."},
      {C::kExtPointsWithFaces, "EXT_BSPLINE_POINTS_WITH_FACES", E, P,
       "The stream of a points primitive must have no faces; it has {faces}.",
       "The stream of a compressed points primitive has no faces."},
      {C::kExtMissingPositionAccessor, "EXT_BSPLINE_MISSING_POSITION_ACCESSOR", E, P,
       "A compressed primitive must have a POSITION attribute.",
       "A compressed primitive has a POSITION accessor in its attributes."},
      // The stream.
      {C::kExtStreamDecodeFailed, "EXT_BSPLINE_STREAM_DECODE_FAILED", E, P,
       "The splinemesh stream in buffer view {bufferView} does not decode: {status}: {detail} ({where}).",
       "The buffer view holds one whole splinemesh stream that this decoder reads."},
      {C::kExtDecodedIndexOutOfRange, "EXT_BSPLINE_DECODED_INDEX_OUT_OF_RANGE", E, P,
       "Decoded index {index} of the stream is {value}, not less than the decoded vertex count ({vertices}).",
       "Every decoded index is less than the decoded vertex count."},
      // Accessors.
      {C::kExtPositionAccessorInvalidFormat, "EXT_BSPLINE_POSITION_ACCESSOR_INVALID_FORMAT", E, P,
       "Invalid POSITION accessor format '{format}'. Must be 'VEC3/FLOAT'.",
       "The POSITION accessor is VEC3 FLOAT."},
      {C::kExtPositionCountMismatch, "EXT_BSPLINE_POSITION_COUNT_MISMATCH", E, P,
       "POSITION accessor count ({count}) does not match the decoded vertex count ({expected}).",
       "The POSITION accessor count is the decoded vertex count."},
      {C::kExtPositionBoundsMissing, "EXT_BSPLINE_POSITION_BOUNDS_MISSING", E, P,
       "accessor.{property} must be defined as an array of 3 numbers for the POSITION accessor of a compressed "
       "primitive.",
       "The POSITION accessor has min and max, 3 numbers each."},
      {C::kExtPositionMinMismatch, "EXT_BSPLINE_POSITION_MIN_MISMATCH", E, P,
       "Declared minimum value for this component ({declared}) does not match the decoded minimum ({decoded}).",
       "The POSITION accessor's min is the decoded positions' minimum (to 1e-6 of the extent)."},
      {C::kExtPositionMaxMismatch, "EXT_BSPLINE_POSITION_MAX_MISMATCH", E, P,
       "Declared maximum value for this component ({declared}) does not match the decoded maximum ({decoded}).",
       "The POSITION accessor's max is the decoded positions' maximum (to 1e-6 of the extent)."},
      {C::kExtPositionBoundsInexact, "EXT_BSPLINE_POSITION_BOUNDS_INEXACT", W, P,
       "Declared {property} value for this component ({declared}) is within tolerance of, but does not parse "
       "back to, the decoded binary32 value ({decoded}); write at least 9 significant digits.",
       "The POSITION accessor's min and max parse back to exactly the decoded binary32 values."},
      {C::kExtIndicesAccessorInvalidFormat, "EXT_BSPLINE_INDICES_ACCESSOR_INVALID_FORMAT", E, P,
       "Invalid indices accessor format '{format}'. Must be one of 'SCALAR/UNSIGNED_BYTE', "
       "'SCALAR/UNSIGNED_SHORT', 'SCALAR/UNSIGNED_INT'.",
       "The indices accessor is SCALAR with an unsigned integer component type."},
      {C::kExtIndicesCountMismatch, "EXT_BSPLINE_INDICES_COUNT_MISMATCH", E, P,
       "Indices accessor count ({count}) does not match 3 times the decoded face count ({expected}).",
       "The indices accessor count is 3 times the decoded face count."},
      {C::kExtIndicesComponentTypeTooSmall, "EXT_BSPLINE_INDICES_COMPONENT_TYPE_TOO_SMALL", E, P,
       "Indices component type {type} cannot hold the decoded index {max_index}: indices must be less than "
       "{restart}, its primitive restart value.",
       "Every decoded index is less than the maximum value (the primitive restart value) of the indices "
       "component type."},
      {C::kExtAttributeCountMismatch, "EXT_BSPLINE_ATTRIBUTE_COUNT_MISMATCH", E, P,
       "Accessor count ({count}) does not match the decoded vertex count ({expected}).",
       "Every other attribute and morph target accessor of a compressed primitive has the decoded vertex count."},
      {C::kExtAttributeAccessorMismatch, "EXT_BSPLINE_ATTRIBUTE_ACCESSOR_MISMATCH", E, P,
       "The {semantic} accessor ({format}) does not describe stream attribute {value} ({stream_format}).",
       "The accessor of a stream attribute has the stream's type (component count), component type and normalized "
       "flag."},
      {C::kExtAttributeBoundsMismatch, "EXT_BSPLINE_ATTRIBUTE_BOUNDS_MISMATCH", E, P,
       "Declared {property} value for component {component} of {semantic} ({declared}) does not match the decoded "
       "{property} ({decoded}).",
       "The min and max of a stream attribute's accessor, where declared, are the decoded values' (to 1e-6 of the "
       "extent)."},
      {C::kExtRequiredAccessorHasData, "EXT_BSPLINE_REQUIRED_ACCESSOR_HAS_DATA", E, P,
       "The {role} accessor of a compressed primitive must not define {property} when "
       "'EXT_bspline_mesh_compression' is required.",
       "When the extension is required, the POSITION, indices and stream attribute accessors define neither "
       "bufferView nor sparse, and omit byteOffset."},
      {C::kExtFallbackMismatch, "EXT_BSPLINE_FALLBACK_MISMATCH", E, P,
       "The uncompressed fallback of the {role} accessor differs from the decoded stream at element {element}: "
       "{fallback} instead of {decoded}.",
       "An uncompressed fallback equals the decoded data: positions bit for bit, indices value for value."},
  };
  return c;
}

}  // namespace

const char* SeverityName(Severity severity) {
  switch (severity) {
    case Severity::kError: return "Error";
    case Severity::kWarning: return "Warning";
    case Severity::kInformation: return "Information";
    case Severity::kHint: return "Hint";
  }
  return "Unknown";
}

const std::vector<IssueType>& IssueCatalog() {
  static const std::vector<IssueType> catalog = BuildCatalog();
  return catalog;
}

const IssueType& GetIssueType(IssueCode code) {
  const auto& catalog = IssueCatalog();
  assert(int(code) >= 0 && size_t(code) < catalog.size() && catalog[size_t(code)].id == code);
  return catalog[size_t(code)];
}

const IssueType* FindIssueType(const std::string& code) {
  for (const IssueType& t : IssueCatalog()) {
    if (code == t.code) return &t;
  }
  return nullptr;
}

std::string FormatIssueMessage(IssueCode code, const std::vector<IssueArg>& args) {
  const char* t = GetIssueType(code).message;
  std::string out;
  while (*t != '\0') {
    const char* close = *t == '{' ? std::strchr(t, '}') : nullptr;
    if (close != nullptr) {
      const std::string name(t + 1, close);
      const IssueArg* arg = nullptr;
      for (const IssueArg& a : args) {
        if (name == a.name) arg = &a;
      }
      if (arg != nullptr) {
        out += arg->value;
        t = close + 1;
        continue;
      }
    }
    out += *t++;
  }
  return out;
}

std::string IssueCatalogMarkdown() {
  auto cell = [](const std::string& s) {
    std::string r;
    for (char ch : s) {
      if (ch == '|') r += "\\|";
      else r += ch;
    }
    return r;
  };
  std::string md =
      "| Code | Severity | Location | Message | Rule |\n"
      "|---|---|---|---|---|\n";
  for (const IssueType& t : IssueCatalog()) {
    md += "| `" + std::string(t.code) + "` | " + SeverityName(t.severity) + " | " +
          (t.location == LocationKind::kPointer ? "JSON pointer" : "byte offset") + " | " + cell(t.message) +
          " | " + cell(t.description) + " |\n";
  }
  return md;
}

}  // namespace splinemesh::validator
