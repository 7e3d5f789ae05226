// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Internal: collects issues while a file is validated. Every issue goes through
// here, so the catalog's location kind is enforced in one place, identical
// issues (one accessor shared by several primitives) are reported once, and
// max_issues truncates the list without losing the counts.
#ifndef SPLINEMESH_VALIDATOR_ISSUE_SINK_H_
#define SPLINEMESH_VALIDATOR_ISSUE_SINK_H_

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "issues.h"

namespace splinemesh::validator {

class IssueSink {
 public:
  // max_issues <= 0: keep every message.
  explicit IssueSink(int max_issues = 0) : max_issues_(max_issues) {}

  // For codes whose location is a JSON pointer.
  void Add(IssueCode code, const std::string& pointer, const std::vector<IssueArg>& args = {});
  // For codes whose location is a byte offset into the file.
  void AddAtOffset(IssueCode code, uint64_t offset, const std::vector<IssueArg>& args = {});

  // Counts cover every distinct issue found, including those left out of
  // messages() by max_issues; truncated() says whether any were.
  int count(Severity s) const { return counts_[int(s)]; }
  bool truncated() const { return truncated_; }
  const std::vector<ValidationMessage>& messages() const { return messages_; }
  std::vector<ValidationMessage> TakeMessages() { return std::move(messages_); }

 private:
  void Push(ValidationMessage m);

  int max_issues_;
  int counts_[4] = {0, 0, 0, 0};
  bool truncated_ = false;
  std::vector<ValidationMessage> messages_;
  std::set<std::string> seen_;
};

}  // namespace splinemesh::validator

#endif  // SPLINEMESH_VALIDATOR_ISSUE_SINK_H_
