// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Internal: typed reads from untrusted nlohmann::json values, JSON pointers,
// and glTF id resolution, reporting the generic schema issues (TYPE_MISMATCH,
// UNDEFINED_PROPERTY, INVALID_INDEX, UNRESOLVED_REFERENCE). Nothing here
// throws: every access checks the type first.
#ifndef SPLINEMESH_VALIDATOR_JSON_UTIL_H_
#define SPLINEMESH_VALIDATOR_JSON_UTIL_H_

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "issue_sink.h"

namespace splinemesh::validator {

using Json = nlohmann::json;

// `base` + "/" + `token`, with '~' and '/' escaped as RFC 6901 says.
std::string PointerAppend(const std::string& base, const std::string& token);
std::string PointerAppend(const std::string& base, uint64_t index);

// A short rendering of a value for messages: numbers and booleans as JSON,
// strings quoted (and cut at 64 bytes), arrays and objects as "[...]" / "{...}"
// (never dumped whole: hostile nesting could be deep).
std::string ValueForMessage(const Json& v);

// The member `key` of object `obj`, or nullptr (also when obj is no object).
const Json* Member(const Json& obj, const char* key);

// True when v is an integer token >= 0 (1.0 is not an integer).
bool AsUint(const Json& v, uint64_t* out);

// Reads an optional non-negative integer member. Absent: true, *present =
// false. Present but not a non-negative integer: reports TYPE_MISMATCH at the
// member and returns false.
bool ReadOptionalUint(const Json& obj, const std::string& obj_pointer, const char* key, IssueSink* sink,
                      bool* present, uint64_t* out);
// As above, but an absent member is reported as UNDEFINED_PROPERTY at the object.
bool ReadRequiredUint(const Json& obj, const std::string& obj_pointer, const char* key, IssueSink* sink,
                      uint64_t* out);
// Reads a required string member (UNDEFINED_PROPERTY / TYPE_MISMATCH).
bool ReadRequiredString(const Json& obj, const std::string& obj_pointer, const char* key, IssueSink* sink,
                        std::string* out);

// Resolves the glTF id `ref` (found at `ref_pointer`) into the top-level array
// `collection` ("accessors", "bufferViews", "buffers") of `root`. On success
// sets *index and returns the referenced object. Otherwise reports
// INVALID_INDEX (not a non-negative integer), UNRESOLVED_REFERENCE (no such
// element) or TYPE_MISMATCH (the element is not an object, at its own pointer)
// and returns nullptr.
const Json* ResolveReference(const Json& root, const char* collection, const Json& ref,
                             const std::string& ref_pointer, IssueSink* sink, uint64_t* index);

// The size of the top-level array `collection`, 0 when absent or no array.
uint64_t CollectionSize(const Json& root, const char* collection);

}  // namespace splinemesh::validator

#endif  // SPLINEMESH_VALIDATOR_JSON_UTIL_H_
