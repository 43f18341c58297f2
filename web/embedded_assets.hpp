// The dashboard page's files (web/assets/), compiled into the binary so that the ground station
// serves them without reading the disk and without the internet: nothing a request names can
// reach the file system.
#pragma once

#include <cstddef>
#include <string_view>

namespace aerie::web {

struct EmbeddedFile {
  std::string_view name;   // base name, e.g. "dashboard.js"
  std::string_view bytes;  // the whole file
};

// Defined in the generated embedded_files.cpp (cmake/embed_files.cmake).
extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;

// The file of that exact base name; null when there is none.
const EmbeddedFile* find_embedded_file(std::string_view name);

// "text/html; charset=utf-8", "text/javascript; charset=utf-8", "text/css; charset=utf-8",
// "image/svg+xml", else "application/octet-stream", by the name's extension.
std::string_view content_type_of(std::string_view name);

}  // namespace aerie::web
