// Embedded data of the report (src/report/report_files.h): base64 by RFC 4648's test vectors,
// buffers read back bit for bit.
#include "src/report/report_files.h"

#include <gtest/gtest.h>

#include <cstring>

#include "src/core/error.h"

namespace terrainfo::report {
namespace {

TEST(Base64, Rfc4648Vectors) {
  const std::pair<const char*, const char*> cases[] = {{"", ""},
                                                       {"f", "Zg=="},
                                                       {"fo", "Zm8="},
                                                       {"foo", "Zm9v"},
                                                       {"foob", "Zm9vYg=="},
                                                       {"fooba", "Zm9vYmE="},
                                                       {"foobar", "Zm9vYmFy"}};
  for (const auto& [in, out] : cases) {
    EXPECT_EQ(Base64(in, std::strlen(in)), out);
    const auto back = Base64Decode(out);
    EXPECT_EQ(std::string(back.begin(), back.end()), in);
  }
  EXPECT_THROW(Base64Decode("Zm9*"), InputError);
}

TEST(Buffers, Float32RoundTrip) {
  const std::vector<float> v = {0.0f, -1.5f, 3.25e7f, 1e-30f};
  const Buffer b = Float32Buffer("x", v);
  const auto bytes = Base64Decode(Base64(b.bytes.data(), b.bytes.size()));
  ASSERT_EQ(bytes.size(), 16u);
  std::vector<float> back(4);
  std::memcpy(back.data(), bytes.data(), 16);
  EXPECT_EQ(back, v);
  const std::string js = DataScript("{\"a\": 1}", {b, Uint32Buffer("i", {1, 2, 3})});
  EXPECT_NE(js.find("window.TERRAINFO_DATA = {\"meta\": {\"a\": 1}"), std::string::npos);
  EXPECT_NE(js.find("\"i\": {\"type\": \"u32\", \"base64\": \"" +
                    Base64(Uint32Buffer("i", {1, 2, 3}).bytes.data(), 12)),
            std::string::npos);
}

}  // namespace
}  // namespace terrainfo::report
