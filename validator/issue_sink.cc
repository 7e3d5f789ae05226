// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "issue_sink.h"

#include <cassert>
#include <utility>

namespace splinemesh::validator {

void IssueSink::Add(IssueCode code, const std::string& pointer, const std::vector<IssueArg>& args) {
  const IssueType& t = GetIssueType(code);
  assert(t.location == LocationKind::kPointer);
  ValidationMessage m;
  m.code = t.code;
  m.message = FormatIssueMessage(code, args);
  m.severity = t.severity;
  m.pointer = pointer;
  Push(std::move(m));
}

void IssueSink::AddAtOffset(IssueCode code, uint64_t offset, const std::vector<IssueArg>& args) {
  const IssueType& t = GetIssueType(code);
  assert(t.location == LocationKind::kOffset);
  ValidationMessage m;
  m.code = t.code;
  m.message = FormatIssueMessage(code, args);
  m.severity = t.severity;
  m.offset = offset;
  Push(std::move(m));
}

void IssueSink::Push(ValidationMessage m) {
  std::string key = m.code + '\n' + (m.pointer ? "p" + *m.pointer : "o" + std::to_string(*m.offset)) + '\n' +
                    m.message;
  if (!seen_.insert(std::move(key)).second) return;
  ++counts_[int(m.severity)];
  if (max_issues_ > 0 && messages_.size() >= size_t(max_issues_)) {
    truncated_ = true;
    return;
  }
  messages_.push_back(std::move(m));
}

}  // namespace splinemesh::validator
