#include "src/report/report_files.h"

#include <cstdlib>
#include <cstring>

#include "src/core/error.h"
#include "src/core/install_paths.h"

namespace terrainfo::report {

namespace fs = std::filesystem;

namespace {
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

template <typename T>
Buffer MakeBuffer(const std::string& name, const std::string& type, const std::vector<T>& values) {
  static_assert(sizeof(T) == 4);
  Buffer b{name, type, std::vector<uint8_t>(values.size() * 4)};
  // x86-64 and aarch64 are little-endian, as the JavaScript typed arrays read them.
  if (!values.empty()) std::memcpy(b.bytes.data(), values.data(), b.bytes.size());
  return b;
}
}  // namespace

std::string Base64(const void* data, size_t size) {
  const auto* p = static_cast<const uint8_t*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  size_t k = 0;
  for (; k + 2 < size; k += 3) {
    const uint32_t v = uint32_t{p[k]} << 16 | uint32_t{p[k + 1]} << 8 | p[k + 2];
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (k < size) {
    const uint32_t v = uint32_t{p[k]} << 16 | (k + 1 < size ? uint32_t{p[k + 1]} << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += k + 1 < size ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::vector<uint8_t> Base64Decode(const std::string& text) {
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const char* at = std::strchr(kAlphabet, c);
    if (c == '\0' || at == nullptr)
      throw InputError(std::string("base64: unexpected character '") + c + "'");
    acc = acc << 6 | static_cast<uint32_t>(at - kAlphabet);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>(acc >> bits & 0xFF));
    }
  }
  return out;
}

Buffer Float32Buffer(const std::string& name, const std::vector<float>& values) {
  return MakeBuffer(name, "f32", values);
}
Buffer Uint32Buffer(const std::string& name, const std::vector<uint32_t>& values) {
  return MakeBuffer(name, "u32", values);
}
Buffer Uint8Buffer(const std::string& name, const std::vector<uint8_t>& values) {
  return {name, "u8", values};
}

std::string DataScript(const std::string& meta_json, const std::vector<Buffer>& buffers) {
  std::string s = "// Written by terrainfo report (docs/report.md): the viewer's data.\n";
  s += "window.TERRAINFO_DATA = {\"meta\": " + meta_json + ",\n\"buffers\": {\n";
  for (size_t k = 0; k < buffers.size(); ++k) {
    s += "\"" + buffers[k].name + "\": {\"type\": \"" + buffers[k].type + "\", \"base64\": \"";
    s += Base64(buffers[k].bytes.data(), buffers[k].bytes.size());
    s += k + 1 < buffers.size() ? "\"},\n" : "\"}\n";
  }
  s += "}};\n";
  return s;
}

WebAssets FindWebAssets() {
  WebAssets a;
  a.dir = ReportWebDir();
  for (const char* f : {"index.html", "viewer.js", "report.css"}) {
    if (!fs::is_regular_file(a.dir / f)) {
      throw IoError(
          (a.dir / f).string() +
          ": the report's web files are missing (reinstall terrainfo, "
          "or set TERRAINFO_REPORT_WEB to a folder holding index.html, viewer.js and report.css)");
    }
  }
  const fs::path vendor = a.dir / "vendor";
  a.library_files = {{vendor / "three.min.js", "lib/three.min.js"},
                     {vendor / "LICENSE.three.txt", "lib/LICENSE.three.txt"},
                     {vendor / "chart.umd.js", "lib/chart.umd.js"},
                     {vendor / "LICENSE.chart.js.md", "lib/LICENSE.chart.js.md"}};
  a.libraries_found = true;
  std::string missing;
  for (const auto& [src, name] : a.library_files) {
    if (!fs::is_regular_file(src)) {
      a.libraries_found = false;
      missing += (missing.empty() ? "" : ", ") + src.filename().string();
    }
  }
  if (!a.libraries_found) {
    a.libraries_hint =
        vendor.string() + ": " + missing +
        " missing; the report has no 3-D viewer and "
        "no charts (reinstall terrainfo, or point TERRAINFO_REPORT_WEB at a complete web folder)";
  }
  return a;
}

}  // namespace terrainfo::report
