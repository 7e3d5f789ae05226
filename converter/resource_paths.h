// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Where a glTF file's external resources (buffer and image URIs) may be read
// from: only inside a resource root, by default the input file's folder and
// below. A URI with a scheme (file:, http:, ...), an absolute path, a `..`
// that leaves the root, and a symbolic link that points outside it are
// refused, so that converting an uploaded asset never reads (and embeds)
// a file the uploader named. Shared by the converter and the validator.
#ifndef SPLINEMESH_CONVERTER_RESOURCE_PATHS_H_
#define SPLINEMESH_CONVERTER_RESOURCE_PATHS_H_

#include <string>

#include "splinemesh/status.h"

namespace splinemesh {

// True if `uri` starts with a scheme ("data:", "file:", "C:" ...; RFC 3986).
bool UriHasScheme(const std::string& uri);

// Decodes the %XX escapes of a URI path. False on a malformed escape.
bool PercentDecodeUri(const std::string& in, std::string* out);

// The file a relative URI (not a data: URI) names, `base_dir` / the decoded
// URI, if it lies inside `root` (empty: `base_dir`) once every symbolic link
// is followed; otherwise kInvalidArgument with a sentence that names the URI
// and the reason.
Status ResolveResourceUri(const std::string& uri, const std::string& base_dir, const std::string& root,
                          std::string* path);

// Whether the file `path` lies inside `root` once every symbolic link is
// followed (for checks at the point a file is opened).
bool InsideResourceRoot(const std::string& path, const std::string& root);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_RESOURCE_PATHS_H_
