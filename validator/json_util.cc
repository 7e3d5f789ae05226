// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "json_util.h"

namespace splinemesh::validator {

std::string PointerAppend(const std::string& base, const std::string& token) {
  std::string p = base + '/';
  for (char c : token) {
    if (c == '~') p += "~0";
    else if (c == '/') p += "~1";
    else p += c;
  }
  return p;
}

std::string PointerAppend(const std::string& base, uint64_t index) { return base + '/' + std::to_string(index); }

std::string ValueForMessage(const Json& v) {
  switch (v.type()) {
    case Json::value_t::object: return "{...}";
    case Json::value_t::array: return "[...]";
    case Json::value_t::string: {
      const std::string& s = v.get_ref<const std::string&>();
      if (s.size() <= 64) return "'" + s + "'";
      size_t cut = 64;
      while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // keep UTF-8 whole
      return "'" + s.substr(0, cut) + "...'";
    }
    case Json::value_t::discarded: return "(discarded)";
    default: return v.dump();  // a scalar: null, boolean or number
  }
}

const Json* Member(const Json& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

bool AsUint(const Json& v, uint64_t* out) {
  if (v.is_number_unsigned()) {
    *out = v.get<uint64_t>();
    return true;
  }
  if (v.is_number_integer()) {  // a signed integer token: negative, or parsed as signed
    const int64_t i = v.get<int64_t>();
    if (i < 0) return false;
    *out = uint64_t(i);
    return true;
  }
  return false;
}

bool ReadOptionalUint(const Json& obj, const std::string& obj_pointer, const char* key, IssueSink* sink,
                      bool* present, uint64_t* out) {
  const Json* v = Member(obj, key);
  *present = v != nullptr;
  if (v == nullptr) return true;
  if (AsUint(*v, out)) return true;
  sink->Add(IssueCode::kTypeMismatch, PointerAppend(obj_pointer, key),
            {{"value", ValueForMessage(*v)}, {"type", "non-negative integer"}});
  return false;
}

bool ReadRequiredUint(const Json& obj, const std::string& obj_pointer, const char* key, IssueSink* sink,
                      uint64_t* out) {
  bool present = false;
  if (!ReadOptionalUint(obj, obj_pointer, key, sink, &present, out)) return false;
  if (!present) sink->Add(IssueCode::kUndefinedProperty, obj_pointer, {{"property", key}});
  return present;
}

bool ReadRequiredString(const Json& obj, const std::string& obj_pointer, const char* key, IssueSink* sink,
                        std::string* out) {
  const Json* v = Member(obj, key);
  if (v == nullptr) {
    sink->Add(IssueCode::kUndefinedProperty, obj_pointer, {{"property", key}});
    return false;
  }
  if (!v->is_string()) {
    sink->Add(IssueCode::kTypeMismatch, PointerAppend(obj_pointer, key),
              {{"value", ValueForMessage(*v)}, {"type", "string"}});
    return false;
  }
  *out = v->get<std::string>();
  return true;
}

uint64_t CollectionSize(const Json& root, const char* collection) {
  const Json* c = Member(root, collection);
  return c != nullptr && c->is_array() ? c->size() : 0;
}

const Json* ResolveReference(const Json& root, const char* collection, const Json& ref,
                             const std::string& ref_pointer, IssueSink* sink, uint64_t* index) {
  if (!AsUint(ref, index)) {
    sink->Add(IssueCode::kInvalidIndex, ref_pointer);
    return nullptr;
  }
  if (*index >= CollectionSize(root, collection)) {
    sink->Add(IssueCode::kUnresolvedReference, ref_pointer, {{"index", std::to_string(*index)}});
    return nullptr;
  }
  const Json& target = (*Member(root, collection))[size_t(*index)];
  if (!target.is_object()) {
    sink->Add(IssueCode::kTypeMismatch, PointerAppend(PointerAppend("", collection), *index),
              {{"value", ValueForMessage(target)}, {"type", "object"}});
    return nullptr;
  }
  return &target;
}

}  // namespace splinemesh::validator
