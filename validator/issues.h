// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The validator's issue catalog: every problem the validator can report has one
// entry here, with a stable SCREAMING_SNAKE code, a severity, a message
// template and exactly one kind of location (a JSON pointer into the glTF JSON
// or a byte offset into the file), as in the Khronos glTF-Validator
// (lib/src/errors.dart). Codes of the extension's own rules start with
// EXT_BSPLINE_; the few generic ones (GLB container, JSON syntax and structure,
// buffers) reuse the Khronos names so that reports from both tools read alike.
//
// Codes are part of the public contract: never rename or reuse one; add new
// ones at the end of their group. The spec's issue list is generated from this
// catalog by IssueCatalogMarkdown().
#ifndef SPLINEMESH_VALIDATOR_ISSUES_H_
#define SPLINEMESH_VALIDATOR_ISSUES_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace splinemesh::validator {

// Same numbering as the Khronos report's "severity" field.
enum class Severity : int { kError = 0, kWarning = 1, kInformation = 2, kHint = 3 };
// "Error", "Warning", "Information", "Hint".
const char* SeverityName(Severity severity);

// Where an issue of a given type points.
enum class LocationKind { kPointer, kOffset };

enum class IssueCode : int {
  // GLB container (byte offsets into the file).
  kGlbUnexpectedEndOfHeader,
  kGlbInvalidMagic,
  kGlbInvalidVersion,
  kGlbLengthTooSmall,
  kGlbLengthMismatch,
  kGlbUnexpectedEndOfChunkHeader,
  kGlbUnexpectedEndOfChunkData,
  kGlbChunkLengthUnaligned,
  kGlbChunkTooBig,
  kGlbUnexpectedFirstChunk,
  kGlbEmptyChunk,
  kGlbDuplicateChunk,
  kGlbUnexpectedBinChunk,
  kGlbUnknownChunkType,
  kGlbEmptyBinChunk,
  // JSON syntax and the structure the extension rules touch.
  kInvalidJson,
  kTypeMismatch,
  kUndefinedProperty,
  kInvalidIndex,
  kUnresolvedReference,
  // Buffers and buffer views the extension needs.
  kInvalidUri,
  kIoError,
  kBufferMissingGlbData,
  kBufferByteLengthMismatch,
  kBufferGlbChunkTooBig,
  kBufferViewTooLong,
  kAccessorTooLong,
  // The validator itself.
  kInternalError,
  kCoreRulesNotChecked,
  // EXT_bspline_mesh_compression: declarations.
  kExtUndeclaredExtension,
  kExtNotRequired,
  kExtUnusedExtension,
  // The extension object.
  kExtInvalidExtensionObject,
  kExtMissingBufferView,
  kExtInvalidBufferView,
  kExtBufferViewByteStride,
  kExtBufferViewTarget,
  kExtMissingAttributes,
  kExtInvalidAttributes,
  kExtMissingPosition,
  kExtInvalidAttributeId,
  kExtAttributeNotInStream,
  kExtDuplicateAttributeId,
  kExtInvalidTargets,
  kExtAttributeUnreferenced,
  kExtInvalidMode,
  kExtUnknownMode,
  kExtModeMismatch,
  kExtInvalidLayers,
  kExtLayersMissing,
  kExtLayerPrefixInvalid,
  // The primitive.
  kExtPrimitiveNotTriangles,
  kExtMissingIndices,
  kExtPointsWithIndices,
  kExtPointsWithFaces,
  kExtMissingPositionAccessor,
  // The stream.
  kExtStreamDecodeFailed,
  kExtDecodedIndexOutOfRange,
  // Accessors against the decoded stream.
  kExtPositionAccessorInvalidFormat,
  kExtPositionCountMismatch,
  kExtPositionBoundsMissing,
  kExtPositionMinMismatch,
  kExtPositionMaxMismatch,
  kExtPositionBoundsInexact,
  kExtIndicesAccessorInvalidFormat,
  kExtIndicesCountMismatch,
  kExtIndicesComponentTypeTooSmall,
  kExtAttributeCountMismatch,
  kExtAttributeAccessorMismatch,
  kExtAttributeBoundsMismatch,
  kExtRequiredAccessorHasData,
  kExtFallbackMismatch,

  kNumIssueCodes  // not an issue
};

struct IssueType {
  IssueCode id;
  const char* code;  // stable SCREAMING_SNAKE name, e.g. "EXT_BSPLINE_MISSING_INDICES"
  Severity severity;
  LocationKind location;
  // Message with named placeholders, e.g. "Accessor count ({count}) does not
  // match ... ({expected})."; FormatIssueMessage fills them in.
  const char* message;
  const char* description;  // one sentence for the docs: what the rule is
};

// The entry for `code`. `code` must be a real code (not kNumIssueCodes).
const IssueType& GetIssueType(IssueCode code);

// All entries, in IssueCode order (the order of the docs table).
const std::vector<IssueType>& IssueCatalog();

// The entry whose code string is `code`, or nullptr.
const IssueType* FindIssueType(const std::string& code);

// A named value for a message placeholder.
struct IssueArg {
  const char* name;
  std::string value;
};

// Replaces each "{name}" in the template of `code` with the value of the
// argument of that name. A placeholder without an argument is left as is
// (a bug in the caller; the tests check that no message keeps a brace).
std::string FormatIssueMessage(IssueCode code, const std::vector<IssueArg>& args);

// One reported issue, as in the Khronos report's "messages" array. Exactly one
// of `pointer` and `offset` is set, as the catalog entry's location says.
struct ValidationMessage {
  std::string code;
  std::string message;
  Severity severity = Severity::kError;
  std::optional<std::string> pointer;  // RFC 6901 JSON pointer; "" is the root
  std::optional<uint64_t> offset;      // byte offset into the file
};

// The catalog as a GitHub markdown table (Code | Severity | Location | Message
// | Rule), one row per code in catalog order, for the spec's issue list.
std::string IssueCatalogMarkdown();

}  // namespace splinemesh::validator

#endif  // SPLINEMESH_VALIDATOR_ISSUES_H_
