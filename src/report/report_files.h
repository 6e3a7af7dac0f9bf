#pragma once
// Files of the report folder that are not HTML (docs/report.md, "How the data is embedded").
//
// Chromium refuses fetch() and XMLHttpRequest of file:// URLs, so the viewer's binary buffers
// travel as base64 strings inside a JavaScript file loaded by a plain <script> tag: data.js assigns
// window.TERRAINFO_DATA = { meta: {...}, buffers: { name: "base64 of little-endian bytes" } }.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace terrainfo::report {

// RFC 4648 base64 (with '=' padding) of `size` bytes.
std::string Base64(const void* data, size_t size);
// The inverse (for tests); throws InputError on a character outside the alphabet.
std::vector<uint8_t> Base64Decode(const std::string& text);

// One named little-endian buffer: Float32, Uint32 or Uint8 values.
struct Buffer {
  std::string name;
  std::string type;  // "f32", "u32" or "u8"
  std::vector<uint8_t> bytes;
};
Buffer Float32Buffer(const std::string& name, const std::vector<float>& values);
Buffer Uint32Buffer(const std::string& name, const std::vector<uint32_t>& values);
Buffer Uint8Buffer(const std::string& name, const std::vector<uint8_t>& values);

// data.js text: `meta_json` (a JSON object's text) and the buffers, as described above.
std::string DataScript(const std::string& meta_json, const std::vector<Buffer>& buffers);

// The web assets the report needs, in ReportWebDir() (PREFIX/share/terrainfo/web, or
// $TERRAINFO_REPORT_WEB): the viewer's own files (index.html, viewer.js, report.css) and the
// vendored libraries under vendor/ (three.min.js, chart.umd.js and their licences;
// vendor/README.md).
struct WebAssets {
  std::filesystem::path dir;     // the web folder
  bool libraries_found = false;  // vendor/ holds both libraries and their licences
  std::string libraries_hint;    // why not, and how to fix it
  // (source, name in the report folder) pairs of the libraries and licences
  std::vector<std::pair<std::filesystem::path, std::string>> library_files;
};
WebAssets FindWebAssets();

}  // namespace terrainfo::report
