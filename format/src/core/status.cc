// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "splinemesh/status.h"

namespace splinemesh {

const char* StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "OK";
    case StatusCode::kInvalidArgument: return "INVALID_ARGUMENT";
    case StatusCode::kTruncated: return "TRUNCATED";
    case StatusCode::kCorrupt: return "CORRUPT";
    case StatusCode::kLimitExceeded: return "LIMIT_EXCEEDED";
    case StatusCode::kUnsupportedVersion: return "UNSUPPORTED_VERSION";
    case StatusCode::kUnsupported: return "UNSUPPORTED";
    case StatusCode::kTrailingData: return "TRAILING_DATA";
    case StatusCode::kIoError: return "IO_ERROR";
    case StatusCode::kInternal: return "INTERNAL";
  }
  return "UNKNOWN";
}

std::string Status::ToString() const {
  if (ok()) return "OK";
  return std::string(StatusCodeName(code_)) + ": " + message_;
}

}  // namespace splinemesh
